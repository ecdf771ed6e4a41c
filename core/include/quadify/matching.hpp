// Minimum-score maximum-cardinality matching of the candidate graph (`--pairing optimal`, Blossom-Quad).
#pragma once

#include <vector>

#include "quadify/control.hpp"
#include "quadify/pairing.hpp"

namespace quadify {

// Among the pairings with the most pairs that use only `candidates` (in any order), one of least total
// score: LEMON's weighted blossom (MaxWeightedMatching) per connected component of the candidate graph, with
// integer weight C − round(score·Q) and C large enough that one more pair always outweighs any score.
// Scores are compared to a resolution of 1/Q (Q = 2^20 unless the component is so large that 64-bit weights
// would overflow). Deterministic. Polls `control` between components only (the solver itself cannot be
// interrupted); if asked to stop, returns the pairing of the components done so far.
Pairing optimal_pairing(size_t triangle_count, const std::vector<Candidate>& candidates,
                        const RunControl& control = {});

}  // namespace quadify
