#pragma once
// Progress reporting and stage timing shared by every Core algorithm.
#include <chrono>
#include <functional>

#include "errors.h"

namespace biomesh
{
/// Wall seconds since t0 (the stage times of the reports).
inline double seconds_since(std::chrono::steady_clock::time_point t0)
{
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

/// Called with the fraction done in [0,1]; return false to abort (the algorithm then throws
/// CancelledError). An empty function means "no progress reporting".
using ProgressFn = std::function<bool(double)>;

/// Maps a sub-stage's [0,1] onto [lo,hi] of the caller's range and throws on cancellation.
class ProgressRange
{
public:
  ProgressRange(const ProgressFn& fn, double lo = 0.0, double hi = 1.0)
    : Fn(fn)
    , Lo(lo)
    , Hi(hi)
  {
  }
  void operator()(double f) const
  {
    if (Fn && !Fn(Lo + (Hi - Lo) * f))
    {
      throw CancelledError();
    }
  }
  ProgressFn sub(double a, double b) const
  {
    if (!Fn)
    {
      return {};
    }
    ProgressFn fn = Fn;
    double lo = Lo + (Hi - Lo) * a, hi = Lo + (Hi - Lo) * b;
    return [fn, lo, hi](double f) { return fn(lo + (hi - lo) * f); };
  }

private:
  ProgressFn Fn;
  double Lo, Hi;
};
} // namespace biomesh
