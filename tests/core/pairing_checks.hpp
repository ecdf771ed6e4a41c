// Shared by repair_test and matching_test: preparing a mesh's candidates and checking a pairing's invariants.
#pragma once

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <set>
#include <utility>

#include "quadify/field.hpp"
#include "quadify/pairing.hpp"
#include "quadify/validation.hpp"

namespace quadify::testing {

struct Scored {
  TriMesh mesh;
  TriAdjacency adjacency;
  std::vector<Candidate> sorted;
};

inline Scored scored(TriMesh mesh, const DirectionField& field, double weight) {
  Scored s;
  MeshCheck check = validate_and_orient(mesh);
  EXPECT_TRUE(check.status.is_ok()) << check.status.message();
  s.mesh = std::move(mesh);
  s.adjacency = std::move(check.adjacency);
  EXPECT_TRUE(score_candidates(s.mesh, s.adjacency, field, weight, s.sorted));
  sort_candidates(s.sorted);
  return s;
}

// Boundary-aligned field as the pipeline's default.
inline Scored scored(TriMesh mesh, double weight = 0.5) {
  MeshCheck check = validate_and_orient(mesh);
  const DirectionField field =
      DirectionField::from_samples(boundary_samples(mesh, check.adjacency), choose_grid(mesh), Averaging::kCross);
  return scored(std::move(mesh), field, weight);
}

inline std::map<std::pair<Index, Index>, double> candidate_scores(const std::vector<Candidate>& candidates) {
  std::map<std::pair<Index, Index>, double> out;
  for (const Candidate& c : candidates) out[{c.t0, c.t1}] = c.score;
  return out;
}

// A valid pairing: mutual, `pairs` right, and every pair a candidate (adjacent, same region, not across a
// tagged edge, strictly convex). Returns its total score.
inline double expect_valid(const Pairing& p, const std::vector<Candidate>& candidates, const std::string& name) {
  const auto scores = candidate_scores(candidates);
  size_t pairs = 0;
  double total = 0;
  for (size_t t = 0; t < p.mate.size(); ++t) {
    const int32_t m = p.mate[t];
    if (m == kNone) continue;
    EXPECT_EQ(p.mate[m], static_cast<int32_t>(t)) << name << ": mate of " << t << " not mutual";
    if (m < static_cast<int32_t>(t)) continue;
    ++pairs;
    const auto it = scores.find({static_cast<Index>(t), static_cast<Index>(m)});
    EXPECT_NE(it, scores.end()) << name << ": pair (" << t << ", " << m << ") is not a candidate";
    if (it != scores.end()) total += it->second;
  }
  EXPECT_EQ(pairs, p.pairs) << name;
  return total;
}

// Regions (the whole mesh when it has none) with an odd number of triangles.
inline size_t odd_regions(const TriMesh& mesh) {
  if (mesh.regions.empty()) return mesh.triangles.size() % 2;
  std::map<int32_t, size_t> count;
  for (int32_t r : mesh.regions) ++count[r];
  return static_cast<size_t>(std::count_if(count.begin(), count.end(), [](const auto& c) { return c.second % 2; }));
}

// A strip of four triangles t0–t1–t2–t3 over the unit squares [0,1]² and [1,2]²: t0 and t1 make the left
// square, t2 and t3 the right one, and t1 + t2 the parallelogram (1,0) (2,0) (1,1) (0,1) across the edge
// (1,0)–(1,1).
inline TriMesh four_triangle_strip() {
  TriMesh mesh;
  mesh.vertices = {Point3(0, 0, 0), Point3(1, 0, 0), Point3(2, 0, 0),
                   Point3(0, 1, 0), Point3(1, 1, 0), Point3(2, 1, 0)};
  mesh.triangles = {{0, 1, 3}, {1, 4, 3}, {1, 2, 4}, {2, 5, 4}};
  return mesh;
}

}  // namespace quadify::testing
