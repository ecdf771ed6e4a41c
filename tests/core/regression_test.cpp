// The planar regression net: every fixture through every field kind, pairing strategy and post-processing step,
// its pairs (element sources), output vertices and metrics compared bit for bit with tests/data/planar_golden.txt.
//
// The golden file records what the code computed when it was written; it proves that a refactoring (or the move
// to 3D storage, issue 9) changes no output. Regenerate it ONLY when a change of output is intended, and say so in
// the commit message:
//   QUADIFY_REGENERATE_GOLDEN=1 build/tests/core/core_tests --gtest_filter='PlanarRegression.*'
// The figures are exact for this toolchain (x86-64, no FMA contraction, no -ffast-math); another compiler or
// flag set may legitimately differ in the last bits and then regenerates its own file.
#include <gtest/gtest.h>

#include <bit>
#include <cinttypes>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <limits>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include "fixtures.hpp"
#include "quadify/pipeline.hpp"

namespace quadify {
namespace {

std::filesystem::path golden_path() { return testing::data_dir() / "planar_golden.txt"; }

// FNV-1a over 64-bit values (value by value, so the hash does not depend on the byte order).
class Hash {
 public:
  void add(uint64_t v) {
    for (int b = 0; b < 8; ++b) {
      h_ ^= (v >> (8 * b)) & 0xFF;
      h_ *= 0x100000001B3ull;
    }
  }
  void add_double(double x) { add(std::bit_cast<uint64_t>(x)); }
  std::string hex() const {
    char buffer[17];
    std::snprintf(buffer, sizeof buffer, "%016" PRIx64, h_);
    return buffer;
  }

