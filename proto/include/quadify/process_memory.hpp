// Memory settings both executables (quadify-server and quadify) apply first thing in main. Kept beside
// packed.hpp, the other piece the two share.
#pragma once

#include <malloc.h>
#include <unistd.h>

#include <cstdlib>

namespace quadify::proto {

// A 1M-triangle call allocates and frees a few hundred MB in large blocks: the file's arrays, gRPC's buffers, the
// parsed messages, the core's arrays. glibc's defaults map every large block afresh and unmap it when freed, trim
// the heap, and give each thread its own heap, so every request page-faulted all of its memory in again, and
// first touches are expensive on VMs (about 4 ms per MB of 4 KiB pages on the one of docs/PERFORMANCE.md: over
// half of the RPC round trip, and the core ran up to twice as fast once its pages were reused). So:
//  - one heap, large blocks from it too, never trimmed (the resident size stays at its peak);
//  - huge pages for malloc (glibc.malloc.hugetlb=1), which glibc reads only at start-up: when GLIBC_TUNABLES is
//    unset the process runs itself again with it set (same pid, same arguments). Setting GLIBC_TUNABLES to
//    anything, even empty, keeps the process as started. With transparent huge pages off it changes nothing.
// The first of the two (no huge pages, no exec): what quadify-server's warm-up relies on, and its test sets.
// Must run before any thread starts.
inline void keep_freed_memory() {
  mallopt(M_ARENA_MAX, 1);
  mallopt(M_MMAP_MAX, 0);
  mallopt(M_TRIM_THRESHOLD, -1);
}

// Both. Must run before any thread starts.
inline void tune_process_memory(char** argv) {
  if (std::getenv("GLIBC_TUNABLES") == nullptr && setenv("GLIBC_TUNABLES", "glibc.malloc.hugetlb=1", 0) == 0) {
    execv("/proc/self/exe", argv);  // returns only on failure: then carry on without huge pages
  }
  keep_freed_memory();
}

}  // namespace quadify::proto
