// The surface scoring's field reads in lanes against FieldView's steps taken one read at a time.
#include "surface_scoring.hpp"

#include <gtest/gtest.h>

#include <bit>
#include <cmath>
#include <cstring>
#include <limits>
#include <random>

#include "quadify/field/field_options.hpp"
#include "quadify/pairing.hpp"
#include "quadify/surface.hpp"
#include "quadify/validation.hpp"
#include "surface_meshes.hpp"

namespace quadify {
namespace {

struct Reads {
  std::vector<SurfaceQuad> quads;
  std::vector<FieldPoint> points;
};

// Every interior edge's quad of `mesh` in its best-fit plane, and where eq. 7 reads the field for it.
Reads quads_of(const TriMesh& mesh, const TriAdjacency& adjacency) {
  Reads r;
  for (size_t t = 0; t < mesh.triangles.size(); ++t) {
    for (int k = 0; k < 3; ++k) {
      const int32_t nb = adjacency.neighbor[t][k];
      if (nb == kNone || nb < static_cast<int32_t>(t)) continue;
      r.quads.push_back(
          surface_quad(corners3(mesh.vertices, quad_of(mesh, static_cast<Index>(t), k, static_cast<Index>(nb)))));
      r.points.push_back(directionality_point(r.quads.back(), static_cast<int32_t>(t), nb));
    }
  }
  return r;
}

// The unit tangent end_directionality passes to eq. 7, by FieldView's steps for this one read.
Point2 tangent_in_steps(const FieldView& field, const FieldPoint& point, const TangentFrame& frame) {
  FieldView::Read read;
  field.begin_read(point.triangle, point.at, read);
  field.blend(read);
  field.decode(read);
  return directionality_tangent(frame, field, read);
}

// All reads of `r` in lanes of `width`, 50 at a time (score_candidates' largest chunk), each against its steps, bit for
// bit; the number the lanes took (not handed back to the steps).
size_t expect_lanes_read_as_steps(const FieldView& field, const Reads& r, int width, const std::string& name) {
  size_t in_steps = 0;
  for (size_t first = 0; first < r.points.size(); first += 50) {
    const size_t count = std::min<size_t>(50, r.points.size() - first);
    std::vector<const SurfaceQuad*> quads;
    for (size_t i = first; i < first + count; ++i) quads.push_back(&r.quads[i]);
    std::vector<Point2> tangents(count);
    std::vector<double> e_d(count);
    EXPECT_TRUE(detail::read_directionality(field, quads.data(), &r.points[first], count, e_d.data(), tangents.data(),
                                            width, &in_steps));
    for (size_t i = 0; i < count; ++i) {
      const SurfaceQuad& q = r.quads[first + i];
      const Point2 expected = tangent_in_steps(field, r.points[first + i], q.frame);
      EXPECT_EQ(std::bit_cast<uint64_t>(e_d[i]), std::bit_cast<uint64_t>(directionality_error(q.in_plane, expected)))
          << name << ", width " << width << ", read " << first + i;
      EXPECT_EQ(std::bit_cast<uint64_t>(tangents[i].x()), std::bit_cast<uint64_t>(expected.x()))
          << name << ", width " << width << ", read " << first + i;
      EXPECT_EQ(std::bit_cast<uint64_t>(tangents[i].y()), std::bit_cast<uint64_t>(expected.y()))
          << name << ", width " << width << ", read " << first + i;
    }
  }
  return r.points.size() - in_steps;
}

// On the four curved surfaces (the bent sheet's flat half at one z: its triangles' frames are the plane's own, which
// the lanes leave to the steps), with the boundary field (per vertex), a direction (per triangle) and random values per
// vertex (some zero, some along the normal, some tiny or huge: the encode's and decode's other branches), at every
// lane width the build has: the same bits as the steps, and most reads taken in lanes.
TEST(SurfaceScoring, FieldReadsInLanesGiveTheStepsBitsAtEveryWidth) {
  std::mt19937_64 random(9);
  std::uniform_real_distribution<double> unit(-1, 1);
  size_t in_lanes = 0, reads = 0;
  for (const auto& [name, surface] : testing::curved_surfaces()) {
    TriMesh mesh = surface;
    MeshCheck check = validate_and_orient(mesh);
    ASSERT_TRUE(check.status.is_ok()) << name;
    const Reads r = quads_of(mesh, check.adjacency);
    std::vector<std::pair<std::string, MeshField>> fields;
    FieldOptions direction;
    direction.source = FieldSource::kDirection;
    direction.direction = Point3(std::cos(0.5), std::sin(0.5), 0.2);
    for (const FieldOptions& options : {FieldOptions{}, direction}) {
      MeshField field;
      ASSERT_TRUE(build_field(mesh, check.adjacency, options, {}, 1, field).is_ok()) << name;
      fields.emplace_back(options.source == FieldSource::kDirection ? "direction" : "boundary", std::move(field));
    }
    SurfaceField random_values{SurfaceField::At::kVertex, Averaging::kCross, {}, {}};
    const std::vector<Point3> normals = vertex_normals(mesh);
    for (size_t v = 0; v < mesh.vertices.size(); ++v) {
      const int kind = static_cast<int>(random() % 16);
      Point3 value(unit(random), unit(random), unit(random));
      if (kind == 0) value = Point3::Zero();
      if (kind == 1) value = normals[v];
      if (kind == 2) value *= 1e-160;
      if (kind == 3) value *= 1e160;
      random_values.values.push_back(value);
    }
    fields.emplace_back("random values", MeshField(random_values));
    for (const auto& [field_name, field] : fields) {
      const FieldView view(field, mesh);
      for (const int width : {2, 4}) {
        in_lanes += expect_lanes_read_as_steps(view, r, width, name + ", " + field_name);
        reads += r.points.size();
      }
    }
  }
  EXPECT_GT(in_lanes, reads * 3 / 4);
}

// The quads' first steps in lanes (the warp test, the frame, the corners in it, eq. 6, where eq. 7 reads the field)
// against quad_splits, warp_exceeds, surface_quad, geometric_irregularity and directionality_point of each quad alone,
// bit for bit, at every lane width: every candidate quad of the four surfaces, and random quads (some at one z, facing
// up or down, some with coincident corners, huge or tiny, or not finite), at warp limits that refuse many, few or none.
TEST(SurfaceScoring, QuadsInLanesGiveEachQuadsOwnWarpTestAndFrameAtEveryWidth) {
  std::vector<std::array<Point3, 4>> quads;
  for (const auto& [name, surface] : testing::curved_surfaces()) {
    TriMesh mesh = surface;
    MeshCheck check = validate_and_orient(mesh);
    ASSERT_TRUE(check.status.is_ok()) << name;
    for (const SurfaceQuad& q : quads_of(mesh, check.adjacency).quads) quads.push_back(q.corners);
  }
  std::mt19937_64 random(12);
  std::uniform_real_distribution<double> unit(-1, 1);
  for (int i = 0; i < 4000; ++i) {
    std::array<Point3, 4> q;
    const double scale = std::array<double, 4>{1, 1e-150, 1e150, 3}[i % 4];
    for (int k = 0; k < 4; ++k)
      q[k] = scale * Point3(std::cos(k * M_PI / 2) + 0.3 * unit(random), std::sin(k * M_PI / 2) + 0.3 * unit(random),
                            0.4 * unit(random));
    const int kind = static_cast<int>(random() % 8);
    if (kind == 0) std::swap(q[1], q[3]);  // at one z below, facing down
    if (kind <= 1)
      for (Point3& p : q) p.z() = 0.5;
    if (kind == 2) q[2] = q[1];
    if (kind == 3) q[3].y() = std::numeric_limits<double>::quiet_NaN();
    if (kind == 4) q[0].x() = std::numeric_limits<double>::infinity();
    quads.push_back(q);
  }
  size_t refused = 0, irregular = 0;
  for (const double max_warp_deg : {30.0, 8.0, 0.5, 180.0}) {
    const double cos_max_warp = max_warp_deg >= 180 ? -2.0 : std::cos(max_warp_deg * M_PI / 180);
    for (const int width : {2, 4}) {
      for (size_t first = 0; first < quads.size(); first += 50) {
        std::vector<detail::SurfaceCandidate> chunk;
        for (size_t i = first; i < std::min(first + 50, quads.size()); ++i) chunk.emplace_back(quads[i], 0, 1);
        detail::score_quads_in_lanes(chunk, cos_max_warp, width);
        for (size_t i = 0; i < chunk.size(); ++i) {
          const std::array<Point3, 4>& q = quads[first + i];
          const bool exceeds = warp_exceeds(quad_splits(q), cos_max_warp);
          ASSERT_EQ(chunk[i].is_candidate, !exceeds) << "quad " << first + i << ", width " << width;
          refused += exceeds;
          if (exceeds) continue;
          const SurfaceQuad alone = surface_quad(q);
          const SurfaceQuad& lanes = chunk[i].quad;
          const auto same = [](const auto& a, const auto& b) {
            return std::memcmp(a.data(), b.data(), sizeof(double) * a.size()) == 0;
          };
          EXPECT_EQ(lanes.frame.is_xy, alone.frame.is_xy) << "quad " << first + i;
          EXPECT_TRUE(same(lanes.frame.origin, alone.frame.origin) && same(lanes.frame.n, alone.frame.n) &&
                      same(lanes.frame.e1, alone.frame.e1) && same(lanes.frame.e2, alone.frame.e2))
              << "quad " << first + i << ", width " << width;
          for (int k = 0; k < 4; ++k)
            EXPECT_TRUE(same(lanes.in_plane[k], alone.in_plane[k])) << "quad " << first + i << ", corner " << k;
          const FieldPoint point = directionality_point(alone, 0, 1);
          EXPECT_EQ(chunk[i].point.triangle, point.triangle) << "quad " << first + i;
          EXPECT_TRUE(same(chunk[i].point.at, point.at)) << "quad " << first + i << ", width " << width;
          const double e_g = geometric_irregularity(alone.in_plane);
          EXPECT_EQ(std::bit_cast<uint64_t>(chunk[i].e_g), std::bit_cast<uint64_t>(e_g)) << "quad " << first + i;
          irregular += e_g == 1.0;
        }
      }
    }
  }
  EXPECT_GT(refused, quads.size());  // over the four limits
  EXPECT_GT(irregular, 100u);        // eq. 6's early ends (not strictly convex, a side of length 0, …) among them
  // At a limit within ulps of a quad's own split cosine, where the squares cannot decide and the root does.
  size_t near = 0;
  for (size_t i = 0; i < quads.size(); i += 7) {
    const QuadSplits splits = quad_splits(quads[i]);
    const double product = splits.u[0].squaredNorm() * splits.v[0].squaredNorm();
    const double cosine = splits.u[0].dot(splits.v[0]) / std::sqrt(product);
    if (!(std::abs(cosine) >= 1e-10 && std::abs(cosine) < 1)) continue;
    for (int ulps = -3; ulps <= 3; ++ulps) {
      const double c = std::bit_cast<double>(std::bit_cast<uint64_t>(cosine) + ulps);
      for (const int width : {2, 4}) {
        std::vector<detail::SurfaceCandidate> one;
        one.emplace_back(quads[i], 0, 1);
        detail::score_quads_in_lanes(one, c, width);
        ASSERT_EQ(one[0].is_candidate, !warp_exceeds(splits, c)) << "quad " << i << ", " << ulps << " ulps";
      }
    }
    ++near;
  }
  EXPECT_GT(near, 500u);
}

// A field the lanes do not read (values per vertex averaged as plain vectors) is left to the steps: nothing read.
TEST(SurfaceScoring, LanesRefuseAFieldAveragedAsVectors) {
  const TriMesh mesh = testing::curved_surfaces()[0].second;
  const MeshField field = SurfaceField{
      SurfaceField::At::kVertex, Averaging::kPaper, std::vector<Point3>(mesh.vertices.size(), Point3(1, 0, 0)), {}};
  const FieldView view(field, mesh);
  const SurfaceQuad q = surface_quad(corners3(mesh.vertices, quad_of(mesh, 0, 1, 1)));
  const FieldPoint point = directionality_point(q, 0, 1);
  const SurfaceQuad* quad = &q;
  double e_d = 7;
  Point2 tangent(7, 7);
  EXPECT_FALSE(detail::read_directionality(view, &quad, &point, 1, &e_d, &tangent));
  EXPECT_EQ(e_d, 7);
  EXPECT_EQ(tangent, Point2(7, 7));
}

}  // namespace
}  // namespace quadify
