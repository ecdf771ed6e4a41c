// The pipeline runs a planar mesh in spatial order (core/src/spatial_order.*) and maps the result back: a mesh
// whose vertices and triangles are numbered differently gives the same result, in its own numbering.
#include <gtest/gtest.h>

#include <algorithm>
#include <bit>
#include <map>
#include <numeric>
#include <random>
#include <set>
#include <string>
#include <vector>

#include "fixtures.hpp"
#include "pipeline_numbering.hpp"
#include "quadify/pairing.hpp"
#include "quadify/pipeline.hpp"
#include "quadify/validation.hpp"
#include "spatial_order.hpp"

namespace quadify {
namespace {

// `mesh` with its vertices and triangles permuted at random: new vertex i is vertex vertex_input[i] of the
// original, new triangle t is triangle triangle_input[t] (corners in the same order).
struct Shuffled {
  TriMesh mesh;
  std::vector<Index> vertex_input, triangle_input;
};

Shuffled shuffled(const TriMesh& mesh, uint32_t seed) {
  std::mt19937 rng(seed);
  Shuffled s;
  s.vertex_input.resize(mesh.vertices.size());
  s.triangle_input.resize(mesh.triangles.size());
  std::iota(s.vertex_input.begin(), s.vertex_input.end(), Index{0});
  std::iota(s.triangle_input.begin(), s.triangle_input.end(), Index{0});
  std::shuffle(s.vertex_input.begin(), s.vertex_input.end(), rng);
  std::shuffle(s.triangle_input.begin(), s.triangle_input.end(), rng);
  std::vector<Index> vertex_rank(mesh.vertices.size());
  for (size_t i = 0; i < s.vertex_input.size(); ++i) vertex_rank[s.vertex_input[i]] = static_cast<Index>(i);
  for (Index v : s.vertex_input) s.mesh.vertices.push_back(mesh.vertices[v]);
  for (Index t : s.triangle_input) {
    const auto& tri = mesh.triangles[t];
    s.mesh.triangles.push_back({vertex_rank[tri[0]], vertex_rank[tri[1]], vertex_rank[tri[2]]});
    if (!mesh.regions.empty()) s.mesh.regions.push_back(mesh.regions[t]);
  }
  for (const TaggedEdge& e : mesh.tagged_edges)
    s.mesh.tagged_edges.push_back({vertex_rank[e.v0], vertex_rank[e.v1], e.tag});
  return s;
}

// A result by what it is, not how it is numbered: each element keyed by its source triangles, with its corners
// (as vertex ids of one numbering) from its smallest corner on, and its region.
struct Canonical {
  std::map<std::array<int32_t, 2>, std::pair<std::vector<Index>, int32_t>> elements;
  std::set<std::array<int64_t, 3>> tagged_edges;
  bool operator==(const Canonical&) const = default;
};

// `vertex`, `triangle`: the result's vertex and triangle ids to the ones compared (identity: empty).
Canonical canonical(const QuadMesh& m, const std::vector<Index>& vertex, const std::vector<Index>& triangle) {
  auto v_id = [&](Index v) { return vertex.empty() ? v : vertex[v]; };
  auto t_id = [&](int32_t t) { return t == kNone || triangle.empty() ? t : static_cast<int32_t>(triangle[t]); };
  auto element = [&](std::vector<Index> corners) {
    for (Index& c : corners) c = v_id(c);
    std::rotate(corners.begin(), std::min_element(corners.begin(), corners.end()), corners.end());
    return corners;
  };
  Canonical c;
  for (size_t q = 0; q < m.quads.size(); ++q) {
    std::array<int32_t, 2> key{t_id(m.quad_sources[q][0]), t_id(m.quad_sources[q][1])};
    std::sort(key.begin(), key.end());
    c.elements[key] = {element({m.quads[q].begin(), m.quads[q].end()}),
                       m.quad_regions.empty() ? -1 : m.quad_regions[q]};
  }
  for (size_t t = 0; t < m.triangles.size(); ++t) {
    c.elements[{kNone, t_id(m.triangle_sources[t])}] = {element({m.triangles[t].begin(), m.triangles[t].end()}),
                                                        m.triangle_regions.empty() ? -1 : m.triangle_regions[t]};
  }
  for (const TaggedEdge& e : m.tagged_edges)
    c.tagged_edges.insert({std::min(v_id(e.v0), v_id(e.v1)), std::max(v_id(e.v0), v_id(e.v1)), e.tag});
  return c;
}

std::vector<testing::NamedMesh> fixtures() {
  std::vector<testing::NamedMesh> meshes = testing::irregular_meshes();
  testing::NamedMesh tagged{"perturbed_20x20_tagged", testing::perturbed_grid(20, 20, 0.2, 7)};
  for (Index i = 0; i < 20; ++i) tagged.mesh.tagged_edges.push_back({10 * 21 + i, 10 * 21 + i + 1, 5});
  meshes.push_back(std::move(tagged));
  return meshes;
}

// The vertices come in the order the ordered triangles first use them, then the unused ones in input order: what a
// serial walk over the triangles gives, whatever the thread count (the order is found in parallel blocks), on a
// shuffled mesh of several blocks with unused vertices at both ends and in the middle.
TEST(SpatialOrder, VerticesInOrderOfFirstUseOnAnyThreadCount) {
  Shuffled s = shuffled(testing::perturbed_grid(150, 150, 0.2, 5), 11);  // 45,000 triangles: two blocks and a part
  TriMesh& mesh = s.mesh;
  for (const int part : {0, 1, 2}) {  // an unused vertex inserted first, in the middle, last: the ids above shift
    const auto at = static_cast<Index>(mesh.vertices.size() * part / 2);
    mesh.vertices.insert(mesh.vertices.begin() + at, Point3(0.5, 0.5, 0));
    for (auto& tri : mesh.triangles)
      for (Index& v : tri) v += v >= at;
  }
  for (const int threads : {1, 2, 3}) {
    const detail::SpatialOrder order = detail::spatial_order(mesh, threads);
    std::vector<Index> expected;  // the serial walk
    std::vector<uint8_t> seen(mesh.vertices.size(), 0);
    for (const Index t : order.triangles.input)
      for (const Index v : mesh.triangles[t])
        if (!seen[v]++) expected.push_back(v);
    ASSERT_EQ(expected.size(), mesh.vertices.size() - 3);
    for (Index v = 0; v < mesh.vertices.size(); ++v)
      if (!seen[v]) expected.push_back(v);
    ASSERT_EQ(expected.size(), mesh.vertices.size());
    EXPECT_EQ(order.vertices.input, expected) << threads << " threads";
    for (size_t i = 0; i < expected.size(); ++i)
      ASSERT_EQ(order.vertices.rank[order.vertices.input[i]], i) << threads << " threads";
  }
}

// TriangleCodes gives each triangle the code triangle_order sorts by: sorting by (code, index) is that order, on a
// shuffled planar mesh and on the same mesh bent into a saddle (3D codes).
TEST(SpatialOrder, TriangleCodesSortAsTriangleOrder) {
  TriMesh mesh = shuffled(testing::perturbed_grid(60, 40, 0.2, 3), 5).mesh;
  for (const bool bent : {false, true}) {
    if (bent)
      for (Point3& p : mesh.vertices) p.z() = 0.02 * (p.x() - 30) * (p.y() - 20);
    const detail::TriangleCodes codes(mesh, 2);
    std::vector<std::pair<uint64_t, Index>> keyed;
    for (Index t = 0; t < mesh.triangles.size(); ++t) keyed.push_back({codes(t), t});
    std::sort(keyed.begin(), keyed.end());
    std::vector<Index> by_codes;
    for (const auto& [code, t] : keyed) by_codes.push_back(t);
    EXPECT_EQ(by_codes, detail::triangle_order(mesh, 1)) << (bent ? "saddle" : "planar");
  }
}

TEST(SpatialOrder, ShuffledMeshGivesTheSameResultInItsOwnNumberingForEveryPairing) {
  const auto meshes = fixtures();
  size_t gmsh_made = 0;
  for (const auto& m : meshes) gmsh_made += m.name.ends_with(".msh");
  ASSERT_GE(gmsh_made, 5u) << "the gmsh-made fixtures in tests/data were not read";
  for (const auto& [name, mesh] : meshes) {
    const Shuffled s = shuffled(mesh, 12);
    for (const PairingStrategy pairing :
         {PairingStrategy::kGreedy, PairingStrategy::kRepair, PairingStrategy::kOptimal}) {
      for (const FieldSource source : {FieldSource::kGrid, FieldSource::kBoundary}) {
        const std::string what = name + " pairing " + std::to_string(static_cast<int>(pairing)) + " field " +
                                 std::to_string(static_cast<int>(source));
        ConvertOptions options;
        options.pairing = pairing;
        options.field.source = source;
        options.field.grid = testing::uniform_grid(30);
        const ConvertResult a = convert(mesh, options);
        const ConvertResult b = convert(s.mesh, options);
        ASSERT_TRUE(a.status.is_ok() && b.status.is_ok()) << what << ": " << a.status.message() << b.status.message();
        ASSERT_GT(a.mesh.quads.size(), 0u) << what;
        // The same elements from the same source triangles with the same corners, regions and tagged edges.
        EXPECT_TRUE(canonical(a.mesh, {}, {}) == canonical(b.mesh, s.vertex_input, s.triangle_input)) << what;
        // The shuffled run's vertices are its input's, in its input's order.
        ASSERT_EQ(b.mesh.vertices.size(), s.mesh.vertices.size()) << what;
        EXPECT_TRUE(std::equal(b.mesh.vertices.begin(), b.mesh.vertices.end(), s.mesh.vertices.begin())) << what;
        // Figures: sums in another order may differ in the last bits only.
        const Metrics &x = a.metrics, &y = b.metrics;
        EXPECT_EQ(x.quads, y.quads) << what;
        EXPECT_EQ(x.triangles, y.triangles) << what;
        EXPECT_NEAR(x.mean_e_g, y.mean_e_g, 1e-12) << what;
        EXPECT_NEAR(x.mean_e_d, y.mean_e_d, 1e-12) << what;
        EXPECT_DOUBLE_EQ(x.e_t, y.e_t) << what;
        EXPECT_NEAR(x.min_scaled_jacobian, y.min_scaled_jacobian, 1e-12) << what;
        EXPECT_EQ(a.warnings, b.warnings) << what;
      }
    }
  }
}

// convert() runs a mesh of fewer than kMinTrianglesInSpatialOrder triangles in its own numbering, a larger one in
// spatial order: either gives the other's result, bit for bit (elements, their sources, regions and tagged edges, the
// vertices, every metric and warning), for every pairing, with and without the all-quad split and smoothing, on the
// fixtures, a structured grid (rows of equal scores: the tie order decides the pairs) and shuffled copies of them
// (numbered in no spatial order, as gmsh numbers its meshes).
TEST(SpatialOrder, InputAndSpatialNumberingGiveTheSameResultBitForBit) {
  std::vector<testing::NamedMesh> meshes = fixtures();
  meshes.push_back({"structured_24x24", testing::structured_grid(24, 24)});
  size_t compared = 0;
  for (const auto& [name, fixture] : meshes) {
    for (const uint32_t seed : {0u, 5u}) {
      const TriMesh mesh = seed == 0 ? fixture : shuffled(fixture, seed).mesh;
      ASSERT_LT(mesh.triangles.size(), detail::kMinTrianglesInSpatialOrder) << name << ": convert() would order it";
      for (const PairingStrategy pairing :
           {PairingStrategy::kGreedy, PairingStrategy::kRepair, PairingStrategy::kOptimal}) {
        for (const bool post_processed : {false, true}) {
          const std::string what = name + " seed " + std::to_string(seed) + " pairing " +
                                   std::to_string(static_cast<int>(pairing)) + (post_processed ? " all-quad" : "");
          ConvertOptions options;
          options.pairing = pairing;
          options.field.grid = testing::uniform_grid(30);
          options.all_quad = post_processed;
          options.smoothing_iterations = post_processed ? 3 : 0;
          const ConvertResult own = detail::convert_numbered(mesh, options, {}, detail::Numbering::kInput);
          const ConvertResult ordered = detail::convert_numbered(mesh, options, {}, detail::Numbering::kSpatial);
          ASSERT_TRUE(own.status.is_ok() && ordered.status.is_ok()) << what;
          ASSERT_GT(own.mesh.quads.size(), 0u) << what;
          const QuadMesh &a = own.mesh, &b = ordered.mesh;
          EXPECT_TRUE(a.vertices == b.vertices) << what;
          EXPECT_TRUE(a.quads == b.quads) << what;
          EXPECT_TRUE(a.triangles == b.triangles) << what;
          EXPECT_TRUE(a.quad_sources == b.quad_sources) << what;
          EXPECT_TRUE(a.triangle_sources == b.triangle_sources) << what;
          EXPECT_TRUE(a.quad_regions == b.quad_regions && a.triangle_regions == b.triangle_regions) << what;
          ASSERT_EQ(a.tagged_edges.size(), b.tagged_edges.size()) << what;
          for (size_t i = 0; i < a.tagged_edges.size(); ++i) {
            EXPECT_TRUE(a.tagged_edges[i].v0 == b.tagged_edges[i].v0 && a.tagged_edges[i].v1 == b.tagged_edges[i].v1 &&
                        a.tagged_edges[i].tag == b.tagged_edges[i].tag)
                << what << " tagged edge " << i;
          }
          const Metrics &x = own.metrics, &y = ordered.metrics;
          EXPECT_EQ(x.quads, y.quads) << what;
          EXPECT_EQ(x.triangles, y.triangles) << what;
          EXPECT_EQ(x.mean_e_g, y.mean_e_g) << what;
          EXPECT_EQ(x.mean_e_d, y.mean_e_d) << what;
          EXPECT_EQ(x.e_t, y.e_t) << what;
          EXPECT_EQ(x.e_t_interior, y.e_t_interior) << what;
          EXPECT_EQ(x.max_e_g, y.max_e_g) << what;
          EXPECT_EQ(x.min_scaled_jacobian, y.min_scaled_jacobian) << what;
          EXPECT_EQ(x.max_warp_deg, y.max_warp_deg) << what;
          EXPECT_EQ(x.max_aspect_ratio, y.max_aspect_ratio) << what;
          EXPECT_EQ(own.warnings, ordered.warnings) << what;
          // What convert() chose for a mesh this small.
          const ConvertResult chosen = convert(mesh, options);
          EXPECT_TRUE(chosen.mesh.quads == a.quads && chosen.mesh.quad_sources == a.quad_sources) << what;
          ++compared;
        }
      }
    }
  }
  EXPECT_GE(compared, 48u);
}

// Scoring the mesh in spatial order with its input ids, then sorting with them, gives the candidates scoring and
// sorting the input itself gives: the same pairs (as input ids), scores bit for bit, in the same order. On a
// structured grid (whole rows of equal scores: the tie order decides greedy's pairs) and a perturbed one, both
// shuffled so that the input's order is not the spatial one, on 1 and 2 threads.
TEST(SpatialOrder, ScoringAndSortingInSpatialOrderGiveTheInputsCandidatesInTheInputsOrder) {
  for (const auto& [name, grid] :
       std::vector<std::pair<std::string, TriMesh>>{{"structured 120x120", testing::structured_grid(120, 120)},
                                                    {"perturbed 120x120", testing::perturbed_grid(120, 120, 0.2, 9)}}) {
    TriMesh input = shuffled(grid, 4).mesh;
    for (const int threads : {1, 2}) {
      const std::string what = name + ", " + std::to_string(threads) + " threads";
      const detail::SpatialOrder order = detail::spatial_order(input, threads);
      TriMesh ordered = detail::renumbered(input, order, threads);
      TriMesh plain = input;
      const MeshCheck ordered_check = validate_and_orient(ordered, {}, threads);
      const MeshCheck plain_check = validate_and_orient(plain, {}, threads);
      ASSERT_TRUE(ordered_check.status.is_ok() && plain_check.status.is_ok()) << what;
      const DirectionField field = testing::uniform_field(30);
      std::vector<Candidate> a, b;
      ASSERT_TRUE(
          score_candidates(ordered, ordered_check.adjacency, field, 0.5, a, {}, threads, 180, order.triangles.input));
      sort_candidates(a, threads, order.triangles.input);
      ASSERT_TRUE(score_candidates(plain, plain_check.adjacency, field, 0.5, b, {}, threads, 180));
      sort_candidates(b, threads);
      ASSERT_EQ(a.size(), b.size()) << what;
      size_t ties = 0;
      for (size_t i = 0; i < a.size(); ++i) {
        ASSERT_EQ(std::bit_cast<uint64_t>(a[i].score), std::bit_cast<uint64_t>(b[i].score)) << what << ", at " << i;
        ASSERT_EQ(order.triangles.input[a[i].t0], b[i].t0) << what << ", at " << i;
        ASSERT_EQ(order.triangles.input[a[i].t1], b[i].t1) << what << ", at " << i;
        ties += i > 0 && b[i].score == b[i - 1].score;
      }
      if (name.starts_with("structured")) {
        EXPECT_GT(ties, a.size() / 2) << what;  // the ties the test is about
      }
    }
  }
}

TEST(SpatialOrder, FaultsNameTheInputsElementsHoweverItIsNumbered) {
  const TriMesh grid = testing::perturbed_grid(30, 30, 0.2, 4);  // 1800 triangles, several blocks of the sorts
  TriMesh repeated_vertex = grid, repeated_triangle = grid;
  repeated_vertex.triangles[777][2] = repeated_vertex.triangles[777][0];
  repeated_triangle.triangles.push_back(grid.triangles[1233]);  // triangle 1800 repeats triangle 1233
  for (const uint32_t seed : {0u, 1u, 2u}) {
    for (const bool vertex_fault : {true, false}) {
      const TriMesh& mesh = vertex_fault ? repeated_vertex : repeated_triangle;
      const Shuffled s = seed == 0 ? Shuffled{mesh, {}, {}} : shuffled(mesh, seed);
      std::vector<Index> rank(mesh.triangles.size());  // input triangle → its id in s.mesh
      for (size_t t = 0; t < rank.size(); ++t) rank[seed == 0 ? t : s.triangle_input[t]] = static_cast<Index>(t);
      const ConvertResult r = convert(s.mesh, {});
      ASSERT_EQ(r.status.code(), StatusCode::kInvalidArgument) << seed;
      ASSERT_EQ(r.status.faults().size(), 1u) << seed << ": " << r.status.message();
      const Fault& f = r.status.faults()[0];
      const Index at = vertex_fault ? rank[777] : std::max(rank[1233], rank[1800]);  // a repeat names the later one
      EXPECT_EQ(f.kind, vertex_fault ? FaultKind::kRepeatedVertex : FaultKind::kDuplicateTriangle) << seed;
      EXPECT_EQ(f.index, at) << seed;
      EXPECT_EQ(f.message.rfind("triangle " + std::to_string(at), 0), 0u) << seed << ": " << f.message;
    }
  }
}

}  // namespace
}  // namespace quadify
