#pragma once
// A process-wide memory budget: every stage estimates what it is about to allocate and refuses
// with MemoryLimitError, before allocating, when that exceeds the limit.
#include <cstdint>
#include <string>

namespace biomesh
{
/// The limit in bytes: the value set with set_memory_limit_bytes() if any, else the
/// environment variable BIOMESH_MEMORY_LIMIT_MB, else 90 % of the machine's physical memory.
int64_t memory_limit_bytes();

/// Sets the limit (bytes; <= 0 restores the default above).
void set_memory_limit_bytes(int64_t bytes);

/// Throws MemoryLimitError naming `stage`, the estimate and the limit when `bytes` exceeds the
/// limit. Negative or overflowing estimates count as exceeding it.
void check_memory(const std::string& stage, double bytes);
/// Hands the free memory the allocator keeps back to the system (glibc's malloc_trim; nothing
/// elsewhere). Called before parallel work that allocates much in worker threads: their
/// allocator arenas cannot reuse what the calling thread freed, and without it the peak
/// resident memory grows by what earlier stages left free (decimation in two blocks on the
/// real liver: 777 MB instead of 444 MB).
void release_free_memory();
} // namespace biomesh
