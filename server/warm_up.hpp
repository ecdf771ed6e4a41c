// What a fresh quadify-server does before it reports SERVING: touch the heap pages its first large request would
// otherwise fault in (README, "Start-up and readiness"; docs/PERFORMANCE.md, "The first call to a fresh server").
#pragma once

#include <cstddef>

namespace quadify::server {

// quadify-server's --prefault-mb: a little more than one 1M-triangle request's peak (docs/PERFORMANCE.md).
inline constexpr size_t kDefaultPrefaultMb = 256;

// Allocates `bytes` of heap, writes one byte to each of its pages on `threads` threads, and frees it. With the
// memory settings of quadify/process_memory.hpp (one heap, large blocks from it too, never trimmed) the pages stay
// resident and later allocations of any thread reuse them, so a request up to about that size no longer pays the
// kernel's zeroing of fresh pages (a quarter of a first 1M-triangle call's CPU on the VM of PERFORMANCE.md).
// Without those settings the block would go back to the kernel when freed and this would only cost time.
// Returns false if the block could not be allocated (nothing is touched then).
bool prefault_heap(size_t bytes, unsigned threads);

// The process's resident memory (VmRSS), in bytes; 0 if /proc cannot tell.
size_t resident_bytes();

}  // namespace quadify::server
