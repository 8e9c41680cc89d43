// biomesh3d's option table against Core's ranges: every option with a Core range states that
// range in its usage, and checked_number() refuses exactly what the range refuses (just outside
// each end, with the option named and exit code 2) and passes what it holds.
#include <gtest/gtest.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <functional>
#include <limits>
#include <string>
#include <vector>

#include "options.h"
#include "param_ranges.h"

namespace
{
// The value `opt` given on the command line, as checked_number() sees it: ok, or the failure.
struct Outcome
{
  bool ok = false;
  cli::Failure failure{ "", 0 };
};

Outcome check(const std::string& opt, double v)
{
  cli::Args a;
  a.options[opt] = { biomesh::format_param(v) };
  Outcome r;
  try
  {
    const std::optional<double> got = cli::checked_number(a, opt);
    r.ok = got && *got == v;
  }
  catch (const cli::Failure& f)
  {
    r.failure = f;
  }
  return r;
}

// A value just outside the lower (upper) end: the end itself when it is open, a billionth
// beyond it when closed; NaN when that side is unbounded.
double beyond(double end, bool open, double direction)
{
  if (!std::isfinite(end))
    return std::numeric_limits<double>::quiet_NaN();
  return open ? end : end + direction * std::max(1e-9, 1e-9 * std::abs(end));
}

// The text with every run of whitespace as one space (the usage wraps its lines).
std::string squeezed(const std::string& s)
{
  std::string out;
  for (char c : s)
    if (!std::isspace(static_cast<unsigned char>(c)))
      out += c;
    else if (!out.empty() && out.back() != ' ')
      out += ' ';
  return out;
}

// A value the range holds.
double inside(const biomesh::ParamRange& r)
{
  if (std::isfinite(r.lo) && std::isfinite(r.hi))
    return 0.5 * (r.lo + r.hi);
  if (std::isfinite(r.lo))
    return r.lo + 1;
  if (std::isfinite(r.hi))
    return r.hi - 1;
  return 0;
}
} // namespace

TEST(OptionRanges, TheUsageStatesCoresRange)
{
  int withRange = 0;
  const std::string usage = squeezed(cli::usage_text());
  for (const cli::OptionSpec& o : cli::option_table())
  {
    if (!o.core)
      continue;
    SCOPED_TRACE(o.name);
    ++withRange;
    ASSERT_NE(o.range, nullptr);
    EXPECT_NE(std::string(o.range).find(o.core->text()), std::string::npos)
      << "'" << o.range << "' does not state Core's " << o.core->name << " " << o.core->text();
    EXPECT_NE(usage.find(squeezed(o.range)), std::string::npos) << "the usage leaves it out";
  }
  EXPECT_GE(withRange, 20) << "the table's numeric options lost their Core ranges";
}

TEST(OptionRanges, CheckedNumberRefusesWhatCoreRefuses)
{
  for (const cli::OptionSpec& o : cli::option_table())
  {
    if (!o.core)
      continue;
    SCOPED_TRACE(o.name);
    const biomesh::ParamRange& r = *o.core;
    const Outcome in = check(o.name, inside(r));
    EXPECT_TRUE(in.ok) << in.failure.message;
    for (double v : { beyond(r.lo, r.lo_open, -1), beyond(r.hi, r.hi_open, +1) })
    {
      if (std::isnan(v))
        continue;
      SCOPED_TRACE(biomesh::format_param(v));
      EXPECT_FALSE(r.contains(v));
      const Outcome out = check(o.name, v);
      EXPECT_FALSE(out.ok);
      EXPECT_EQ(out.failure.code, 2);
      EXPECT_EQ(out.failure.message, std::string(o.name) + " " + r.refusal(v));
    }
    if (r.zero_too)
      EXPECT_TRUE(check(o.name, 0).ok) << "0 turns it off";
  }
}

TEST(OptionRanges, CheckOptionNamesWhatWasGiven)
{
  try
  {
    cli::check_option("--electrode's radius R", biomesh::ranges::above("ElectrodeRadius", 0), -1);
    FAIL() << "-1 was accepted";
  }
  catch (const cli::Failure& f)
  {
    EXPECT_EQ(f.message, "--electrode's radius R must be > 0, got -1");
    EXPECT_EQ(f.code, 2);
  }
  EXPECT_NO_THROW(
    cli::check_option("--levels", biomesh::ranges::closed("NumberOfLevels", 0, 4), 4));
}

// The options that were passed on unchecked (and failed in a filter, exit code 1) or checked by
// hand: each refused by the table's range, named, with exit code 2.
TEST(OptionRanges, OptionsOnceUncheckedAreRefusedByTheirRange)
{
  const struct
  {
    const char* option;
    double bad;
    const char* message;
  } cases[] = {
    { "--bins", 0, "--bins must be in [1, 10000], got 0" },
    { "--offset", 0.5, "--offset must be in (0, 0.5), got 0.5" },
    { "--rings", 21, "--rings must be in [0, 20], got 21" },
    { "--resample", 65, "--resample must be in [1, 64], got 65" },
    { "--iterations", -1, "--iterations must be >= 0, got -1" },
    { "--threads", 0, "--threads must be >= 1, got 0" },
    { "--memory-limit", 0.5, "--memory-limit must be >= 1, got 0.5" },
    { "--background", 3e9, "--background must be in [-2e9, 2e9], got 3e9" },
    { "--cell-size", 0, "--cell-size must be > 0, got 0" },
    { "--msh-version", 5, "--msh-version must be in [2.2, 4.1], got 5" },
    { "--seed", -1, "--seed must be in [0, 2e9], got -1" },
    { "--dims", 0, "--dims must be in [1, 100000], got 0" },
    { "--spacing", 0, "--spacing must be > 0, got 0" },
    { "--near", 0, "--near must be > 0, got 0" },
  };
  for (const auto& c : cases)
  {
    SCOPED_TRACE(c.option);
    const Outcome out = check(c.option, c.bad);
    EXPECT_FALSE(out.ok);
    EXPECT_EQ(out.failure.code, 2);
    EXPECT_EQ(out.failure.message, c.message);
  }
}

TEST(OptionRanges, ListsAreCheckedValueByValue)
{
  auto failure = [](const std::function<void()>& f)
  {
    try
    {
      f();
    }
    catch (const cli::Failure& e)
    {
      return e;
    }
    return cli::Failure{ "accepted", 0 };
  };
  EXPECT_EQ(cli::checked_labels("1,2,3", "--keep"), (std::vector<int>{ 1, 2, 3 }));
  EXPECT_EQ(cli::checked_labels("-4,7", "--split-interface"), (std::vector<int>{ -4, 7 }));
  cli::Failure f = failure([] { cli::checked_labels("1,3e9", "--materials"); });
  EXPECT_EQ(f.code, 2);
  EXPECT_EQ(f.message, "--materials must be in [-2e9, 2e9], got 3e9");
  f = failure([] { cli::checked_labels("1,2.5", "--keep"); });
  EXPECT_EQ(f.code, 2);
  EXPECT_EQ(f.message, "--keep must be a whole number, got '2.5'");
  f = failure([] { cli::checked_list("64,0,64", "--dims"); });
  EXPECT_EQ(f.code, 2);
  EXPECT_EQ(f.message, "--dims must be in [1, 100000], got 0");
  EXPECT_EQ(cli::checked_list("1,-2.5,3", "--extra-point"), (std::vector<double>{ 1, -2.5, 3 }));
}
