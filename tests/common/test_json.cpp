#include <cmath>

#include "test_support.hpp"
#include "common/json.hpp"

using maxq::JsonWriter;

class TestJson : public QObject {
  Q_OBJECT
 private slots:
  void jsonWriterCompactNestedDocument();
  void jsonWriterNonFiniteNumbersAreNull();
  void textSplitLinesHandlesCrlfAndAMissingFinalNewline();
  void textSplitTrimmedKeepsEmptyFields();
};

void TestJson::jsonWriterCompactNestedDocument() {
  JsonWriter j(false);
  j.beginObject();
  j.key("gain_margins").beginArray();
  j.beginObject()
      .key("w")
      .value(3.1622776601683795)
      .key("db")
      .value(11.126050015345745)
      .endObject();
  j.endArray();
  j.key("gm_db").null();
  j.key("stable").value(true);
  j.key("title").value("a \"quoted\"\ttab");
  j.key("empty").beginArray().endArray();
  j.endObject();
  MAXQ_VERIFY_EQ(
      j.str(),
      "{\"gain_margins\":[{\"w\":3.1622776601683795,\"db\":11.126050015345745}],\"gm_db\":null,"
      "\"stable\":true,\"title\":\"a \\\"quoted\\\"\\ttab\",\"empty\":[]}");
}

void TestJson::jsonWriterNonFiniteNumbersAreNull() {
  MAXQ_VERIFY_EQ(JsonWriter::number(INFINITY), "null");
  MAXQ_VERIFY_EQ(JsonWriter::number(NAN), "null");
  MAXQ_VERIFY_EQ(JsonWriter::number(0.1), "0.10000000000000001");
}

#include "common/text.hpp"

void TestJson::textSplitLinesHandlesCrlfAndAMissingFinalNewline() {
  MAXQ_VERIFY_EQ(maxq::splitLines("a\r\nb\n\nc"), (std::vector<std::string>{"a", "b", "", "c"}));
  MAXQ_VERIFY_EQ(maxq::splitLines("x\n"), (std::vector<std::string>{"x"}));
  QVERIFY(maxq::splitLines("").empty());
}

void TestJson::textSplitTrimmedKeepsEmptyFields() {
  MAXQ_VERIFY_EQ(maxq::splitTrimmed(" a , ,b\r", ','), (std::vector<std::string>{"a", "", "b"}));
  MAXQ_VERIFY_EQ(maxq::splitTrimmed("", ','), (std::vector<std::string>{""}));
}

QTEST_GUILESS_MAIN(TestJson)
#include "test_json.moc"
