#include "memory_budget.h"

#include <atomic>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <unistd.h>
#if defined(__GLIBC__)
#include <malloc.h>
#endif

#include "errors.h"

namespace biomesh
{
namespace
{
std::atomic<int64_t> explicitLimit{ 0 };

int64_t physical_bytes()
{
  const long pages = sysconf(_SC_PHYS_PAGES), size = sysconf(_SC_PAGE_SIZE);
  return pages > 0 && size > 0 ? int64_t(pages) * int64_t(size) : (int64_t(16) << 30);
}
} // namespace

int64_t memory_limit_bytes()
{
  const int64_t e = explicitLimit.load();
  if (e > 0)
    return e;
  if (const char* s = std::getenv("BIOMESH_MEMORY_LIMIT_MB"))
  {
    char* end = nullptr;
    const double mb = std::strtod(s, &end);
    if (end != s && mb > 0 && std::isfinite(mb))
      return int64_t(mb * 1024.0 * 1024.0);
  }
  return int64_t(0.9 * double(physical_bytes()));
}

void set_memory_limit_bytes(int64_t bytes)
{
  explicitLimit.store(bytes > 0 ? bytes : 0);
}

void check_memory(const std::string& stage, double bytes)
{
  const int64_t limit = memory_limit_bytes();
  if (std::isfinite(bytes) && bytes >= 0 && bytes <= double(limit))
    return;
  char buf[320];
  std::snprintf(buf, sizeof buf,
    "%s would need about %.0f MiB, more than the memory limit of %.0f MiB (set "
    "BIOMESH_MEMORY_LIMIT_MB or --memory-limit to change it; resampling the volume coarser "
    "needs less)",
    stage.c_str(), std::isfinite(bytes) ? bytes / 1048576.0 : 1e18, double(limit) / 1048576.0);
  throw MemoryLimitError(buf);
}

void release_free_memory()
{
#if defined(__GLIBC__)
  malloc_trim(0);
#endif
}
} // namespace biomesh
