// The one number grammar of lib/number_text.h: decimal with optional sign, point and
// exponent; everything else is refused naming the input.
#include "lib/number_text.h"

#include <gtest/gtest.h>

#include <cfloat>
#include <string>

#include "tests/expect_error.h"

namespace lyapkit {
namespace {

using test::expect_error;

TEST(NumberText, ReadsDecimalNumbersWithSignPointAndExponent) {
  EXPECT_EQ(parse_decimal("0.36", "x"), 0.36);
  EXPECT_EQ(parse_decimal("-2", "x"), -2.0);
  EXPECT_EQ(parse_decimal("+1.5e2", "x"), 150.0);
  EXPECT_EQ(parse_decimal(".5", "x"), 0.5);
  EXPECT_EQ(parse_decimal("5.", "x"), 5.0);
  EXPECT_EQ(parse_decimal("1E-3", "x"), 1e-3);
  EXPECT_EQ(parse_decimal("0", "x"), 0.0);
  EXPECT_EQ(parse_decimal("0e5", "x"), 0.0);
  // A subnormal is a number like any other; range checks belong to its user.
  EXPECT_EQ(parse_decimal("1e-308", "x"), 1e-308);
  EXPECT_LT(parse_decimal("1e-308", "x"), DBL_MIN);
}

TEST(NumberText, RefusesEverythingElseNamingTheInput) {
  for (const char* text : {"", " 1", "1 ", "0x10", "inf", "-inf", "nan", "1e", "e5", ".", "-",
                           "1,5", "1_000", "1.2.3", "++1", "1e+", "１"})
    expect_error([&] { parse_decimal(text, "--set Ki"); },
                 "--set Ki: expected a decimal number (like 0.36, -2 or 1e-3), got '" +
                     std::string(text) + "'");
}

TEST(NumberText, SaysWhyAnOutOfRangeNumberIsRefused) {
  expect_error([] { parse_decimal("1e309", "--phi"); }, "--phi: '1e309' is beyond the range");
  expect_error([] { parse_decimal("-1e400", "--phi"); }, "beyond the range of a double");
  expect_error([] { parse_decimal("1e-400", "--phi"); }, "'1e-400' is too small for a double");
}

TEST(NumberText, ReadsIntegersThatFitAnInt) {
  EXPECT_EQ(parse_integer("16", "--degree"), 16);
  EXPECT_EQ(parse_integer("+3", "--degree"), 3);
  EXPECT_EQ(parse_integer("-7", "--degree"), -7);
  EXPECT_EQ(parse_integer("2147483647", "--degree"), 2147483647);
  for (const char* text : {"", "1.0", "1e2", "0x10", " 1", "1 ", "+-1", "-", "+"})
    expect_error([&] { parse_integer(text, "--rays"); }, "--rays: expected an integer");
  expect_error([] { parse_integer("2147483648", "--rays"); }, "beyond the range of an integer");
}

TEST(NumberText, SplitsListsWithoutEmptyItems) {
  EXPECT_EQ(split_items("1,0,0.05", "--phi", ','),
            (std::vector<std::string>{"1", "0", "0.05"}));
  EXPECT_EQ(split_items("7", "--rf", ','), (std::vector<std::string>{"7"}));
  EXPECT_EQ(split_items("4:8", "--degrees", ':'), (std::vector<std::string>{"4", "8"}));
  for (const char* text : {"", ",", "1,,2", "1,", ",1"})
    expect_error([&] { split_items(text, "--rf", ','); }, "--rf: empty item in");
}

}  // namespace
}  // namespace lyapkit
