#include "erd/core/memory.h"

#include <cstdlib>

#include <sys/mman.h>

namespace erd::core {
namespace {
constexpr std::size_t kMapThreshold = std::size_t{256} << 10;
}

void* allocate_large(std::size_t bytes) {
  if (bytes >= kMapThreshold) {
    void* p = ::mmap(nullptr, bytes, PROT_READ | PROT_WRITE,
                     MAP_PRIVATE | MAP_ANONYMOUS | MAP_POPULATE, -1, 0);
    if (p == MAP_FAILED) throw std::bad_alloc();
    return p;
  }
  void* p = std::malloc(bytes == 0 ? 1 : bytes);
  if (!p) throw std::bad_alloc();
  return p;
}

void deallocate_large(void* p, std::size_t bytes) noexcept {
  if (!p) return;
  if (bytes >= kMapThreshold) {
    ::munmap(p, bytes);
  } else {
    std::free(p);
  }
}

}  // namespace erd::core
