// A small JSON writer (no parser): objects, arrays, strings, numbers with 17 significant digits,
// booleans and null. Non-finite numbers are written as null (JSON has no infinity or NaN).
// Strings are made valid UTF-8 (invalid bytes become U+FFFD), so the output is always JSON.
//
//   JsonWriter j;
//   j.beginObject();
//   j.key("gm_db").value(11.126);
//   j.key("gain_margins").beginArray(); ... j.endArray();
//   j.endObject();
//   std::string text = j.str();
#pragma once

#include <optional>
#include <sstream>
#include <string>
#include <vector>

namespace maxq {

class JsonWriter {
 public:
  explicit JsonWriter(bool pretty = true) : m_pretty(pretty) {}

  JsonWriter& beginObject();
  JsonWriter& endObject();
  JsonWriter& beginArray();
  JsonWriter& endArray();
  JsonWriter& key(const std::string& k);
  JsonWriter& value(double v);
  JsonWriter& value(int v);
  JsonWriter& value(long v);
  JsonWriter& value(bool v);
  JsonWriter& value(const std::string& v);
  JsonWriter& value(const char* v) { return value(std::string(v)); }
  JsonWriter& value(const std::optional<double>& v);
  JsonWriter& null();
  JsonWriter& values(const std::vector<double>& v);  // an array of numbers

  std::string str() const { return m_out.str(); }
  static std::string quote(const std::string& s);
  static std::string number(double v);  // 17 significant digits, "null" when not finite

 private:
  void beforeValue();
  void newline();
  std::ostringstream m_out;
  std::vector<bool> m_first;  // per open container: no element written yet
  bool m_pretty;
  bool m_afterKey = false;
};

}  // namespace maxq
