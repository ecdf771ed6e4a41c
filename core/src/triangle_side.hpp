// Internal: which way a triangle runs along one of its sides.
#pragma once

#include <array>

#include "quadify/mesh.hpp"

namespace quadify::detail {

// Whether triangle `tri` runs along its side from `from` to `to` (as opposed to `to` to `from`). Without branches:
// which corner is `from` is anyone's guess, and validation asks it of every edge.
inline bool runs_forward(const std::array<Index, 3>& tri, Index from, Index to) {
  return ((tri[0] == from) & (tri[1] == to)) | ((tri[1] == from) & (tri[2] == to)) |
         ((tri[2] == from) & (tri[0] == to));
}

}  // namespace quadify::detail
