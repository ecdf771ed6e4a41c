#include "quadify/matching.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <numeric>

#include "lemon_matching.hpp"
#include "quadify/pairing_strategy.hpp"

namespace quadify {
namespace {

// Union-find root with path halving.
Index root(std::vector<Index>& parent, Index t) {
  while (parent[t] != t) t = parent[t] = parent[parent[t]];
  return t;
}

// Matches one connected component of the candidate graph: `nodes` ascending, `edges` indices into candidates.
void match_component(const std::vector<Index>& nodes, const std::vector<size_t>& edges,
                     const std::vector<Candidate>& candidates, std::vector<int32_t>& local, Pairing& pairing) {
  for (size_t i = 0; i < nodes.size(); ++i) local[nodes[i]] = static_cast<int32_t>(i);
  double lo = candidates[edges[0]].score, hi = lo;
  for (size_t e : edges) {
    lo = std::min(lo, candidates[e].score);
    hi = std::max(hi, candidates[e].score);
  }
  // First a perfect matching of the component (plus, when it is odd, a dummy node joined to every triangle,
  // which leaves the one triangle whose absence costs least) of maximum weight −q, q = round((score − lo)·Q):
  // it exists in nearly every component and LEMON finds it faster than the general matching, for which the
  // weights must carry the cardinality too.
  const double span = hi - lo;
  const int32_t count = static_cast<int32_t>(nodes.size());
  const bool odd = count % 2 == 1;
  std::vector<int32_t> ends;
  std::vector<int64_t> weights;
  ends.reserve(2 * (edges.size() + (odd ? nodes.size() : 0)));
  weights.reserve(edges.size() + (odd ? nodes.size() : 0));
  constexpr double kQuantum = double(1 << 20);
  for (size_t e : edges) {
    const Candidate& cand = candidates[e];
    ends.push_back(local[cand.t0]);
    ends.push_back(local[cand.t1]);
    weights.push_back(-std::llround((cand.score - lo) * kQuantum));
  }
  if (odd) {
    for (int32_t i = 0; i < count; ++i) {
      ends.push_back(i);
      ends.push_back(count);
      weights.push_back(0);
    }
  }
  std::vector<int32_t> mate = detail::max_weight_perfect_matching(count + (odd ? 1 : 0), ends, weights);
  if (!mate.empty()) {
    mate.resize(nodes.size());
    for (int32_t& m : mate)
      if (m == count) m = kNone;  // the dummy's mate stays a triangle
  } else {
    // No (near-)perfect matching: weight C − q, where C > (|V|/2 + 1)·Q·span makes every maximum-weight
    // matching a maximum-cardinality one (an augmenting path adds one pair and changes at most |V|/2 + 1
    // scores), and among those one of least Σq. LEMON scales integer duals by 4; Q halves until 4·(|V|/2)·C
    // stays below 2^62.
    const int64_t half = static_cast<int64_t>(nodes.size() / 2) + 2;
    double quantum = kQuantum;
    auto weight_scale = [&](double q) { return half * (static_cast<int64_t>(std::ceil(q * span)) + 1) + 1; };
    while (quantum > 1 && 4.0 * double(half) * double(weight_scale(quantum)) > std::ldexp(1.0, 62)) quantum /= 2;
    const int64_t c = weight_scale(quantum);
    ends.resize(2 * edges.size());
    weights.resize(edges.size());
    for (size_t i = 0; i < edges.size(); ++i)
      weights[i] = c - std::llround((candidates[edges[i]].score - lo) * quantum);
    mate = detail::max_weight_matching(count, ends, weights);
  }
  for (size_t i = 0; i < nodes.size(); ++i) {
    if (mate[i] == kNone) continue;
    const Index t = nodes[i], u = nodes[static_cast<size_t>(mate[i])];
    pairing.mate[t] = static_cast<int32_t>(u);
    if (t < u) ++pairing.pairs;
  }
}

}  // namespace

Pairing optimal_pairing(size_t triangle_count, const std::vector<Candidate>& candidates, const RunControl& control) {
  Pairing pairing;
  pairing.mate.assign(triangle_count, kNone);
  if (candidates.empty()) return pairing;

  // Connected components of the candidate graph (regions and tagged edges split it), each matched alone: the
  // objective adds up over components, and each gets weights sized to it.
  std::vector<Index> parent(triangle_count);
  std::iota(parent.begin(), parent.end(), Index{0});
  for (const Candidate& c : candidates) {
    const Index a = root(parent, c.t0), b = root(parent, c.t1);
    if (a != b) parent[std::max(a, b)] = std::min(a, b);  // the root is the component's smallest triangle
  }
  std::vector<Index> component(triangle_count);
  std::vector<size_t> edge_count(triangle_count, 0);
  for (size_t t = 0; t < triangle_count; ++t) component[t] = root(parent, static_cast<Index>(t));
  for (const Candidate& c : candidates) ++edge_count[component[c.t0]];

  // Bucket triangles and candidates by component (counting sort keeps both in ascending / input order).
  std::vector<size_t> node_start(triangle_count + 1, 0), edge_start(triangle_count + 1, 0);
  for (size_t t = 0; t < triangle_count; ++t) {
    ++node_start[component[t] + 1];
    edge_start[t + 1] = edge_start[t] + edge_count[t];
  }
  for (size_t t = 0; t < triangle_count; ++t) node_start[t + 1] += node_start[t];
  std::vector<Index> nodes(triangle_count);
  std::vector<size_t> edges(candidates.size());
  {
    std::vector<size_t> fill(node_start.begin(), node_start.end() - 1);
    for (size_t t = 0; t < triangle_count; ++t) nodes[fill[component[t]]++] = static_cast<Index>(t);
    std::copy(edge_start.begin(), edge_start.end() - 1, fill.begin());
    for (size_t e = 0; e < candidates.size(); ++e) edges[fill[component[candidates[e].t0]]++] = e;
  }

  std::vector<int32_t> local(triangle_count, kNone);
  size_t done = 0;
  for (size_t r = 0; r < triangle_count; ++r) {
    if (edge_count[r] == 0) continue;
    if (!control.keep_going(Stage::kPairing, done, triangle_count)) return pairing;
    const std::vector<Index> comp_nodes(nodes.begin() + node_start[r], nodes.begin() + node_start[r + 1]);
    const std::vector<size_t> comp_edges(edges.begin() + edge_start[r], edges.begin() + edge_start[r + 1]);
    match_component(comp_nodes, comp_edges, candidates, local, pairing);
    done += comp_nodes.size();
  }
  return pairing;
}

PairingResult optimal_strategy(const PairingInput& input) {
  const size_t n = input.mesh.triangles.size();
  if (input.input_triangle.empty()) return {optimal_pairing(n, input.sorted, input.control), false};
  // The blossom's choice among equal optima depends on the numbering: it matches in the input's.
  const auto& id = input.input_triangle;
  std::vector<Candidate> candidates(input.sorted.size());
  for (size_t i = 0; i < candidates.size(); ++i) {
    const Candidate& c = input.sorted[i];
    candidates[i] = {c.score, id[c.t0], id[c.t1]};
  }
  const Pairing in_input = optimal_pairing(n, candidates, input.control);
  std::vector<Index> rank(n);
  for (size_t t = 0; t < n; ++t) rank[id[t]] = static_cast<Index>(t);
  PairingResult result{{std::vector<int32_t>(n, kNone), in_input.pairs}, false};
  for (size_t t = 0; t < n; ++t) {
    const int32_t m = in_input.mate[id[t]];
    if (m != kNone) result.pairing.mate[t] = static_cast<int32_t>(rank[m]);
  }
  return result;
}

}  // namespace quadify
