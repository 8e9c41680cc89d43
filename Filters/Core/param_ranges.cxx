#include "param_ranges.h"

#include <cmath>
#include <cstdio>
#include <cstdlib>

#include "errors.h"

namespace biomesh
{
bool ParamRange::contains(double v) const
{
  if (!std::isfinite(v))
    return false;
  if (zero_too && v == 0)
    return true;
  return (lo_open ? v > lo : v >= lo) && (hi_open ? v < hi : v <= hi);
}

std::string ParamRange::text() const
{
  const bool hasLo = std::isfinite(lo), hasHi = std::isfinite(hi);
  std::string t;
  if (hasLo && hasHi)
    t = std::string(lo_open ? "(" : "[") + format_param(lo) + ", " + format_param(hi) +
        (hi_open ? ")" : "]");
  else if (hasLo)
    t = std::string(lo_open ? "> " : ">= ") + format_param(lo);
  else if (hasHi)
    t = std::string(hi_open ? "< " : "<= ") + format_param(hi);
  else
    t = "finite";
  if (zero_too)
    t = std::string("0 or ") + (hasLo && hasHi ? "in " : "") + t;
  return t;
}

std::string ParamRange::refusal(double v) const
{
  const bool interval = std::isfinite(lo) && std::isfinite(hi) && !zero_too;
  return std::string("must be ") + (interval ? "in " : "") + text() + ", got " + format_param(v);
}

void check_range(const char* who, const ParamRange& range, double value)
{
  if (!range.contains(value))
    throw InvalidInputError(std::string(who) + ": " + range.name + " " + range.refusal(value));
}

std::string format_param(double v)
{
  if (std::isnan(v))
    return "nan";
  if (std::isinf(v))
    return v > 0 ? "inf" : "-inf";
  char buf[32];
  // Whole numbers below a million in full ("100000"); anything else in the fewest digits that
  // read back as v ("59.9", "1e6", "1e-12").
  if (v == std::floor(v) && std::abs(v) < 1e6)
  {
    std::snprintf(buf, sizeof buf, "%.0f", v);
    return buf;
  }
  for (int digits = 1; digits <= 17; ++digits)
  {
    std::snprintf(buf, sizeof buf, "%.*g", digits, v);
    if (std::strtod(buf, nullptr) == v)
      break;
  }
  // "1e+06" -> "1e6", "1e-07" -> "1e-7".
  std::string s = buf;
  const size_t e = s.find('e');
  if (e != std::string::npos)
  {
    std::string mantissa = s.substr(0, e), exponent = s.substr(e + 1);
    const bool negative = !exponent.empty() && exponent[0] == '-';
    if (!exponent.empty() && (exponent[0] == '+' || exponent[0] == '-'))
      exponent.erase(0, 1);
    while (exponent.size() > 1 && exponent[0] == '0')
      exponent.erase(0, 1);
    s = mantissa + "e" + (negative ? "-" : "") + exponent;
  }
  return s;
}
} // namespace biomesh
