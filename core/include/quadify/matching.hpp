// Minimum-score maximum-cardinality matching of the candidate graph (`--pairing optimal`, Blossom-Quad).
#pragma once

#include <vector>

#include "quadify/control.hpp"
#include "quadify/pairing.hpp"

namespace quadify {

// Among the pairings with the most pairs that use only `candidates` (in any order), one of least total
// score, per connected component of the candidate graph with LEMON's weighted blossom: first a perfect
// matching (an odd component gets a dummy node joined to every triangle, so exactly one stays) of least
// Σ round(score·2^20); if there is none, the general weighted matching with weight C − round(score·Q) and C
// large enough that one more pair always outweighs any score. Deterministic. Polls `control` between
// components only (the solver itself cannot be interrupted); if asked to stop, returns the pairing of the
// components done so far. Practical to about 100k triangles (1–2 s on a 94k gmsh plate, 65 s at 938k).
Pairing optimal_pairing(size_t triangle_count, const std::vector<Candidate>& candidates,
                        const RunControl& control = {});

}  // namespace quadify
