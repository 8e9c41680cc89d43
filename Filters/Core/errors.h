#pragma once
// Typed exceptions thrown by the VTK-free algorithms in Filters/Core.
// The VTK wrappers catch them, report with vtkErrorMacro and fail RequestData.
#include <stdexcept>
#include <string>

namespace biomesh
{
/// The input does not meet an algorithm's preconditions (empty, wrong type, out of range).
class InvalidInputError : public std::runtime_error
{
public:
  using std::runtime_error::runtime_error;
};

/// The input's topology prevents the operation (open or non-manifold where it must not be).
class TopologyError : public std::runtime_error
{
public:
  using std::runtime_error::runtime_error;
};

/// An external solver (TetGen) or numerical method failed.
class SolverError : public std::runtime_error
{
public:
  using std::runtime_error::runtime_error;
};

/// The operation would need more memory than the configured limit allows.
class MemoryLimitError : public std::runtime_error
{
public:
  using std::runtime_error::runtime_error;
};

/// The progress callback asked to stop.
class CancelledError : public std::runtime_error
{
public:
  CancelledError()
    : std::runtime_error("cancelled by the user")
  {
  }
};
} // namespace biomesh
