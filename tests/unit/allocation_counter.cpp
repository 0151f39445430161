// The replaced global operator new (and malloc) behind allocation_counter.h.
#include "allocation_counter.h"

#include <cstdlib>
#include <new>

// The replaced operators pair malloc with free; GCC cannot see that they replace the
// global ones and warns about the pairing.
#pragma GCC diagnostic ignored "-Wmismatched-new-delete"

std::atomic<long> g_allocations{0};
std::atomic<long> g_bytes{0};
std::atomic<bool> g_counting{false};
std::atomic<long> g_mallocs{0};
std::atomic<bool> g_counting_malloc{false};

#if defined(__SANITIZE_ADDRESS__)
// AddressSanitizer owns malloc (a replacement would hand its free foreign blocks); it
// calls a hook on every allocation instead (sanitizer/allocator_interface.h, which GCC's
// packages do not ship).
extern "C" int __sanitizer_install_malloc_and_free_hooks(void (*malloc_hook)(const volatile void*,
                                                                             std::size_t),
                                                         void (*free_hook)(const volatile void*));
namespace {
void countMalloc(const volatile void*, std::size_t) {
  if (g_counting_malloc.load(std::memory_order_relaxed)) g_mallocs.fetch_add(1);
}
void ignoreFree(const volatile void*) {}
// Both hooks are needed: with a null one the call installs nothing (and returns 0).
const int g_hook_installed = __sanitizer_install_malloc_and_free_hooks(countMalloc, ignoreFree);
}  // namespace
#else
extern "C" void* __libc_malloc(std::size_t n);
extern "C" void* malloc(std::size_t n) noexcept {
  if (g_counting_malloc.load(std::memory_order_relaxed)) g_mallocs.fetch_add(1);
  return __libc_malloc(n);
}
#endif

void* operator new(std::size_t n) {
  if (g_counting.load(std::memory_order_relaxed)) {
    g_allocations.fetch_add(1);
    g_bytes.fetch_add(static_cast<long>(n));
  }
  if (void* p = std::malloc(n ? n : 1)) return p;
  throw std::bad_alloc();
}
void* operator new[](std::size_t n) {
  return operator new(n);
}
void* operator new(std::size_t n, std::align_val_t a) {
  if (g_counting.load(std::memory_order_relaxed)) {
    g_allocations.fetch_add(1);
    g_bytes.fetch_add(static_cast<long>(n));
  }
  if (void* p =
          std::aligned_alloc(static_cast<std::size_t>(a), (n + static_cast<std::size_t>(a) - 1) &
                                                              ~(static_cast<std::size_t>(a) - 1)))
    return p;
  throw std::bad_alloc();
}
// The nothrow forms too (libzmq allocates with them): else the library's operator new and
// the free of ours above would be paired, which AddressSanitizer reports.
void* operator new(std::size_t n, const std::nothrow_t&) noexcept {
  try {
    return operator new(n);
  } catch (const std::bad_alloc&) {
    return nullptr;
  }
}
void* operator new[](std::size_t n, const std::nothrow_t& tag) noexcept {
  return operator new(n, tag);
}
void operator delete(void* p, const std::nothrow_t&) noexcept {
  std::free(p);
}
void operator delete[](void* p, const std::nothrow_t&) noexcept {
  std::free(p);
}
void operator delete(void* p) noexcept {
  std::free(p);
}
void operator delete(void* p, std::size_t) noexcept {
  std::free(p);
}
void operator delete[](void* p) noexcept {
  std::free(p);
}
void operator delete[](void* p, std::size_t) noexcept {
  std::free(p);
}
void operator delete(void* p, std::align_val_t) noexcept {
  std::free(p);
}
void operator delete(void* p, std::size_t, std::align_val_t) noexcept {
  std::free(p);
}
