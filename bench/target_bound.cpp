// Can any pairing of a mesh meet a mean-e_g ceiling and a mean-e_d ceiling together while forming at least a given
// number of quads? A Lagrangian lower bound answers "no" with a proof (issue 4's repair targets, docs/QUALITY.md).
//
// Only candidate pairs can be quads (strictly convex, within a region, not across a tagged edge), so a pairing is a
// matching M of the candidate graph. If M has |M| >= m quads with mean e_g <= G and mean e_d <= D, then for any
// λ in [0, 1] and μ >= 0, with c_q = λ·(e_g,q − G) + (1 − λ)·(e_d,q − D):
//     Σ_{q∈M} (c_q − μ) + μ·m  =  Σ_{q∈M} c_q − μ·(|M| − m)  <=  0.
// So if L(λ, μ) = min over all matchings M' of Σ_{q∈M'} (c_q − μ), plus μ·m, is > 0, no such M exists. The minimum
// is a maximum-weight matching with weights μ − c_q (LEMON's weighted blossom, on integers: c scaled by 2^30, so
// the rounding moves L by at most |M'|·2^-30, which the verdict allows for). L is concave in μ, so μ is found by a
// golden-section search for each λ of a small grid; no further λ is tried once one gives a positive L.
//
// Run: build/bench/target_bound MESH FIELD_SPEC MAX_E_G MAX_E_D MIN_QUADS [LAMBDAS]  (LAMBDAS: how many of the nine
// λ values to try, 1 … 9, default 9; each costs about 22 weighted matchings)
// Prints one JSON object: the best (λ, μ, L), whether it proves the ceilings unreachable, the run time, and a
// witness: a pairing one of the relaxations found that meets both ceilings with enough quads (proof that they can
// hold together), or null. The search stops at the first proof either way.
// With --max-pairs instead of the ceilings: the largest number of quads any pairing can form (LEMON, unit weights).
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "lemon_matching.hpp"
#include "mesh_case.hpp"
#include "quadify/pairing.hpp"
#include "quadify/pipeline.hpp"
#include "quadify/validation.hpp"

using namespace quadify;

namespace {

constexpr double kScale = 1073741824.0;  // 2^30

struct Graph {
  int32_t nodes = 0;
  std::vector<int32_t> ends;
  std::vector<double> e_g, e_d;
};

// A pairing the relaxation found that meets both ceilings with at least m quads: proof that they can hold together.
struct Witness {
  bool found = false;
  size_t quads = 0;
  double mean_e_g = 0, mean_e_d = 0;
};

// L(λ, μ) for ceilings G and D and at least m quads; records the relaxation's matching in `witness` if it is one.
double lagrangian(const Graph& g, double lambda, double mu, double G, double D, double m, Witness& witness) {
  std::vector<int64_t> weights(g.e_g.size());
  for (size_t i = 0; i < weights.size(); ++i) {
    const double c = lambda * (g.e_g[i] - G) + (1 - lambda) * (g.e_d[i] - D);
    weights[i] = std::llround((mu - c) * kScale);
  }
  const std::vector<int32_t> mate = detail::max_weight_matching(g.nodes, g.ends, weights);
  if (mate.empty()) return -INFINITY;
  // Σ (c_q − μ) over the matching found, in exact (unrounded) terms.
  double sum = 0, sum_g = 0, sum_d = 0;
  size_t pairs = 0;
  for (size_t i = 0; i < weights.size(); ++i) {
    if (mate[g.ends[2 * i]] != g.ends[2 * i + 1]) continue;
    sum += lambda * (g.e_g[i] - G) + (1 - lambda) * (g.e_d[i] - D) - mu;
    sum_g += g.e_g[i];
    sum_d += g.e_d[i];
    ++pairs;
  }
  const double n = static_cast<double>(pairs);
  if (!witness.found && n >= m && n > 0 && sum_g / n <= G && sum_d / n <= D)
    witness = {true, pairs, sum_g / n, sum_d / n};
  // The matching is optimal for the rounded weights; the true minimum is at most |M'|·2^-30 below its true value.
  return sum - static_cast<double>(pairs) / kScale + mu * m;
}

}  // namespace

