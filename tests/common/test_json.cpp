#include <gtest/gtest.h>

#include <cmath>

#include "common/json.hpp"

using maxq::JsonWriter;

TEST(JsonWriter, CompactNestedDocument) {
  JsonWriter j(false);
  j.beginObject();
  j.key("gain_margins").beginArray();
  j.beginObject().key("w").value(3.1622776601683795).key("db").value(11.126050015345745).endObject();
  j.endArray();
  j.key("gm_db").null();
  j.key("stable").value(true);
  j.key("title").value("a \"quoted\"\ttab");
  j.key("empty").beginArray().endArray();
  j.endObject();
  EXPECT_EQ(j.str(),
            "{\"gain_margins\":[{\"w\":3.1622776601683795,\"db\":11.126050015345745}],\"gm_db\":null,"
            "\"stable\":true,\"title\":\"a \\\"quoted\\\"\\ttab\",\"empty\":[]}");
}

TEST(JsonWriter, NonFiniteNumbersAreNull) {
  EXPECT_EQ(JsonWriter::number(INFINITY), "null");
  EXPECT_EQ(JsonWriter::number(NAN), "null");
  EXPECT_EQ(JsonWriter::number(0.1), "0.10000000000000001");
}

#include "common/text.hpp"

TEST(Text, SplitLinesHandlesCrlfAndAMissingFinalNewline) {
  EXPECT_EQ(maxq::splitLines("a\r\nb\n\nc"), (std::vector<std::string>{"a", "b", "", "c"}));
  EXPECT_EQ(maxq::splitLines("x\n"), (std::vector<std::string>{"x"}));
  EXPECT_TRUE(maxq::splitLines("").empty());
}

TEST(Text, SplitTrimmedKeepsEmptyFields) {
  EXPECT_EQ(maxq::splitTrimmed(" a , ,b\r", ','), (std::vector<std::string>{"a", "", "b"}));
  EXPECT_EQ(maxq::splitTrimmed("", ','), (std::vector<std::string>{""}));
}
