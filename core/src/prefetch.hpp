// Internal: asking for memory a pass will read a few steps on. A pass that walks one array in another array's order
// (a mesh in file order read in spatial order, candidates in score order reading their triangles) misses the cache
// on nearly every step; fetching the element it will need kPrefetchAhead steps ahead overlaps those misses.
#pragma once

#include <cstddef>

namespace quadify::detail {

// Measured on 1M-triangle gmsh meshes (docs/PERFORMANCE.md): 16 steps hide most of a miss; 8 or 32, less.
constexpr size_t kPrefetchAhead = 16;

// A hint, with no effect on any result: `p` need not be dereferenceable (nothing is read through it).
template <typename T>
inline void prefetch(const T* p) {
#if defined(__GNUC__)
  __builtin_prefetch(p);
#else
  (void)p;
#endif
}

}  // namespace quadify::detail