int main(int argc, char** argv) {
  const bool max_pairs_only = argc == 4 && std::string(argv[3]) == "--max-pairs";
  if (argc != 6 && argc != 7 && !max_pairs_only) {
    std::fprintf(
        stderr,
        "usage: %s MESH FIELD_SPEC MAX_E_G MAX_E_D MIN_QUADS [LAMBDAS]\n       %s MESH FIELD_SPEC --max-pairs\n",
        argv[0], argv[0]);
    return 2;
  }
  const int lambdas = argc == 7 ? std::clamp(std::stoi(argv[6]), 1, 9) : 9;
  const auto started = std::chrono::steady_clock::now();
  const double G = max_pairs_only ? 0 : std::stod(argv[3]), D = max_pairs_only ? 0 : std::stod(argv[4]),
               m = max_pairs_only ? 0 : std::stod(argv[5]);
  TriMesh mesh;
  ConvertOptions options;
  if (const int failed = bench::load_mesh_case(argv[1], argv[2], mesh, options.field)) return failed;
  MeshCheck check = validate_and_orient(mesh);
  if (!check.status.is_ok()) {
    std::fprintf(stderr, "%s\n", check.status.message().c_str());
    return 3;
  }
  DirectionField field;
  if (const Status s = build_field(mesh, check.adjacency, options.field, {}, 0, field); !s.is_ok()) {
    std::fprintf(stderr, "%s\n", s.message().c_str());
    return 3;
  }
  // The same candidates twice: scored by e_g alone (a = 0) and by e_d alone (a = 1), in the same (t0, t1) order.
  std::vector<Candidate> by_shape, by_direction;
  score_candidates(mesh, check.adjacency, field, 0.0, by_shape);
  score_candidates(mesh, check.adjacency, field, 1.0, by_direction);
  if (by_shape.size() != by_direction.size()) {
    std::fprintf(stderr, "candidate sets differ: %zu vs %zu\n", by_shape.size(), by_direction.size());
    return 4;
  }
  Graph graph;
  graph.nodes = static_cast<int32_t>(mesh.triangles.size());
  for (size_t i = 0; i < by_shape.size(); ++i) {
    if (by_shape[i].t0 != by_direction[i].t0 || by_shape[i].t1 != by_direction[i].t1) {
      std::fprintf(stderr, "candidate order differs at %zu\n", i);
      return 4;
    }
    graph.ends.push_back(static_cast<int32_t>(by_shape[i].t0));
    graph.ends.push_back(static_cast<int32_t>(by_shape[i].t1));
    graph.e_g.push_back(by_shape[i].score);
    graph.e_d.push_back(by_direction[i].score);
  }

  if (max_pairs_only) {  // the most quads any pairing can have: a maximum-cardinality matching (unit weights)
    const std::vector<int32_t> mate =
        detail::max_weight_matching(graph.nodes, graph.ends, std::vector<int64_t>(graph.e_g.size(), 1));
    if (mate.empty()) return 5;
    size_t matched = 0;
    for (int32_t v : mate) matched += v >= 0;
    std::printf("{\"triangles\": %d, \"candidates\": %zu, \"max_pairs\": %zu}\n", graph.nodes, graph.e_g.size(),
                matched / 2);
    return 0;
  }

  // For each λ, a golden-section search for the μ in [0, 64] that maximises L (concave in μ). μ prices one more
  // quad; forcing in the last quads takes long alternating paths, which can cost far more than one quad's score.
  // Any μ gives a valid bound, so a μ beyond the range only weakens it.
  double best = -INFINITY, best_lambda = 0, best_mu = 0;
  Witness witness;
  int evaluations = 0;
  const double phi = (std::sqrt(5.0) - 1) / 2;
  const double lambda_order[] = {0.5, 0.3, 0.7, 0.1, 0.9, 0.2, 0.4, 0.6, 0.8};
  for (int li = 0; li < lambdas; ++li) {
    const double lambda = lambda_order[li];
    double lo = 0, hi = 64;
    double x1 = hi - phi * (hi - lo), x2 = lo + phi * (hi - lo);
    double f1 = lagrangian(graph, lambda, x1, G, D, m, witness), f2 = lagrangian(graph, lambda, x2, G, D, m, witness);
    evaluations += 2;
    for (int it = 0; it < 20; ++it) {
      if (f1 < f2) {
        lo = x1;
        x1 = x2;
        f1 = f2;
        x2 = lo + phi * (hi - lo);
        f2 = lagrangian(graph, lambda, x2, G, D, m, witness);
      } else {
        hi = x2;
        x2 = x1;
        f2 = f1;
        x1 = hi - phi * (hi - lo);
        f1 = lagrangian(graph, lambda, x1, G, D, m, witness);
      }
      ++evaluations;
    }
    const double f = std::max(f1, f2);
    if (f > best) {
      best = f;
      best_lambda = lambda;
      best_mu = f1 >= f2 ? x1 : x2;
    }
    if (best > 0 || witness.found) break;
  }
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
  std::printf(
      "{\"unreachable\": %s, \"bound\": %.6g, \"lambda\": %.2f, \"mu\": %.6g, \"candidates\": %zu, "
      "\"min_quads\": %.0f, \"max_e_g\": %.6g, \"max_e_d\": %.6g, \"evaluations\": %d, \"seconds\": %.2f, "
      "\"witness\": ",
      best > 0 ? "true" : "false", best, best_lambda, best_mu, graph.e_g.size(), m, G, D, evaluations, seconds);
  if (witness.found)
    std::printf("{\"quads\": %zu, \"mean_e_g\": %.6g, \"mean_e_d\": %.6g}}\n", witness.quads, witness.mean_e_g,
                witness.mean_e_d);
  else
    std::printf("null}\n");
  return 0;
}
