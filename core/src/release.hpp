// Freeing a vector's memory at once.
#pragma once

#include <vector>

namespace quadify::detail {

// Frees v's memory now. (`v = {}` does not: it assigns an empty initializer list, which keeps the capacity.)
template <typename T>
void release(std::vector<T>& v) {
  std::vector<T>().swap(v);
}

}  // namespace quadify::detail
