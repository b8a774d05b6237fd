// Counts heap bytes in use and their peak, so benchmarks can report the memory a fit needs.
// Replaces the global operator new/delete of the benchmark binary only.
#include <malloc.h>
#include <atomic>
#include <cstdlib>
#include <new>

namespace bsolid::bench {
std::atomic<long long> g_in_use{0}, g_peak{0};
}

namespace {
void note(long long delta) {
  using namespace bsolid::bench;
  const long long now = g_in_use.fetch_add(delta) + delta;
  long long peak = g_peak.load();
  while (now > peak && !g_peak.compare_exchange_weak(peak, now)) {
  }
}
}  // namespace

void* operator new(std::size_t n) {
  void* p = std::malloc(n ? n : 1);
  if (!p) throw std::bad_alloc();
  note(static_cast<long long>(malloc_usable_size(p)));
  return p;
}
void* operator new[](std::size_t n) {
  return operator new(n);
}
void operator delete(void* p) noexcept {
  if (!p) return;
  note(-static_cast<long long>(malloc_usable_size(p)));
  std::free(p);
}
void operator delete[](void* p) noexcept {
  operator delete(p);
}
void operator delete(void* p, std::size_t) noexcept {
  operator delete(p);
}
void operator delete[](void* p, std::size_t) noexcept {
  operator delete(p);
}
