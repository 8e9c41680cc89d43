#pragma once
// Parallel loops for the Core algorithms. The header is VTK-free; the implementation
// (parallel.cxx) runs the chunks with vtkSMPTools so the backend chosen for VTK
// (Sequential, STDThread, TBB) is the one used here too.
//
// Determinism: the range is cut into chunks whose boundaries depend only on n and grain,
// never on the number of threads, so algorithms that write per-chunk results into
// preallocated slots produce bit-identical output for any thread count.
#include <cstdint>
#include <functional>

namespace biomesh
{
/// Runs fn(begin, end) on consecutive chunks of [0, n) of at most `grain` items.
/// The first exception thrown by any chunk is rethrown in the calling thread once all
/// chunks have finished (an exception escaping a worker thread would terminate the process).
void parallel_for(int64_t n, int64_t grain, const std::function<void(int64_t, int64_t)>& fn);

/// Number of threads the current SMP backend uses.
int parallel_thread_count();

/// Name of the current SMP backend ("Sequential", "STDThread", ...).
const char* parallel_backend();
} // namespace biomesh
