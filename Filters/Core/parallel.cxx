#include "parallel.h"

#include <vtkSMPTools.h>

#include <exception>
#include <mutex>

namespace biomesh
{
void parallel_for(int64_t n, int64_t grain, const std::function<void(int64_t, int64_t)>& fn)
{
  if (n <= 0)
  {
    return;
  }
  if (grain < 1)
  {
    grain = 1;
  }
  const int64_t chunks = (n + grain - 1) / grain;
  if (chunks == 1)
  {
    fn(0, n);
    return;
  }
  std::exception_ptr first;
  std::mutex mutex;
  // Each SMP item is one fixed chunk, so chunk boundaries never depend on the thread count.
  vtkSMPTools::For(0, chunks, 1,
    [&](vtkIdType c0, vtkIdType c1)
    {
      for (vtkIdType c = c0; c < c1; ++c)
      {
        {
          std::lock_guard<std::mutex> lock(mutex);
          if (first)
          {
            return;
          }
        }
        try
        {
          const int64_t b = c * grain;
          const int64_t e = b + grain < n ? b + grain : n;
          fn(b, e);
        }
        catch (...)
        {
          std::lock_guard<std::mutex> lock(mutex);
          if (!first)
          {
            first = std::current_exception();
          }
        }
      }
    });
  if (first)
  {
    std::rethrow_exception(first);
  }
}

int parallel_thread_count()
{
  return vtkSMPTools::GetEstimatedNumberOfThreads();
}

const char* parallel_backend()
{
  return vtkSMPTools::GetBackend();
}
} // namespace biomesh
