#pragma once
// Shared helpers of the libFuzzer targets: a byte reader and a hard failure that the fuzzer
// reports (an invariant broken without an exception is a bug, not bad input).
#include <cstdint>
#include <cstdio>
#include <cstdlib>

namespace fuzz
{
struct Bytes
{
  const uint8_t* p;
  size_t n, i = 0;
  uint8_t next() { return i < n ? p[i++] : 0; }
  bool empty() const { return i >= n; }
};

[[noreturn]] inline void broken(const char* what)
{
  std::fprintf(stderr, "invariant broken: %s\n", what);
  std::abort();
}
} // namespace fuzz
