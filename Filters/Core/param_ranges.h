#pragma once
// The ranges of the algorithms' parameters, written once. Each parameter struct of Filters/Core
// names the range of its numeric fields next to the fields, as `static constexpr ParamRange`
// members called by the VTK property that sets them (DecimateParams::MinimumAngle), and has a
// validate() that checks every one of them and throws InvalidInputError naming the property and
// its range. The Core entry points call validate() first; the VTK wrappers call it before they
// convert their input (vtkconv::params_valid), the command line checks its options against the
// same ranges, and the XML test compares the server-manager domains with param_tables().
#include <limits>
#include <string>
#include <vector>

namespace biomesh
{
/// The interval a parameter must lie in (with 0 besides, for the parameters that 0 turns off).
/// Every parameter must also be finite: NaN and infinities lie in no range.
struct ParamRange
{
  /// The VTK property that sets the parameter ("MinimumAngle"), or a name in that style for
  /// parameters no filter exposes.
  const char* name = "";
  double lo = -std::numeric_limits<double>::infinity();
  double hi = std::numeric_limits<double>::infinity();
  bool lo_open = false, hi_open = false;
  /// 0 is accepted besides the interval ("0 or >= 1": 0 turns the feature off).
  bool zero_too = false;

  /// Whether `v` is finite and in the range.
  bool contains(double v) const;
  /// The range as messages and help texts state it: "[0, 60)", "(1, 10]", ">= 0", "> 0",
  /// "<= 1000", "0 or >= 1", "0 or in [0.5, 1e6]", "finite".
  std::string text() const;
  /// "must be in [0, 60), got 75": the end of a refusal, after the name of what was refused.
  std::string refusal(double v) const;

  /// The same bounds under another name (a recipe that exposes a stage's parameter).
  constexpr ParamRange named(const char* n) const
  {
    ParamRange r = *this;
    r.name = n;
    return r;
  }
  /// The same interval, with 0 accepted too.
  constexpr ParamRange or_zero() const
  {
    ParamRange r = *this;
    r.zero_too = true;
    return r;
  }
};

/// Ranges by their kind of interval.
namespace ranges
{
constexpr double kInf = std::numeric_limits<double>::infinity();
/// [lo, hi]
constexpr ParamRange closed(const char* name, double lo, double hi)
{
  return { name, lo, hi, false, false, false };
}
/// [lo, hi)
constexpr ParamRange closed_open(const char* name, double lo, double hi)
{
  return { name, lo, hi, false, true, false };
}
/// (lo, hi]
constexpr ParamRange open_closed(const char* name, double lo, double hi)
{
  return { name, lo, hi, true, false, false };
}
/// (lo, hi)
constexpr ParamRange open(const char* name, double lo, double hi)
{
  return { name, lo, hi, true, true, false };
}
/// >= lo
constexpr ParamRange at_least(const char* name, double lo)
{
  return { name, lo, kInf, false, true, false };
}
/// > lo
constexpr ParamRange above(const char* name, double lo)
{
  return { name, lo, kInf, true, true, false };
}
/// <= hi
constexpr ParamRange at_most(const char* name, double hi)
{
  return { name, -kInf, hi, true, false, false };
}
/// Any finite number.
constexpr ParamRange finite(const char* name)
{
  return { name, -kInf, kInf, true, true, false };
}
} // namespace ranges

/// Throws InvalidInputError "<who>: <name> must be <range>, got <value>" when `value` lies
/// outside `range` (who: the filter, as its messages name it: "Decimate").
void check_range(const char* who, const ParamRange& range, double value);

/// A number as the refusals print it: the shortest form that reads back as the same double
/// ("0.1", "1e6", "nan").
std::string format_param(double v);

/// One filter's ranges, by the names its messages use.
struct ParamTable
{
  const char* who; ///< "Decimate", "Labels to tets", ...
  std::vector<ParamRange> ranges;
};

/// Every filter's table: the ranges its parameter struct's validate() checks (and the ranges of
/// the function arguments without a struct: "Quality" HistogramBins, "Edit surface"
/// MergeTolerance, "Hex grid" CellSize), for the tests that compare the XML domains and the
/// command line with them.
const std::vector<ParamTable>& param_tables();

/// The range of `property` in the table of `who`; nullptr when there is none.
const ParamRange* find_param_range(const std::string& who, const std::string& property);
} // namespace biomesh
