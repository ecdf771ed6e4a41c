// Surfaces (issue 9): rigid motions, creases, orientation, the shell checks, a cylinder patch.
#include <gtest/gtest.h>

#include <bit>
#include <cmath>
#include <cstdint>
#include <limits>
#include <numbers>
#include <random>

#include "fixtures.hpp"
#include "quadify/field/field_options.hpp"
#include "quadify/pipeline.hpp"
#include "quadify/quality.hpp"
#include "quadify/surface.hpp"
#include "quadify/validation.hpp"

namespace quadify {
namespace {

// A rotation about a skew axis, and a translation: no coordinate plane maps to one.
Point3 moved(const Point3& p) {
  const Eigen::Matrix3d r = Eigen::AngleAxisd(0.7, Point3(1, 2, 3).normalized()).toRotationMatrix();
  return r * p + Point3(3, -2, 5);
}
Point3 turned(const Point3& v) { return moved(v) - moved(Point3::Zero()); }

std::vector<testing::NamedMesh> golden_fixtures() {  // the meshes of regression_test.cpp
  std::vector<testing::NamedMesh> meshes = testing::irregular_meshes();
  meshes.insert(meshes.begin(), {"structured_9x7", testing::structured_grid(9, 7, 0.5)});
  testing::NamedMesh tagged{"structured_8x8_tagged", testing::structured_grid(8, 8)};
  for (Index i = 0; i < 8; ++i) tagged.mesh.tagged_edges.push_back({4 * 9 + i, 4 * 9 + i + 1, 7});
  tagged.mesh.tagged_edges.push_back({0, 1, 3});
  meshes.insert(meshes.begin() + 1, std::move(tagged));
  return meshes;
}

// A planar mesh moved rigidly into space, with its uniform field turned with it, gives the same pairs and figures:
// the planar run reads (x, y), the moved one goes the surface path (frames, best-fit planes, the field projected).
// Repair too: it searches in the Z order of the mesh's own frame, which moves with the mesh.
TEST(SurfaceRigidMotion, EveryGoldenFixtureGivesThePlanarPairsAndFigures) {
  const Point3 d(std::cos(0.4), std::sin(0.4), 0);
  for (const PairingStrategy pairing :
       {PairingStrategy::kGreedy, PairingStrategy::kRepair, PairingStrategy::kOptimal}) {
    for (const auto& [name, mesh] : golden_fixtures()) {
      SCOPED_TRACE(name + " pairing " + std::to_string(static_cast<int>(pairing)));
      ConvertOptions options;
      options.pairing = pairing;
      options.field.source = FieldSource::kDirection;
      options.field.direction = d;
      const ConvertResult planar = convert(mesh, options);
      ASSERT_TRUE(planar.status.is_ok()) << planar.status.message();
      TriMesh moved_mesh = mesh;
      for (Point3& p : moved_mesh.vertices) p = moved(p);
      ASSERT_FALSE(is_planar(moved_mesh.vertices));
      options.field.direction = turned(d);
      const ConvertResult surface = convert(moved_mesh, options);
      ASSERT_TRUE(surface.status.is_ok()) << surface.status.message();
      EXPECT_EQ(surface.mesh.quad_sources, planar.mesh.quad_sources);
      EXPECT_EQ(surface.mesh.quads, planar.mesh.quads);
      EXPECT_EQ(surface.mesh.triangle_sources, planar.mesh.triangle_sources);
      const Metrics &a = planar.metrics, &b = surface.metrics;
      EXPECT_NEAR(b.mean_e_g, a.mean_e_g, 1e-9);
      EXPECT_NEAR(b.mean_e_d, a.mean_e_d, 1e-9);
      EXPECT_NEAR(b.max_e_g, a.max_e_g, 1e-9);
      EXPECT_NEAR(b.e_t, a.e_t, 1e-9);
      EXPECT_NEAR(b.min_scaled_jacobian, a.min_scaled_jacobian, 1e-9);
      EXPECT_NEAR(b.max_aspect_ratio, a.max_aspect_ratio, 1e-9);
      EXPECT_NEAR(b.max_warp_deg, 0.0, 1e-6);  // planar quads, moved
      EXPECT_EQ(b.inverted_elements, a.inverted_elements);
    }
  }
}

// Repair on a moved fixture: never fewer quads than greedy on the same moved mesh, and as valid.
TEST(SurfaceRigidMotion, RepairOnAMovedFixtureKeepsItsGuarantees) {
  for (const auto& [name, mesh] : golden_fixtures()) {
    SCOPED_TRACE(name);
    TriMesh moved_mesh = mesh;
    for (Point3& p : moved_mesh.vertices) p = moved(p);
    ConvertOptions options;
    options.field.source = FieldSource::kDirection;
    options.field.direction = turned(Point3(1, 0, 0));
    options.pairing = PairingStrategy::kGreedy;
    const ConvertResult greedy = convert(moved_mesh, options);
    options.pairing = PairingStrategy::kRepair;
    const ConvertResult repair = convert(moved_mesh, options);
    ASSERT_TRUE(greedy.status.is_ok() && repair.status.is_ok()) << repair.status.message();
    EXPECT_GE(repair.mesh.quads.size(), greedy.mesh.quads.size());
    EXPECT_EQ(repair.metrics.inverted_elements, 0u);
    EXPECT_EQ(2 * repair.mesh.quads.size() + repair.mesh.triangles.size(), mesh.triangles.size());
  }
}

// The 8×8 grid folded by 90° about the line x = y, which its cells' diagonals run along.
TriMesh folded_sheet() {
  TriMesh mesh = testing::structured_grid(8, 8);
  for (Point3& p : mesh.vertices) {
    if (p.y() <= p.x()) continue;
    const double along = (p.x() + p.y()) / 2, off = (p.y() - p.x()) / std::numbers::sqrt2;
    p = Point3(along, along, off);
  }
  return mesh;
}

// Whether a quad has corners strictly on both sides of the crease (y < x, and z > 0).
bool spans_crease(const QuadMesh& mesh, const std::array<Index, 4>& q) {
  bool flat = false, raised = false;
  for (Index v : q) {
    const Point3& p = mesh.vertices[v];
    flat |= p.z() == 0 && p.y() < p.x();
    raised |= p.z() > 0;
  }
  return flat && raised;
}

TEST(SurfaceCrease, NoQuadSpansA90DegreeCreaseAt30ButSomeDoAt100) {
  for (const PairingStrategy pairing :
       {PairingStrategy::kGreedy, PairingStrategy::kOptimal, PairingStrategy::kRepair}) {
    ConvertOptions options;
    options.pairing = pairing;
    options.weight = 0;
    options.field.source = FieldSource::kDirection;
    options.field.direction = Point3(1, 1, 0);
    const ConvertResult sharp = convert(folded_sheet(), options);
    ASSERT_TRUE(sharp.status.is_ok()) << sharp.status.message();
    size_t spanning = 0;
    for (const auto& q : sharp.mesh.quads) spanning += spans_crease(sharp.mesh, q);
    EXPECT_EQ(spanning, 0u);
    size_t features = 0;
    for (const TaggedEdge& e : sharp.mesh.tagged_edges) features += e.tag == kFeatureEdgeTag;
    EXPECT_EQ(features, 8u);  // the diagonals of the cells (i, i), which the fold runs along
    options.max_dihedral_deg = 100;
    const ConvertResult blunt = convert(folded_sheet(), options);
    ASSERT_TRUE(blunt.status.is_ok()) << blunt.status.message();
    spanning = 0;
    for (const auto& q : blunt.mesh.quads) spanning += spans_crease(blunt.mesh, q);
    EXPECT_GT(spanning, 0u);
    for (const TaggedEdge& e : blunt.mesh.tagged_edges) EXPECT_NE(e.tag, kFeatureEdgeTag);
  }
}

// Two triangles of the unit square bent along its diagonal by 45°: one quad at 60°, none at 30°.
TEST(SurfaceCrease, TheDihedralLimitDecidesASinglePair) {
  TriMesh mesh;
  const double c = std::cos(std::numbers::pi / 4), s = std::sin(std::numbers::pi / 4);
  // (0,1,0) turned about the diagonal from (0,0,0) to (1,1,0) by 45°.
  const Point3 off = Point3(-1, 1, 0) / 2;
  mesh.vertices = {Point3(0, 0, 0), Point3(1, 0, 0), Point3(1, 1, 0),
                   Point3(0.5, 0.5, 0) + c * off + s * off.norm() * Point3(0, 0, 1)};
  mesh.triangles = {{0, 1, 2}, {0, 2, 3}};
  ConvertOptions options;
  options.pairing = PairingStrategy::kGreedy;
  options.field.source = FieldSource::kDirection;
  options.max_dihedral_deg = 30;
  EXPECT_EQ(convert(mesh, options).mesh.quads.size(), 0u);
  options.max_dihedral_deg = 60;
  EXPECT_EQ(convert(mesh, options).mesh.quads.size(), 1u);
  EXPECT_NEAR(angle_between_deg(triangle_normal(mesh.vertices[0], mesh.vertices[1], mesh.vertices[2]),
                                triangle_normal(mesh.vertices[0], mesh.vertices[2], mesh.vertices[3])),
              45.0, 1e-9);
}

// A strip round a circle with n segments; a half twist makes it a Möbius strip.
TriMesh strip(int n, bool twisted) {
  TriMesh mesh;
  for (int i = 0; i < n; ++i) {
    const double phi = 2 * std::numbers::pi * i / n, half = twisted ? phi / 2 : std::numbers::pi / 2;
    const Point3 centre(3 * std::cos(phi), 3 * std::sin(phi), 0);
    const Point3 across = std::cos(half) * Point3(std::cos(phi), std::sin(phi), 0) + std::sin(half) * Point3::UnitZ();
    mesh.vertices.push_back(centre - 0.5 * across);
    mesh.vertices.push_back(centre + 0.5 * across);
  }
  for (int i = 0; i < n; ++i) {
    const bool closing = i == n - 1;
    const Index a = 2 * i, b = 2 * i + 1;
    // The next pair, swapped where a half twist closes the strip.
    const Index c = closing ? (twisted ? 1 : 0) : 2 * i + 2, d = closing ? (twisted ? 0 : 1) : 2 * i + 3;
    mesh.triangles.push_back({a, c, d});
    mesh.triangles.push_back({a, d, b});
  }
  return mesh;
}

TEST(SurfaceOrientation, AMobiusStripIsNamedAndARingIsOriented) {
  TriMesh mobius = strip(24, true);
  const MeshCheck m = validate_and_orient(mobius);
  ASSERT_FALSE(m.status.is_ok());
  ASSERT_FALSE(m.status.faults().empty());
  EXPECT_EQ(m.status.faults()[0].kind, FaultKind::kNonOrientable) << m.status.faults()[0].message;
  EXPECT_EQ(m.status.fault_count(), 1u);

  TriMesh ring = strip(24, false);
  for (size_t t : {3u, 10u, 11u}) std::swap(ring.triangles[t][1], ring.triangles[t][2]);  // a minority flipped
  const TriMesh given = ring;
  const MeshCheck r = validate_and_orient(ring);
  ASSERT_TRUE(r.status.is_ok()) << r.status.message();
  EXPECT_FALSE(r.planar);
  EXPECT_EQ(r.reoriented, 3u);
  for (size_t t : {3u, 10u, 11u}) EXPECT_NE(ring.triangles[t], given.triangles[t]);
  EXPECT_EQ(ring.triangles[0], given.triangles[0]);
  // Consistent: the two triangles of every interior edge run it in opposite directions.
  auto runs = [&](size_t t, Index from, Index to) {
    for (int k = 0; k < 3; ++k)
      if (ring.triangles[t][k] == from && ring.triangles[t][(k + 1) % 3] == to) return true;
    return false;
  };
  const TriAdjacency adjacency = build_adjacency(ring);
  size_t interior = 0;
  for (size_t e = 0; e < adjacency.topology.edges.size(); ++e) {
    const auto [f0, f1] = adjacency.topology.edge_faces[e];
    if (f1 == kNone) continue;
    ++interior;
    const auto [lo, hi] = adjacency.topology.edges[e];
    EXPECT_NE(runs(static_cast<size_t>(f0), lo, hi), runs(static_cast<size_t>(f1), lo, hi)) << "edge " << e;
  }
  EXPECT_EQ(interior, 2 * 24u);  // a diagonal and a rung per segment
}

// Validation skips the orientation walk for a surface whose every neighbour already runs its shared side the other
// way (a check in parallel blocks): a consistent sheet is left as given, and one triangle turned anywhere (the first,
// one in a later block, the last) is found and turned back, on 1 to 3 threads.
TEST(SurfaceOrientation, OneTriangleTurnedAnywhereIsFoundOnEveryThreadCount) {
  TriMesh sheet = testing::perturbed_grid(150, 150, 0.2, 3);  // 45,000 triangles: two blocks
  for (Point3& p : sheet.vertices) p.z() = 0.01 * (p.x() * p.x() - p.y() * p.y());
  for (int threads = 1; threads <= 3; ++threads) {
    TriMesh given = sheet;
    const MeshCheck consistent = validate_and_orient(given, {}, threads);
    ASSERT_TRUE(consistent.status.is_ok()) << consistent.status.message();
    EXPECT_FALSE(consistent.planar);
    EXPECT_EQ(consistent.reoriented, 0u);
    EXPECT_EQ(given.triangles, sheet.triangles);
    for (const size_t t : {size_t{0}, size_t{40000}, sheet.triangles.size() - 1}) {
      TriMesh one_turned = sheet;
      std::swap(one_turned.triangles[t][1], one_turned.triangles[t][2]);
      const MeshCheck check = validate_and_orient(one_turned, {}, threads);
      ASSERT_TRUE(check.status.is_ok()) << check.status.message();
      EXPECT_EQ(check.reoriented, 1u) << "triangle " << t << ", " << threads << " threads";
      EXPECT_EQ(one_turned.triangles, sheet.triangles) << "triangle " << t << ", " << threads << " threads";
    }
  }
}

TEST(SurfaceQuality, WarpAndAspectRatioAgainstHandValues) {
  // (0,0,0) (1,0,0) (1,1,1) (0,1,0): the split along q0–q2 has normals (0,−1,1) and (−1,0,1), 60° apart; the one
  // along q1–q3 has (−1,−1,1) and (0,0,1), acos(1/√3) ≈ 54.7° apart.
  const std::array<Point3, 4> q = {Point3(0, 0, 0), Point3(1, 0, 0), Point3(1, 1, 1), Point3(0, 1, 0)};
  EXPECT_NEAR(warp_deg(q), 60.0, 1e-12);
  EXPECT_NEAR(warp_deg({Point3(0, 0, 2), Point3(3, 0, 2), Point3(3, 1, 2), Point3(0, 1, 2)}), 0.0, 1e-12);
  EXPECT_NEAR(aspect_ratio(std::array<Point3, 4>{Point3(0, 0, 0), Point3(3, 0, 0), Point3(3, 0, 1), Point3(0, 0, 1)}),
              3.0, 1e-15);
  EXPECT_NEAR(aspect_ratio(std::array<Point3, 3>{Point3(0, 0, 0), Point3(4, 0, 0), Point3(0, 3, 0)}), 5.0 / 3, 1e-15);
  // Through the metrics: one quad of warp 60° and sides 1, √2, √2, 1.
  QuadMesh mesh;
  mesh.vertices = {q.begin(), q.end()};
  mesh.quads = {{0, 1, 2, 3}};
  mesh.quad_sources = {{0, 1}};
  TriMesh triangles;
  triangles.vertices = mesh.vertices;
  triangles.triangles = {{0, 1, 3}, {1, 2, 3}};
  const MeshField field =
      SurfaceField{SurfaceField::At::kTriangle, Averaging::kCross, {Point3(1, 0, 0), Point3(1, 0, 0)}, {}};
  const Metrics m = compute_metrics(mesh, FieldView(field, triangles));
  EXPECT_NEAR(m.max_warp_deg, 60.0, 1e-12);
  EXPECT_NEAR(m.max_aspect_ratio, std::sqrt(2.0), 1e-15);
}

// A third of a cylinder of radius 4 about z, made from a perturbed grid; its boundary runs along the axis and
// along circles about it.
TriMesh cylinder_third() {
  TriMesh patch = testing::perturbed_grid(16, 12, 0.25, 5);
  for (Point3& p : patch.vertices) {
    const double angle = p.x() / 16 * 2 * std::numbers::pi / 3;
    p = Point3(4 * std::cos(angle), 4 * std::sin(angle), p.y() * 0.7);
  }
  return patch;
}

TEST(SurfaceCylinder, NoElementHasAScaledJacobianAtOrBelowZero) {
  const TriMesh patch = cylinder_third();
  for (const PairingStrategy pairing :
       {PairingStrategy::kGreedy, PairingStrategy::kOptimal, PairingStrategy::kRepair}) {
    ConvertOptions options;
    options.pairing = pairing;
    options.field.source = FieldSource::kDirection;
    options.field.direction = Point3(0, 0, 1);  // along the axis
    const ConvertResult r = convert(patch, options);
    ASSERT_TRUE(r.status.is_ok()) << r.status.message();
    EXPECT_GT(r.mesh.quads.size(), patch.triangles.size() / 3);
    EXPECT_EQ(r.metrics.inverted_elements, 0u);
    EXPECT_GT(r.metrics.min_scaled_jacobian, 0.0);
    for (const auto& q : r.mesh.quads) EXPECT_GT(surface_scaled_jacobian(corners3(r.mesh.vertices, q)), 0.0);
    EXPECT_LT(r.metrics.max_warp_deg, options.max_dihedral_deg);
  }
}

TEST(SurfaceField, APlanarOnlySourceOnASurfaceIsANamedFault) {
  TriMesh ring = strip(12, false);
  ConvertOptions options;
  options.field.source = FieldSource::kGrid;  // a grid lives in the plane
  options.field.grid.spec.nx = options.field.grid.spec.ny = 2;
  options.field.grid.directions.assign(4, Point2(1, 0));
  const ConvertResult r = convert(ring, options);
  ASSERT_FALSE(r.status.is_ok());
  ASSERT_FALSE(r.status.faults().empty());
  EXPECT_EQ(r.status.faults()[0].kind, FaultKind::kPlanarFieldOnSurface);
}

TEST(SurfaceField, ACylinderPatchConvertsWithTheDefaultBoundaryField) {
  const TriMesh patch = cylinder_third();
  // The §4.4 field from its boundary: every boundary tangent is along z or along a circle about z, both stay so
  // when projected onto any tangent plane of the cylinder, so the cross is along the axis everywhere.
  MeshField field;
  const FieldOptions fo;  // kBoundary
  ASSERT_TRUE(build_field(patch, build_adjacency(patch), fo, {}, 1, field).is_ok());
  ASSERT_TRUE(std::holds_alternative<SurfaceField>(field));
  const FieldView view(field, patch);
  for (size_t t = 0; t < patch.triangles.size(); ++t) {
    const auto& tri = patch.triangles[t];
    const Point3 c = (patch.vertices[tri[0]] + patch.vertices[tri[1]] + patch.vertices[tri[2]]) / 3;
    const Point3 d = view.direction(t, c);
    ASSERT_NEAR(d.norm(), 1.0, 1e-9) << "triangle " << t;
    const double off_axis = std::min(std::fabs(d.z()), std::sqrt(1 - std::min(1.0, d.z() * d.z())));
    EXPECT_LT(off_axis, std::sin(5 * std::numbers::pi / 180)) << "triangle " << t;  // within 5° of z or ⊥ z
  }
  const ConvertResult r = convert(patch, ConvertOptions{});
  ASSERT_TRUE(r.status.is_ok()) << r.status.message();
  EXPECT_GT(r.mesh.quads.size(), patch.triangles.size() / 3);
  EXPECT_EQ(r.metrics.inverted_elements, 0u);
}

TEST(SurfaceFrame, APlaneAtOneZIsReadInXyExactly) {
  const TangentFrame f =
      quad_frame({Point3(0.1, 0.2, 7), Point3(1.3, 0.2, 7), Point3(1.3, 1.7, 7), Point3(0.1, 1.7, 7)});
  EXPECT_TRUE(f.is_xy);
  EXPECT_EQ(f.to_plane(Point3(0.1, 0.2, 7)), Point2(0.1, 0.2));
  const TangentFrame g = triangle_frame(Point3(0, 0, 1), Point3(0, 1, 1), Point3(1, 0, 1));  // facing −z
  EXPECT_FALSE(g.is_xy);
  EXPECT_NEAR(g.n.z(), -1.0, 1e-15);
}

// Newell's sum with every term, the first and last (p_0 − p_0 = 0 a factor) included: what polygon_normal's bits must
// be.
template <size_t N>
Point3 newell_with_every_term(const std::array<Point3, N>& p) {
  double x = 0, y = 0, z = 0;
  for (size_t k = 0; k < N; ++k) {
    const Point3 u = p[k] - p[0], v = p[(k + 1) % N] - p[0];
    x += u.y() * v.z() - u.z() * v.y();
    y += u.z() * v.x() - u.x() * v.z();
    z += u.x() * v.y() - u.y() * v.x();
  }
  const Point3 sum(x, y, z);
  const double length = sum.norm();
  return length > 0 ? Point3(sum / length) : Point3::Zero();
}

template <size_t N>
void expect_newell_bits(const std::array<Point3, N>& p) {
  const Point3 fast = polygon_normal(p), full = newell_with_every_term(p);
  for (int i = 0; i < 3; ++i) {
    ASSERT_EQ(std::bit_cast<uint64_t>(fast[i]), std::bit_cast<uint64_t>(full[i]))
        << N << " corners, component " << i << ": " << fast.transpose() << " against " << full.transpose()
        << ", first corner " << p[0].transpose() << ", second " << p[1].transpose();
  }
}

// Polygons of small signed integers and signed zeros, and of random reals over five decades, with huge, tiny and
// non-finite corners and coincident ones, each given to `check`.
template <size_t N, typename Check>
void for_random_polygons(std::mt19937_64& rng, Check check) {
  // Small integers and signed zeros make many exactly zero terms of either sign (a −0 first term sums to +0, not −0).
  const double coordinates[] = {-2.0, -1.0, -0.0, 0.0, 1.0, 3.0};
  std::uniform_int_distribution<int> pick(0, 5);
  std::uniform_real_distribution<double> real(-1, 1);
  const double specials[] = {std::numeric_limits<double>::infinity(), -std::numeric_limits<double>::infinity(),
                             std::numeric_limits<double>::quiet_NaN(), 1e300, 1e-300};
  for (int trial = 0; trial < 20000; ++trial) {
    std::array<Point3, N> p;
    for (auto& c : p) {
      for (int i = 0; i < 3; ++i) c[i] = trial % 2 ? coordinates[pick(rng)] : real(rng) * std::pow(10.0, pick(rng) - 2);
    }
    if (trial % 7 == 0) p[trial % N][trial % 3] = specials[(trial / 7) % 5];  // a huge, tiny or non-finite corner
    if (trial % 11 == 0) p[(trial + 1) % N] = p[trial % N];                   // two corners coincide
    check(p);
  }
}

template <size_t N>
void expect_newell_bits_on_random_polygons(std::mt19937_64& rng) {
  for_random_polygons<N>(rng, [](const std::array<Point3, N>& p) { expect_newell_bits(p); });
}

void expect_same_bits(const Point3& a, const Point3& b, const char* what, const std::array<Point3, 4>& q) {
  for (int i = 0; i < 3; ++i) {
    ASSERT_EQ(std::bit_cast<uint64_t>(a[i]), std::bit_cast<uint64_t>(b[i]))
        << what << ", component " << i << ": " << a.transpose() << " against " << b.transpose() << ", corners "
        << q[0].transpose() << " / " << q[1].transpose() << " / " << q[2].transpose() << " / " << q[3].transpose();
  }
}

TEST(SurfaceNormal, NewellsNormalSkipsItsZeroTermsBitForBit) {
  std::mt19937_64 rng(9);
  expect_newell_bits_on_random_polygons<3>(rng);
  expect_newell_bits_on_random_polygons<4>(rng);
  expect_newell_bits_on_random_polygons<5>(rng);
  // By hand: the triangle (0,0,0), (1,0,0), (0,1,0) faces +z, and corners (0,0,0), (0,0,0), (0,0,1) none.
  EXPECT_EQ(triangle_normal(Point3(0, 0, 0), Point3(1, 0, 0), Point3(0, 1, 0)), Point3(0, 0, 1));
  EXPECT_EQ(triangle_normal(Point3(0, 0, 0), Point3(0, 0, 0), Point3(0, 0, 1)), Point3::Zero());
  EXPECT_EQ(triangle_normal(Point3(0, 0, 0), Point3(1, 0, 0), Point3(0, 1, std::nan(""))), Point3::Zero());
}

// A quad's normal and frame from its splits (scoring and the metrics read them so, beside the warp test) are Newell's
// whole sum and the frame built on it, bit for bit: (0 + u[0]) + v[0] is the sum's own order (a sum u[0] + v[0], not
// begun at +0, keeps a −0 the full sum does not). Planar quads at one z facing +z keep the plane's own frame.
TEST(SurfaceNormal, AQuadsSplitsGiveItsNewellNormalAndFrameBitForBit) {
  std::mt19937_64 rng(12);
  const auto check = [](const std::array<Point3, 4>& q) {
    const QuadSplits splits = quad_splits(q);
    expect_same_bits(polygon_normal(q, splits), newell_with_every_term(q), "normal", q);
    expect_same_bits(quad_normal(q, splits), quad_normal(q), "quad_normal", q);
    const TangentFrame with = quad_frame(q, splits), without = quad_frame(q);
    ASSERT_EQ(with.is_xy, without.is_xy);
    expect_same_bits(with.origin, without.origin, "origin", q);
    expect_same_bits(with.n, without.n, "frame normal", q);
    expect_same_bits(with.e1, without.e1, "e1", q);
    expect_same_bits(with.e2, without.e2, "e2", q);
  };
  for_random_polygons<4>(rng, check);
  // By hand: the unit square at z = 2 facing +z has the plane's frame; turned over, Newell's −z and its own frame.
  const std::array<Point3, 4> square = {Point3(0, 0, 2), Point3(1, 0, 2), Point3(1, 1, 2), Point3(0, 1, 2)};
  EXPECT_TRUE(quad_frame(square, quad_splits(square)).is_xy);
  const std::array<Point3, 4> turned = {square[0], square[3], square[2], square[1]};
  EXPECT_FALSE(quad_frame(turned, quad_splits(turned)).is_xy);
  EXPECT_EQ(polygon_normal(turned, quad_splits(turned)), Point3(0, 0, -1));
}

TEST(SurfaceField, AFieldPerTriangleIsReadAsItsFrameDecodesItAnywhereOnTheTriangle) {
  // FieldView keeps a field per triangle decoded once: each read equals surface_direction in the triangle's own
  // frame, bit for bit, at any point and onto any normal (rotate_onto from the frame's normal).
  const TriMesh patch = cylinder_third();
  SurfaceField surface{SurfaceField::At::kTriangle, Averaging::kCross, {}, {}};
  for (size_t t = 0; t < patch.triangles.size(); ++t)
    surface.values.push_back(Point3(std::cos(0.1 * t), std::sin(0.1 * t), 0.3 * std::sin(0.07 * t)) * (1 + t % 5));
  const MeshField field = surface;
  const FieldView view(field, patch, 2);
  const Point3 normal = Point3(0.2, -0.3, 1).normalized();
  for (size_t t = 0; t < patch.triangles.size(); ++t) {
    const auto p = corners3(patch.vertices, patch.triangles[t]);
    const TangentFrame frame = triangle_frame(p[0], p[1], p[2]);
    const Point3 expected = surface_direction(surface, patch, t, frame, {1.0 / 3, 1.0 / 3, 1.0 / 3});
    ASSERT_NEAR(expected.norm(), 1.0, 1e-12) << "triangle " << t;
    for (const Point3& at : {Point3((p[0] + p[1] + p[2]) / 3), p[1], Point3(p[2] + frame.n)}) {
      EXPECT_EQ(view.direction(t, at), expected) << "triangle " << t;
      EXPECT_EQ(view.direction_onto(t, at, normal), rotate_onto(expected, frame.n, normal)) << "triangle " << t;
    }
  }
}

// The cross (or vector) angle, in degrees modulo 90 (or 360), between two directions of one plane.
double gap_in_plane_deg(const Point3& a, const Point3& b, Averaging averaging) {
  const double angle = std::atan2(a.cross(b).norm(), a.dot(b)) * 180 / std::numbers::pi;  // 0 … 180
  if (averaging == Averaging::kPaper) return angle;
  const double d = std::fmod(angle, 90.0);
  return std::min(d, 90.0 - d);
}

TEST(SurfaceField, AFieldPerVertexIsReadAsItsInterpolationInTheTrianglesPlane) {
  // Expected, by angles: each corner's value projected onto the triangle's plane, its angle θ_k there (atan2
  // against the first side), Σ λ_k (cos nθ_k, sin nθ_k) with the point's barycentric coordinates λ (n = 4 for
  // crosses, 1 for vectors) and its angle over n, carried into space; onto another normal, rotated as
  // direction_onto rotates. Within 1e-9° at the centroid, a corner and the middle of a side.
  const TriMesh patch = cylinder_third();
  for (const Averaging averaging : {Averaging::kCross, Averaging::kPaper}) {
    SurfaceField surface{SurfaceField::At::kVertex, averaging, {}, {}};
    for (size_t v = 0; v < patch.vertices.size(); ++v)
      surface.values.push_back(Point3(std::cos(0.3 * v), std::sin(0.3 * v), 0.4 * std::sin(0.11 * v)) * (1 + v % 3));
    const MeshField field = surface;
    const FieldView view(field, patch);
    const double n = averaging == Averaging::kCross ? 4 : 1;
    const Point3 other_normal = Point3(0.2, -0.3, 1).normalized();
    for (size_t t = 0; t < patch.triangles.size(); ++t) {
      const auto p = corners3(patch.vertices, patch.triangles[t]);
      const Point3 normal = (p[1] - p[0]).cross(p[2] - p[0]).normalized();
      const Point3 e1 = (p[1] - p[0]).normalized(), e2 = normal.cross(e1);
      const std::array<std::array<double, 3>, 3> at_points = {{{1.0 / 3, 1.0 / 3, 1.0 / 3}, {0, 1, 0}, {0.5, 0, 0.5}}};
      for (const auto& l : at_points) {
        double c = 0, s = 0;
        for (int k = 0; k < 3; ++k) {
          const Point3& value = surface.values[patch.triangles[t][k]];
          const double theta = std::atan2(value.dot(e2), value.dot(e1));
          c += l[k] * std::cos(n * theta), s += l[k] * std::sin(n * theta);
        }
        const double phi = std::atan2(s, c) / n;
        const Point3 expected = std::cos(phi) * e1 + std::sin(phi) * e2;
        const Point3 at = l[0] * p[0] + l[1] * p[1] + l[2] * p[2];
        const Point3 d = view.direction(t, at);
        ASSERT_NEAR(d.norm(), 1.0, 1e-12) << "triangle " << t;
        EXPECT_LT(gap_in_plane_deg(d, expected, averaging), 1e-9) << "triangle " << t;
        const Point3 onto = view.direction_onto(t, at, other_normal);
        EXPECT_LT(gap_in_plane_deg(onto, rotate_onto(expected, normal, other_normal), averaging), 1e-9);
      }
    }
  }
}

}  // namespace
}  // namespace quadify
