// The pipeline's retriangulate option (issue 13): what it refuses before any retriangulation runs. What flip and
// remesh make is tested in flip_test.cpp and remesh_test.cpp.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <set>
#include <string>
#include <utility>

#include "fixtures.hpp"
#include "quadify/field/field_options.hpp"
#include "quadify/option_names.hpp"
#include "quadify/pipeline.hpp"
#include "quadify/retriangulate.hpp"
#include "quadify/validation.hpp"
#include "surface_meshes.hpp"

namespace quadify {
namespace {

// The message of the first fault of kind kBadOption, or "" when there is none.
std::string bad_option_message(const ConvertResult& result) {
  for (const Fault& fault : result.status.faults())
    if (fault.kind == FaultKind::kBadOption) return fault.message;
  return "";
}

AttachedField attached_per(AttachedField::At at, const TriMesh& mesh) {
  AttachedField field;
  field.at = at;
  field.kind = AttachedField::Kind::kVector;
  field.components = 2;
  const size_t n = at == AttachedField::At::kVertex ? mesh.vertices.size() : mesh.triangles.size();
  for (size_t k = 0; k < n; ++k) field.values.insert(field.values.end(), {1.0, 0.0});
  return field;
}

TEST(Retriangulate, AnAttachedFieldThatCannotFollowIsRefusedByName) {
  const TriMesh mesh = testing::structured_grid(4, 4);
  struct Case {
    Retriangulation method;
    AttachedField::At at;
    bool refused;
  };
  const Case cases[] = {
      {Retriangulation::kFlip, AttachedField::At::kTriangle, true},    // the triangles change
      {Retriangulation::kFlip, AttachedField::At::kVertex, false},     // the vertices stay
      {Retriangulation::kRemesh, AttachedField::At::kTriangle, true},  // both change
      {Retriangulation::kRemesh, AttachedField::At::kVertex, true},
  };
  for (const Case& c : cases) {
    SCOPED_TRACE(std::string(option_name(c.method)) +
                 (c.at == AttachedField::At::kVertex ? " per vertex" : " per triangle"));
    ConvertOptions options;
    options.retriangulate = c.method;
    options.field.source = FieldSource::kAttached;
    options.field.attached = attached_per(c.at, mesh);
    FaultList faults;
    check_options(options, faults);
    const std::string message = faults.empty() ? "" : faults.to_status().faults()[0].message;
    if (c.refused) {
      EXPECT_EQ(message.rfind("retriangulate: an attached field per ", 0), 0u) << message;
      const ConvertResult result = convert(mesh, options);
      EXPECT_EQ(result.status.code(), StatusCode::kInvalidArgument);
      EXPECT_EQ(bad_option_message(result), message);
    } else {
      EXPECT_EQ(message, "");
    }
  }
}

TEST(Retriangulate, RemeshRefusesASurfaceAndNamesWhy) {
  ConvertOptions options;
  options.retriangulate = Retriangulation::kRemesh;
  options.field.source = FieldSource::kDirection;
  options.field.direction = Point3(0, 0, 1);
  const ConvertResult result = convert(testing::cylinder_patch(8, 4, 1.0, 1.5, 2.0), options);
  EXPECT_EQ(result.status.code(), StatusCode::kInvalidArgument);
  EXPECT_NE(bad_option_message(result).find("planar meshes only"), std::string::npos) << result.status.message();
}

TEST(Retriangulate, AValueNoTableHasIsAFault) {
  ConvertOptions options;
  options.retriangulate = static_cast<Retriangulation>(7);
  FaultList faults;
  check_options(options, faults);
  ASSERT_FALSE(faults.empty());
  EXPECT_NE(faults.to_status().faults()[0].message.find("retriangulate"), std::string::npos);
}

TEST(Retriangulate, MeshFaultsAreReportedBeforeAnyRetriangulation) {
  TriMesh mesh = testing::structured_grid(3, 3);
  mesh.triangles[4] = {0, 0, 1};  // a repeated vertex
  for (const Retriangulation method : {Retriangulation::kFlip, Retriangulation::kRemesh}) {
    ConvertOptions options;
    options.retriangulate = method;
    const ConvertResult result = convert(mesh, options);
    ASSERT_EQ(result.status.code(), StatusCode::kInvalidArgument);
    ASSERT_FALSE(result.status.faults().empty());
    EXPECT_EQ(result.status.faults()[0].kind, FaultKind::kRepeatedVertex);
    EXPECT_EQ(result.status.faults()[0].index, 4);
    EXPECT_TRUE(result.retriangulated.triangles.empty());
  }
}

// What the conversion makes of a retriangulation, whatever it is: the result carries the triangulation it paired,
// whose triangles the element sources index (each source once; a quad's corners are its two sources' corners, cut
// along q1–q3), covering the input's area region by region, with the input's boundary kept.
TEST(Retriangulate, TheElementSourcesIndexTheTriangulationThatWasPaired) {
  TriMesh mesh = testing::perturbed_grid(14, 10, 0.2, 5);
  mesh.regions.resize(mesh.triangles.size());
  for (size_t t = 0; t < mesh.triangles.size(); ++t) {  // two regions: left and right of x = 7
    const auto& tri = mesh.triangles[t];
    const double cx = (mesh.vertices[tri[0]].x() + mesh.vertices[tri[1]].x() + mesh.vertices[tri[2]].x()) / 3;
    mesh.regions[t] = cx < 7 ? 1 : 2;
  }
  const auto region_area = [](const TriMesh& m, int32_t region) {
    double sum = 0;
    for (size_t t = 0; t < m.triangles.size(); ++t) {
      if (m.regions[t] != region) continue;
      const auto& tri = m.triangles[t];
      sum += triangle_signed_area(m.vertices[tri[0]].head<2>(), m.vertices[tri[1]].head<2>(),
                                  m.vertices[tri[2]].head<2>());
    }
    return sum;
  };
  for (const Retriangulation method : {Retriangulation::kFlip, Retriangulation::kRemesh}) {
    SCOPED_TRACE(std::string(option_name(method)));
    ConvertOptions options;
    options.retriangulate = method;
    options.field.source = FieldSource::kDirection;
    options.field.direction = Point3(std::cos(0.5), std::sin(0.5), 0);
    const ConvertResult result = convert(mesh, options);
    ASSERT_TRUE(result.status.is_ok()) << result.status.message();
    const TriMesh& paired = result.retriangulated;
    ASSERT_FALSE(paired.triangles.empty());
    ASSERT_EQ(paired.regions.size(), paired.triangles.size());
    if (method == Retriangulation::kFlip) {
      EXPECT_EQ(paired.vertices, mesh.vertices);
      EXPECT_EQ(paired.triangles.size(), mesh.triangles.size());
      EXPECT_GT(result.retriangulation.edges_flipped, 0u);
    } else {
      EXPECT_GT(result.retriangulation.vertices_added, 0u);
    }
    // The output's vertices are the paired triangulation's (no split, no smoothing).
    ASSERT_EQ(result.mesh.vertices, paired.vertices);
    std::vector<int> used(paired.triangles.size(), 0);
    const auto corners_of = [&](int32_t t) {
      const auto& tri = paired.triangles[static_cast<size_t>(t)];
      return std::set<Index>(tri.begin(), tri.end());
    };
    for (size_t q = 0; q < result.mesh.quads.size(); ++q) {
      const auto& quad = result.mesh.quads[q];
      const auto [a, b] = result.mesh.quad_sources[q];
      ASSERT_GE(a, 0);
      ASSERT_GE(b, 0);
      ++used[a], ++used[b];
      EXPECT_EQ(corners_of(a), (std::set<Index>{quad[0], quad[1], quad[3]})) << "quad " << q;
      EXPECT_EQ(corners_of(b), (std::set<Index>{quad[1], quad[2], quad[3]})) << "quad " << q;
      EXPECT_EQ(paired.regions[a], result.mesh.quad_regions[q]);
      EXPECT_EQ(paired.regions[b], result.mesh.quad_regions[q]);
    }
    for (size_t t = 0; t < result.mesh.triangles.size(); ++t) {
      const int32_t s = result.mesh.triangle_sources[t];
      ++used[s];
      const auto& tri = result.mesh.triangles[t];
      EXPECT_EQ(corners_of(s), (std::set<Index>(tri.begin(), tri.end())));
    }
    EXPECT_EQ(std::count(used.begin(), used.end(), 1), static_cast<long>(used.size()));  // each source once
    for (const int32_t region : {1, 2}) {
      const double expected = region_area(mesh, region);
      EXPECT_NEAR(region_area(paired, region), expected, 1e-11 * expected) << "region " << region;
    }
    // Every boundary edge of the input (by its end points' coordinates) is one of the paired triangulation's.
    const auto boundary_of = [](const TriMesh& m) {
      const TriAdjacency adjacency = build_adjacency(m);
      std::set<std::pair<std::array<double, 2>, std::array<double, 2>>> edges;
      for (size_t t = 0; t < m.triangles.size(); ++t) {
        for (int k = 0; k < 3; ++k) {
          if (adjacency.neighbor[t][k] != kNone) continue;
          const Point3 &p = m.vertices[m.triangles[t][k]], &r = m.vertices[m.triangles[t][(k + 1) % 3]];
          std::array<double, 2> a{p.x(), p.y()}, b{r.x(), r.y()};
          edges.insert(std::minmax(a, b));
        }
      }
      return edges;
    };
    EXPECT_EQ(boundary_of(paired), boundary_of(mesh));
  }
}

// What validation fixed or noticed in the input is reported whatever the retriangulation: a clockwise triangle
// (reoriented) and a vertex of no triangle give the same warnings with flip and remesh as without.
TEST(Retriangulate, TheInputsValidationWarningsAreKept) {
  TriMesh mesh = testing::perturbed_grid(12, 10, 0.2, 3);
  std::swap(mesh.triangles[17][1], mesh.triangles[17][2]);  // clockwise
  mesh.vertices.push_back({50, 50, 0});                     // used by no triangle
  ConvertOptions options;
  options.field.source = FieldSource::kDirection;
  options.field.direction = Point3(std::cos(0.5), std::sin(0.5), 0);
  const ConvertResult plain = convert(mesh, options);
  ASSERT_TRUE(plain.status.is_ok()) << plain.status.message();
  const std::vector<std::string> expected = {"1 clockwise triangles were reoriented",
                                             "1 vertices are used by no triangle"};
  ASSERT_EQ(plain.warnings, expected);
  for (const Retriangulation method : {Retriangulation::kFlip, Retriangulation::kRemesh}) {
    SCOPED_TRACE(std::string(option_name(method)));
    options.retriangulate = method;
    const ConvertResult result = convert(mesh, options);
    ASSERT_TRUE(result.status.is_ok()) << result.status.message();
    EXPECT_EQ(result.warnings, expected);
  }
}

// The flip stage needs no second validation: converting with retriangulate = flip gives what validating the input,
// flipping it (flip_toward_field, in the input's numbering) and converting the flipped mesh as an input gives, element
// for element, planar (in spatial order inside) and on a surface (a tilted sheet: the field built again on the new
// triangles). Greedy pairing: repair's searches run in the spatial order of the mesh they are given, which for the
// flip stage is the input's (a flipped triangle keeps its slot) and for the flipped mesh as an input its own, so its
// choices among equal paths may differ.
TEST(Retriangulate, FlippingInThePipelineGivesWhatConvertingTheFlippedMeshGives) {
  TriMesh sheet = testing::perturbed_grid(14, 11, 0.2, 9);
  const Eigen::Matrix3d turn = Eigen::AngleAxisd(0.6, Point3(1, 2, 0).normalized()).matrix();
  for (Point3& p : sheet.vertices) p = turn * p;
  struct Case {
    std::string name;
    TriMesh mesh;
    Point3 direction;
  };
  const Case cases[] = {
      {"perturbed_40x30", testing::perturbed_grid(40, 30, 0.22, 13), Point3(std::cos(0.5), std::sin(0.5), 0)},
      {"tilted sheet", sheet, turn * Point3(std::cos(0.4), std::sin(0.4), 0)},
  };
  for (const Case& c : cases) {
    SCOPED_TRACE(c.name);
    ConvertOptions options;
    options.weight = 0.8;
    options.pairing = PairingStrategy::kGreedy;
    options.field.source = FieldSource::kDirection;
    options.field.direction = c.direction;
    options.retriangulate = Retriangulation::kFlip;
    const ConvertResult result = convert(c.mesh, options);
    ASSERT_TRUE(result.status.is_ok()) << result.status.message();

    TriMesh flipped = c.mesh;
    MeshCheck check = validate_and_orient(flipped);
    ASSERT_TRUE(check.status.is_ok());
    MeshField field;
    ASSERT_TRUE(build_field(flipped, check.adjacency, options.field, {}, 0, field).is_ok());
    RetriangulationStats stats;
    ASSERT_TRUE(flip_toward_field(flipped, check.adjacency, FieldView(field, flipped),
                                  {options.weight, options.max_dihedral_deg, 0, nullptr}, stats)
                    .is_ok());
    ASSERT_GT(stats.edges_flipped, 0u);
    options.retriangulate = Retriangulation::kNone;
    const ConvertResult reference = convert(flipped, options);
    ASSERT_TRUE(reference.status.is_ok()) << reference.status.message();

    EXPECT_EQ(result.retriangulation.edges_flipped, stats.edges_flipped);
    EXPECT_EQ(result.retriangulated.triangles, flipped.triangles);
    EXPECT_EQ(result.retriangulated.vertices, flipped.vertices);
    EXPECT_EQ(result.mesh.vertices, reference.mesh.vertices);
    EXPECT_EQ(result.mesh.quads, reference.mesh.quads);
    EXPECT_EQ(result.mesh.triangles, reference.mesh.triangles);
    EXPECT_EQ(result.mesh.quad_sources, reference.mesh.quad_sources);
    EXPECT_EQ(result.mesh.triangle_sources, reference.mesh.triangle_sources);
    EXPECT_EQ(result.metrics.mean_e_g, reference.metrics.mean_e_g);
    EXPECT_EQ(result.metrics.mean_e_d, reference.metrics.mean_e_d);
    EXPECT_EQ(result.warnings, reference.warnings);
  }
}

TEST(Retriangulate, ACancelledRetriangulationSaysSo) {
  for (const Retriangulation method : {Retriangulation::kFlip, Retriangulation::kRemesh}) {
    ConvertOptions options;
    options.retriangulate = method;
    RunControl control;
    control.cancelled = [] { return true; };
    const ConvertResult result = convert(testing::perturbed_grid(20, 20, 0.2, 9), options, control);
    EXPECT_EQ(result.status.code(), StatusCode::kCancelled) << option_name(method);
  }
}

// fuzz_convert_request's find (kept in tests/data/fuzz-regressions): a planar mesh whose triangles (12, 5, 9) and
// (6, 10, 13) reach across others, which validation (it looks at folds across shared edges) lets through. A flip
// there made edge 9-12, which the mesh already had: three triangles on one edge, and an internal error from the
// second validation. No flip may make an edge that exists; the mesh converts, every edge on at most two triangles.
TEST(Retriangulate, NoFlipMakesAnEdgeThatExistsAlready) {
  TriMesh mesh;
  mesh.vertices = {{0, 3e-241, 0},
                   {1, 0, 0},
                   {2, 0, 0},
                   {3, 0, 0},
                   {0, 1, 0},
                   {0.8305233164690435, 0.890935629978776, 0},
                   {2.111967518273741, 0.9275888910517096, 0},
                   {3.000000000018531, 1, 0},
                   {0, 2, 0},
                   {0.9753636899404228, 2.1912891584448517, 0},
                   {2.0893860719166697, 1.9822339630685746, 0},
                   {3, 2, 0},
                   {0, 3, 0},
                   {1, 3, 0},
                   {2, 2.0000000596046448, 0},
                   {3, 3, 0}};
  mesh.triangles = {{0, 1, 4},  {1, 5, 4},   {1, 2, 6},   {1, 6, 5},   {2, 3, 6},    {3, 7, 6},
                    {12, 5, 9}, {4, 9, 8},   {5, 6, 9},   {6, 10, 13}, {6, 7, 11},   {6, 11, 10},
                    {8, 9, 13}, {8, 13, 12}, {9, 10, 14}, {9, 14, 13}, {10, 11, 15}, {10, 15, 14}};
  ConvertOptions options;
  options.retriangulate = Retriangulation::kFlip;
  const ConvertResult result = convert(mesh, options);
  ASSERT_TRUE(result.status.is_ok()) << result.status.message();
  std::map<std::pair<Index, Index>, int> uses;
  for (const auto& t : result.retriangulated.triangles)
    for (int k = 0; k < 3; ++k) ++uses[std::minmax(t[k], t[(k + 1) % 3])];
  for (const auto& [edge, count] : uses) EXPECT_LE(count, 2) << edge.first << "-" << edge.second;
  EXPECT_EQ(result.retriangulated.triangles.size(), mesh.triangles.size());
}

}  // namespace
}  // namespace quadify
