#include "json.h"

#include <gtest/gtest.h>

#include "error.h"

namespace tauview {
namespace {

TEST(Json, ParsesValuesAndKeepsKeyOrder) {
  Json j = Json::parse(R"({"b": [1, -2.5e3, true, null], "a": "x\u00e9\n", "c": {}})", "t");
  ASSERT_TRUE(j.is_object());
  EXPECT_EQ(j.members()[0].first, "b");
  EXPECT_EQ(j.find("b")->items()[1].as_number(), -2500);
  EXPECT_TRUE(j.find("b")->items()[2].as_bool());
  EXPECT_TRUE(j.find("b")->items()[3].is_null());
  EXPECT_EQ(j.find("a")->as_string(), "x\xc3\xa9\n");
  EXPECT_EQ(j.find("missing"), nullptr);
}

TEST(Json, DumpRoundTrips) {
  Json j = Json::parse(R"({"v": [0.1, 1e-300, 123456789012], "s": "q\"\\", "o": {"k": [[1, 2], [3, 4]]}})", "t");
  Json k = Json::parse(j.dump(), "t2");
  EXPECT_EQ(k.dump(), j.dump());
  EXPECT_EQ(k.find("v")->items()[0].as_number(), 0.1);
  EXPECT_EQ(Json::parse(j.dump(0), "t3").dump(), j.dump());
}

TEST(Json, ErrorsNameTheSourceLineAndColumn) {
  try {
    Json::parse("{\n  \"a\": [1, 2,, 3]\n}", "tf.json");
    FAIL() << "expected an error";
  } catch (const Error& e) {
    EXPECT_STREQ(e.what(), "tf.json: JSON syntax error at line 2 column 14: unexpected character ','");
  }
}

TEST(Json, RejectsMalformedInput) {
  for (const char* bad : {"", "{", "[1,]", "{\"a\" 1}", "01", "1.", "-", "\"abc", "[1] x", "nan", "{\"a\":1,}",
                          "\"\\x\"", "\"\\ud800\"", "1e999", "tru", "[\"a\n\"]"}) {
    EXPECT_THROW(Json::parse(bad, "t"), Error) << bad;
  }
}

TEST(Json, DuplicateKeysAreAnErrorAtTheSecondKey) {
  try {
    Json::parse("{\"opacity\": [],\n \"x\": {\"a\": 1, \"a\": 2}}", "tf.json");
    FAIL() << "expected an error";
  } catch (const Error& e) {
    EXPECT_STREQ(e.what(), "tf.json: JSON syntax error at line 2 column 16: duplicate key \"a\"");
  }
  // The same key in different objects is fine.
  EXPECT_NO_THROW(Json::parse("[{\"a\": 1}, {\"a\": 2, \"b\": {\"a\": 3}}]", "t"));
}

TEST(Json, NonFiniteNumbersAndTrailingTextAreErrorsWithAPosition) {
  for (auto [text, where] : {std::pair{"[1,\n 1e999]", "line 2 column 2"}, {"{\"a\": -1e400}", "line 1 column 7"},
                             {"[1, 2]\n  x", "line 2 column 3"}, {"[NaN]", "line 1 column 2"}, {"Infinity", "line 1 column 1"}}) {
    try {
      Json::parse(text, "t");
      ADD_FAILURE() << text;
    } catch (const Error& e) {
      EXPECT_NE(std::string(e.what()).find(where), std::string::npos) << text << ": " << e.what();
    }
  }
}

TEST(Json, DeepNestingIsAnErrorNotACrash) {
  std::string deep(100000, '[');
  EXPECT_THROW(Json::parse(deep, "t"), Error);
}

}  // namespace
}  // namespace tauview
