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
} // namespace biomesh
