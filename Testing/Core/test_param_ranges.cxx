// ParamRange: which values a range holds (its ends open or closed, 0 besides, never NaN or an
// infinity), how it states itself, and the refusal check_range() throws.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <limits>
#include <string>

#include "errors.h"
#include "param_ranges.h"

using namespace biomesh;

namespace
{
const double kNaN = std::numeric_limits<double>::quiet_NaN();
const double kInf = std::numeric_limits<double>::infinity();
} // namespace

TEST(ParamRange, EndsOpenOrClosed)
{
  const ParamRange c = ranges::closed("C", 0, 1), co = ranges::closed_open("CO", 0, 60),
                   oc = ranges::open_closed("OC", 1, 10), o = ranges::open("O", -0.9, 0.9);
  EXPECT_TRUE(c.contains(0) && c.contains(1) && c.contains(0.5));
  EXPECT_FALSE(c.contains(-1e-12) || c.contains(1 + 1e-12));
  EXPECT_TRUE(co.contains(0) && co.contains(59.999));
  EXPECT_FALSE(co.contains(60));
  EXPECT_FALSE(oc.contains(1));
  EXPECT_TRUE(oc.contains(1.0000001) && oc.contains(10));
  EXPECT_FALSE(o.contains(-0.9) || o.contains(0.9));
  EXPECT_TRUE(o.contains(-0.89) && o.contains(0.89));
  const ParamRange ge = ranges::at_least("GE", 0), gt = ranges::above("GT", 0),
                   le = ranges::at_most("LE", 1000), any = ranges::finite("F");
  EXPECT_TRUE(ge.contains(0) && ge.contains(1e300));
  EXPECT_FALSE(ge.contains(-1e-300));
  EXPECT_FALSE(gt.contains(0));
  EXPECT_TRUE(gt.contains(1e-300));
  EXPECT_TRUE(le.contains(-5) && le.contains(1000));
  EXPECT_FALSE(le.contains(1000.5));
  EXPECT_TRUE(any.contains(-1e300) && any.contains(0));
}

TEST(ParamRange, NaNAndInfinitiesLieInNoRange)
{
  for (const ParamRange& r : { ranges::closed("C", 0, 1), ranges::at_least("GE", 0),
         ranges::at_most("LE", 1), ranges::finite("F"), ranges::at_least("Z", 1).or_zero() })
  {
    SCOPED_TRACE(r.name);
    EXPECT_FALSE(r.contains(kNaN));
    EXPECT_FALSE(r.contains(kInf));
    EXPECT_FALSE(r.contains(-kInf));
  }
}

TEST(ParamRange, ZeroBesidesTheInterval)
{
  const ParamRange edge = ranges::at_least("MaximumEdge", 1).or_zero();
  EXPECT_TRUE(edge.contains(0) && edge.contains(1) && edge.contains(7));
  EXPECT_FALSE(edge.contains(0.5) || edge.contains(-1));
  const ParamRange thick = ranges::closed("ThicknessFactor", 0.5, 1e6).or_zero();
  EXPECT_TRUE(thick.contains(0) && thick.contains(0.5) && thick.contains(1e6));
  EXPECT_FALSE(thick.contains(0.3) || thick.contains(2e6));
  EXPECT_FALSE(ranges::at_least("A", 1).contains(0)) << "or_zero() returns a copy";
}

TEST(ParamRange, Text)
{
  EXPECT_EQ(ranges::closed("", 0, 100).text(), "[0, 100]");
  EXPECT_EQ(ranges::closed_open("", 0, 60).text(), "[0, 60)");
  EXPECT_EQ(ranges::open_closed("", 1, 10).text(), "(1, 10]");
  EXPECT_EQ(ranges::open("", -0.9, 0.9).text(), "(-0.9, 0.9)");
  EXPECT_EQ(ranges::at_least("", 0).text(), ">= 0");
  EXPECT_EQ(ranges::above("", 0).text(), "> 0");
  EXPECT_EQ(ranges::at_most("", 1000).text(), "<= 1000");
  EXPECT_EQ(ranges::finite("").text(), "finite");
  EXPECT_EQ(ranges::at_least("", 1).or_zero().text(), "0 or >= 1");
  EXPECT_EQ(ranges::closed("", 0.5, 1e6).or_zero().text(), "0 or in [0.5, 1e6]");
  EXPECT_EQ(ranges::closed("", 1e-12, 0.001).text(), "[1e-12, 0.001]");
  EXPECT_EQ(ranges::closed("", 0.05, 100000).text(), "[0.05, 100000]");
}

TEST(ParamRange, CheckRangeNamesTheFilterThePropertyTheRangeAndTheValue)
{
  constexpr ParamRange angle = ranges::closed_open("MinimumAngle", 0, 60);
  EXPECT_NO_THROW(check_range("Decimate", angle, 15));
  try
  {
    check_range("Decimate", angle, 75);
    FAIL() << "75 was accepted";
  }
  catch (const InvalidInputError& e)
  {
    EXPECT_STREQ(e.what(), "Decimate: MinimumAngle must be in [0, 60), got 75");
  }
  try
  {
    check_range("Edit surface", ranges::at_least("MergeTolerance", 0), kNaN);
    FAIL() << "NaN was accepted";
  }
  catch (const InvalidInputError& e)
  {
    EXPECT_STREQ(e.what(), "Edit surface: MergeTolerance must be >= 0, got nan");
  }
  EXPECT_EQ(ranges::closed("ThicknessFactor", 0.5, 1e6).or_zero().refusal(0.3),
    "must be 0 or in [0.5, 1e6], got 0.3");
}

TEST(ParamRange, NamedKeepsTheBounds)
{
  constexpr ParamRange a = ranges::closed_open("MinimumAngle", 0, 60);
  constexpr ParamRange b = a.named("DecimateMinimumAngle");
  static_assert(b.lo == a.lo && b.hi == a.hi && b.hi_open, "the same bounds");
  EXPECT_STREQ(b.name, "DecimateMinimumAngle");
  EXPECT_STREQ(a.name, "MinimumAngle");
}

TEST(ParamRange, FormatParamReadsBackExactly)
{
  EXPECT_EQ(format_param(0.1), "0.1");
  EXPECT_EQ(format_param(75), "75");
  EXPECT_EQ(format_param(1e6), "1e6");
  EXPECT_EQ(format_param(1e-7), "1e-7");
  EXPECT_EQ(format_param(-2.5), "-2.5");
  EXPECT_EQ(format_param(kNaN), "nan");
  EXPECT_EQ(format_param(-kInf), "-inf");
  // Just below a bound prints as just below it, not rounded onto it.
  const double below = std::nextafter(60.0, 0.0);
  EXPECT_EQ(std::strtod(format_param(below).c_str(), nullptr), below);
  EXPECT_NE(format_param(below), "60");
}
