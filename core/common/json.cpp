#include "common/json.hpp"

#include <cmath>
#include <cstdio>

#include "common/text.hpp"

namespace maxq {

std::string JsonWriter::quote(const std::string& sIn) {
  // JSON text is UTF-8: bytes that are not valid UTF-8 (a Latin-1 title, a damaged file)
  // become U+FFFD, so the output always parses.
  const std::string s = isValidUtf8(sIn) ? sIn : toValidUtf8(sIn);
  std::string out = "\"";
  for (unsigned char c : s) {
    switch (c) {
      case '"': out += "\\\""; break;
      case '\\': out += "\\\\"; break;
      case '\n': out += "\\n"; break;
      case '\r': out += "\\r"; break;
      case '\t': out += "\\t"; break;
      default:
        if (c < 0x20) {
          char buf[8];
          std::snprintf(buf, sizeof buf, "\\u%04x", c);
          out += buf;
        } else {
          out += static_cast<char>(c);
        }
    }
  }
  return out + "\"";
}

std::string JsonWriter::number(double v) {
  if (!std::isfinite(v)) return "null";
  char buf[40];
  std::snprintf(buf, sizeof buf, "%.17g", v);
  return buf;
}

void JsonWriter::newline() {
  if (!m_pretty) return;
  m_out << '\n' << std::string(2 * m_first.size(), ' ');
}

void JsonWriter::beforeValue() {
  if (m_afterKey) {
    m_afterKey = false;
    return;
  }
  if (!m_first.empty()) {
    if (!m_first.back()) m_out << ',';
    m_first.back() = false;
    newline();
  }
}

JsonWriter& JsonWriter::beginObject() {
  beforeValue();
  m_out << '{';
  m_first.push_back(true);
  return *this;
}
JsonWriter& JsonWriter::endObject() {
  bool empty = m_first.back();
  m_first.pop_back();
  if (!empty) newline();
  m_out << '}';
  return *this;
}
JsonWriter& JsonWriter::beginArray() {
  beforeValue();
  m_out << '[';
  m_first.push_back(true);
  return *this;
}
JsonWriter& JsonWriter::endArray() {
  bool empty = m_first.back();
  m_first.pop_back();
  if (!empty) newline();
  m_out << ']';
  return *this;
}
JsonWriter& JsonWriter::key(const std::string& k) {
  beforeValue();
  m_out << quote(k) << (m_pretty ? ": " : ":");
  m_afterKey = true;
  return *this;
}
JsonWriter& JsonWriter::value(double v) {
  beforeValue();
  m_out << number(v);
  return *this;
}
JsonWriter& JsonWriter::value(int v) {
  beforeValue();
  m_out << v;
  return *this;
}
JsonWriter& JsonWriter::value(long v) {
  beforeValue();
  m_out << v;
  return *this;
}
JsonWriter& JsonWriter::value(bool v) {
  beforeValue();
  m_out << (v ? "true" : "false");
  return *this;
}
JsonWriter& JsonWriter::value(const std::string& v) {
  beforeValue();
  m_out << quote(v);
  return *this;
}
JsonWriter& JsonWriter::value(const std::optional<double>& v) { return v ? value(*v) : null(); }
JsonWriter& JsonWriter::null() {
  beforeValue();
  m_out << "null";
  return *this;
}
JsonWriter& JsonWriter::values(const std::vector<double>& v) {
  bool pretty = m_pretty;
  beginArray();
  m_pretty = false;
  for (double x : v) value(x);
  endArray();
  m_pretty = pretty;
  return *this;
}

}  // namespace maxq