 private:
  uint64_t h_ = 0xCBF29CE484222325ull;
};

struct Case {
  std::string name;
  ConvertOptions options;
};

// Deterministic samples on a 3 × 3 lattice over the mesh's bounding box, each at its own angle.
FieldSamples lattice_samples(const TriMesh& mesh) {
  Point2 lo = xy(mesh.vertices[0]), hi = lo;
  for (const Point3& p : mesh.vertices) {
    lo = lo.cwiseMin(xy(p));
    hi = hi.cwiseMax(xy(p));
  }
  FieldSamples samples;
  for (int j = 0; j < 3; ++j) {
    for (int i = 0; i < 3; ++i) {
      const double angle = (20.0 + 35.0 * (3 * j + i)) * M_PI / 180;
      samples.points.push_back(lo + Point2((i + 1) / 4.0 * (hi.x() - lo.x()), (j + 1) / 4.0 * (hi.y() - lo.y())));
      samples.directions.push_back(Point2(std::cos(angle), std::sin(angle)));
    }
  }
  return samples;
}

std::vector<Case> cases(const TriMesh& mesh) {
  struct Field {
    std::string name;
    FieldOptions options;
  };
  std::vector<Field> fields;
  {
    Field f{"uniform30", {}};
    f.options.source = FieldSource::kGrid;
    f.options.grid = testing::uniform_grid(30);
    fields.push_back(f);
    f = {"samples", {}};
    f.options.source = FieldSource::kSamples;
    f.options.samples = lattice_samples(mesh);
    fields.push_back(f);
    f.name = "samples-paper-percell1";
    f.options.averaging = Averaging::kPaper;
    f.options.max_samples_per_cell = 1;
    f.options.max_grid_points_per_axis = 8;
    fields.push_back(f);
    f = {"boundary", {}};
    fields.push_back(f);
    f = {"boundary-idw-paper", {}};
    f.options.source = FieldSource::kBoundaryIdw;
    f.options.averaging = Averaging::kPaper;
    fields.push_back(f);
    f = {"boundary-laplace", {}};
    f.options.source = FieldSource::kBoundaryLaplace;
    fields.push_back(f);
    f.name = "boundary-laplace-samples";
    f.options.samples = lattice_samples(mesh);
    fields.push_back(f);
  }
  struct Pairing {
    std::string name;
    PairingStrategy strategy;
  };
  const Pairing pairings[] = {{"greedy", PairingStrategy::kGreedy},
                              {"repair", PairingStrategy::kRepair},
                              {"optimal", PairingStrategy::kOptimal}};
  struct Post {
    std::string name;
    bool all_quad;
    int smoothing;
    SmoothingMethod method;
  };
  const Post posts[] = {{"plain", false, 0, SmoothingMethod::kGuarded},
                        {"allquad", true, 0, SmoothingMethod::kGuarded},
                        {"smooth-guarded", false, 4, SmoothingMethod::kGuarded},
                        {"smooth-laplacian", false, 4, SmoothingMethod::kLaplacian},
                        {"allquad-smooth-guarded", true, 4, SmoothingMethod::kGuarded}};
  std::vector<Case> out;
  for (const Field& f : fields) {
    for (const Pairing& p : pairings) {
      for (const Post& post : posts) {
        Case c{f.name + "/" + p.name + "/" + post.name, {}};
        c.options.field = f.options;
        c.options.pairing = p.strategy;
        c.options.all_quad = post.all_quad;
        c.options.smoothing_iterations = post.smoothing;
        c.options.smoothing = post.method;
        out.push_back(std::move(c));
      }
    }
  }
  for (double weight : {0.0, 0.3, 1.0}) {  // eq. 8's two ends and a point between
    Case c{"uniform30/greedy/plain/weight" + std::to_string(weight).substr(0, 3), {}};
    c.options.field = fields[0].options;
    c.options.weight = weight;
    c.options.pairing = PairingStrategy::kGreedy;  // the name says greedy (recorded when it was the default)
    out.push_back(std::move(c));
  }
  // Issue 13's retriangulations before repair, with a field the mesh's sides do not follow and with the boundary's.
  for (const auto& [name, retriangulation] :
       {std::pair{"flip", Retriangulation::kFlip}, std::pair{"remesh", Retriangulation::kRemesh}}) {
    for (const bool uniform : {true, false}) {
      Case c{std::string(uniform ? "uniform30" : "boundary") + "/repair/" + name, {}};
      if (uniform) c.options.field = fields[0].options;
      c.options.pairing = PairingStrategy::kRepair;
      c.options.retriangulate = retriangulation;
      out.push_back(std::move(c));
    }
  }
  {
    Case c{"boundary/repair-unbounded/plain", {}};
    c.options.pairing = PairingStrategy::kRepair;
    c.options.repair_max_path_cost = std::numeric_limits<double>::infinity();
    out.push_back(std::move(c));
  }
  return out;
}

// One line: the counts (quads, triangles, vertices), hashes of the pairs and of the output vertices, and the metrics in
// round-trip precision.
std::string record(const ConvertResult& r) {
  if (!r.status.is_ok())
    return "status=" + std::to_string(static_cast<int>(r.status.code())) + " " + r.status.message();
  const QuadMesh& m = r.mesh;
  Hash pairs, coordinates;
  for (size_t q = 0; q < m.quads.size(); ++q) {
    for (Index v : m.quads[q]) pairs.add(v);
    for (int32_t s : m.quad_sources[q]) pairs.add(static_cast<uint32_t>(s));
  }
  for (size_t t = 0; t < m.triangles.size(); ++t) {
    for (Index v : m.triangles[t]) pairs.add(v);
    pairs.add(static_cast<uint32_t>(m.triangle_sources[t]));
  }
  for (const Point3& p : m.vertices)  // (x, y): the golden records of planar runs
    for (int k = 0; k < 2; ++k) coordinates.add_double(p[k]);
  const Metrics& x = r.metrics;
  char buffer[512];
  std::snprintf(buffer, sizeof buffer,
                "q=%zu t=%zu v=%zu pairs=%s xy=%s e_g=%.17g e_d=%.17g e_t=%.17g e_ti=%.17g max_e_g=%.17g "
                "min_sj=%.17g inv=%zu unm=%zu warn=%zu",
                m.quads.size(), m.triangles.size(), m.vertices.size(), pairs.hex().c_str(), coordinates.hex().c_str(),
                x.mean_e_g, x.mean_e_d, x.e_t, x.e_t_interior, x.max_e_g, x.min_scaled_jacobian, x.inverted_elements,
                x.unmeasured_elements, r.warnings.size());
  return buffer;
}

std::vector<testing::NamedMesh> fixtures() {
  std::vector<testing::NamedMesh> meshes = testing::irregular_meshes();
  meshes.insert(meshes.begin(), {"structured_9x7", testing::structured_grid(9, 7, 0.5)});
  // A structured grid with a tagged interior line (pairing keeps it) and a tagged boundary side.
  testing::NamedMesh tagged{"structured_8x8_tagged", testing::structured_grid(8, 8)};
  for (Index i = 0; i < 8; ++i) tagged.mesh.tagged_edges.push_back({4 * 9 + i, 4 * 9 + i + 1, 7});
  tagged.mesh.tagged_edges.push_back({0, 1, 3});
  meshes.insert(meshes.begin() + 1, std::move(tagged));
  return meshes;
}

// "mesh field/pairing/post" → record line, in the order computed.
std::vector<std::pair<std::string, std::string>> compute_all() {
  std::vector<std::pair<std::string, std::string>> lines;
  for (const auto& [name, mesh] : fixtures()) {
    for (const Case& c : cases(mesh)) lines.emplace_back(name + " " + c.name, record(convert(mesh, c.options)));
  }
  return lines;
}

TEST(PlanarRegression, EveryFixtureGivesTheRecordedPairsAndFigures) {
  const auto lines = compute_all();
  size_t gmsh_made = 0;
  for (const auto& m : testing::irregular_meshes()) gmsh_made += m.name.ends_with(".msh");
  ASSERT_GE(gmsh_made, 5u) << "the gmsh-made fixtures in tests/data were not read";

  if (const char* regenerate = std::getenv("QUADIFY_REGENERATE_GOLDEN"); regenerate && *regenerate == '1') {
    std::ofstream out(golden_path());
    out << "# Planar regression record (tests/core/regression_test.cpp). Regenerate ONLY for an intended change of\n"
           "# output: QUADIFY_REGENERATE_GOLDEN=1 build/tests/core/core_tests --gtest_filter='PlanarRegression.*'\n";
    for (const auto& [key, value] : lines) out << key << " | " << value << "\n";
    ASSERT_TRUE(out.good()) << "could not write " << golden_path();
    GTEST_SKIP() << "regenerated " << golden_path() << " (" << lines.size() << " cases)";
  }

  std::ifstream in(golden_path());
  ASSERT_TRUE(in.good()) << "missing " << golden_path() << "; see the comment at the top of this test";
  std::map<std::string, std::string> expected;
  for (std::string line; std::getline(in, line);) {
    if (line.empty() || line[0] == '#') continue;
    const size_t cut = line.rfind(" | ");
    ASSERT_NE(cut, std::string::npos) << "malformed golden line: " << line;
    expected[line.substr(0, cut)] = line.substr(cut + 3);
  }
  size_t differ = 0;
  for (const auto& [key, value] : lines) {
    const auto it = expected.find(key);
    if (it == expected.end()) {
      ADD_FAILURE() << key << ": not in the golden file";
      continue;
    }
    if (it->second != value) {
      if (++differ <= 20) ADD_FAILURE() << key << "\n  expected " << it->second << "\n  got      " << value;
    }
    expected.erase(it);
  }
  EXPECT_EQ(differ, 0u) << "cases whose output changed";
  for (const auto& [key, value] : expected) ADD_FAILURE() << key << ": in the golden file but no longer computed";
}

}  // namespace
}  // namespace quadify
