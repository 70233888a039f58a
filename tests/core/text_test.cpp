#include <gtest/gtest.h>

#include <wallfollow/text.hpp>

namespace wallfollow {
namespace {

// Every parser (flags, --set, YAML, CSV tables, run records, specs) reads numbers through these,
// so one text means one number wherever it is typed.
TEST(Text, DecimalNumbersAreReadOneWayAndNothingElseIsANumber) {
  for (const auto& [text, value] : std::vector<std::pair<std::string, double>>{{"5", 5},
                                                                               {" 5", 5},
                                                                               {"5 ", 5},
                                                                               {"+5", 5},
                                                                               {"-0.5", -0.5},
                                                                               {"1e-3", 1e-3},
                                                                               {".5", 0.5},
                                                                               {"5.", 5},
                                                                               {"\t2E+2\r", 200},
                                                                               {"0", 0},
                                                                               {"-0.0e0", 0}}) {
    ASSERT_TRUE(ParseDecimal(text).has_value()) << text;
    EXPECT_EQ(*ParseDecimal(text), value) << text;
  }
  for (const std::string text : {"", " ", "0x10", "0x0.8p0", "inf", "-inf", "nan", "1_000", "1e999",
                                 "-1e999", "1e-400", "5x", "1e", "--5", "+-5", "5 5", ".", "1,5"}) {
    EXPECT_FALSE(ParseDecimal(text).has_value()) << text;
  }
}

TEST(Text, IntegersHaveNoFractionExponentOrOtherBase) {
  EXPECT_EQ(ParseInteger("+5", 0, 10), 5);
  EXPECT_EQ(ParseInteger(" 7 ", 0, 10), 7);
  EXPECT_EQ(ParseInteger("010", 0, 100), 10);  // decimal, never octal
  EXPECT_EQ(ParseInteger("-3", -5, 5), -3);
  for (const std::string text :
       {"1e3", "0x10", "1_000", "5.0", "", "11", "-1", "99999999999999999999"}) {
    EXPECT_FALSE(ParseInteger(text, 0, 10).has_value()) << text;
  }
  EXPECT_EQ(ParseUnsigned("18446744073709551615"), UINT64_MAX);
  // strtoull would wrap " -5" to 2^64 - 5.
  for (const std::string text : {" -5", "-0", "18446744073709551616", "0x5", "1e3"}) {
    EXPECT_FALSE(ParseUnsigned(text).has_value()) << text;
  }
}

// Lists users type keep an item left empty, so "gen:1+" or "a.yaml," is refused rather than
// read as one item; the default reads as getline does.
TEST(Text, SplitKeepsEmptyItemsWhenAskedAndDropsOnlyATrailingOneOtherwise) {
  using V = std::vector<std::string>;
  EXPECT_EQ(Split("a,,b,", ',', EmptyItems::kKeep), (V{"a", "", "b", ""}));
  EXPECT_EQ(Split(",", ',', EmptyItems::kKeep), (V{"", ""}));
  EXPECT_EQ(Split("", ',', EmptyItems::kKeep), (V{""}));
  EXPECT_EQ(Split("a,,b,", ','), (V{"a", "", "b"}));
  EXPECT_EQ(Split("", ','), V{});
  EXPECT_EQ(Split("gen:2:5+bld:1:9", '+'), (V{"gen:2:5", "bld:1:9"}));
}

TEST(Text, UtfSixteenAndThirtyTwoAndNulBytesAreNotUtf8Text) {
  int line = -1;
  EXPECT_EQ(TextEncodingProblem("a: 1\n\xEF\xBB\xBF", line), "");
  EXPECT_EQ(TextEncodingProblem("", line), "");
  for (const std::string& wide :
       {std::string("\xFF\xFE"
                    "a\0:\0",
                    6),
        std::string("\xFE\xFF\0a\0:", 6), std::string("a\0:\0 \0", 6), std::string("\0a\0:", 4),
        std::string("\xFF\xFE\0\0a\0\0\0", 8), std::string("\0\0\xFE\xFF", 4)}) {
    EXPECT_NE(TextEncodingProblem(wide, line).find("UTF-16 or UTF-32"), std::string::npos);
    EXPECT_EQ(line, 0);
  }
  EXPECT_NE(TextEncodingProblem(std::string("a: 1\nb: 2\0\n", 11), line).find("NUL"),
            std::string::npos);
  EXPECT_EQ(line, 2);
}

}  // namespace
}  // namespace wallfollow
