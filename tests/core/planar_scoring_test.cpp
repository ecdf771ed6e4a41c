// The planar scoring's eqs. 6 and 7 in lanes against quad_score and geometric_irregularity, one quad at a time.
#include "planar_scoring.hpp"

#include <gtest/gtest.h>

#include <bit>
#include <cmath>
#include <limits>
#include <random>

#include "quadify/field/direction_field.hpp"
#include "quadify/field/surface_field.hpp"
#include "quadify/pairing.hpp"

namespace quadify {
namespace {

// Quads of every kind eq. 6 and 7 tell apart: convex ones (squares, rectangles, rhombi, kites turned any way), ones
// that are not (a reflex or collinear corner, crossed sides), a side of length 0, a corner at infinity or NaN, and
// coordinates so large or small that the squared lengths over- or underflow.
std::vector<Quad> quads_of_every_kind() {
  std::mt19937_64 random(17);
  std::uniform_real_distribution<double> unit(0, 1), angle(0, 2 * std::numbers::pi);
  std::vector<Quad> quads;
  for (int i = 0; i < 3000; ++i) {  // four corners anywhere in a box: many not convex
    Quad q;
    for (auto& p : q) p = Point2(unit(random) * 3 - 1, unit(random) * 3 - 1);
    quads.push_back(q);
  }
  for (int i = 0; i < 3000; ++i) {  // nearly regular: a turned rectangle with its corners moved a little
    const double a = angle(random), w = 0.5 + unit(random), h = 0.5 + unit(random), jitter = 0.2 * unit(random);
    const Point2 u(std::cos(a), std::sin(a)), v(-std::sin(a), std::cos(a)), at(unit(random) * 5, unit(random) * 5);
    const Point2 corners[4] = {Point2(0, 0), Point2(w, 0), Point2(w, h), Point2(0, h)};
    Quad q;
    for (int k = 0; k < 4; ++k) {
      const Point2 c = corners[k] + jitter * Point2(unit(random) - 0.5, unit(random) - 0.5);
      q[k] = at + c.x() * u + c.y() * v;
    }
    quads.push_back(q);
  }
  const double inf = std::numeric_limits<double>::infinity(), nan = std::numeric_limits<double>::quiet_NaN();
  const Quad square = {Point2(0, 0), Point2(1, 0), Point2(1, 1), Point2(0, 1)};
  for (const double scale : {1.0, 1e-170, 1e-155, 1e150, 1e160, 1e300}) {
    Quad q = square;
    for (auto& p : q) p *= scale;
    quads.push_back(q);
  }
  quads.push_back({Point2(0, 0), Point2(0, 0), Point2(1, 1), Point2(0, 1)});      // a side of length 0
  quads.push_back({Point2(0, 0), Point2(1, 0), Point2(2, 0), Point2(0, 1)});      // a straight corner
  quads.push_back({Point2(0, 0), Point2(1, 1), Point2(1, 0), Point2(0, 1)});      // crossed sides
  quads.push_back({Point2(0, 0), Point2(1, 0), Point2(inf, 1), Point2(0, 1)});    // a corner at infinity
  quads.push_back({Point2(0, 0), Point2(1, 0), Point2(nan, 1), Point2(0, 1)});    // a corner NaN
  quads.push_back({Point2(0, 0), Point2(1, 0), Point2(1, 1e-13), Point2(0, 1)});  // nearly a triangle
  return quads;
}

// A grid field whose direction turns across the box, with a point of no direction (two crossing vectors cancel in the
// cross average) so that some quads read none.
DirectionField turning_field() {
  DirectionGrid grid;
  grid.spec = {Point2(-1, -1), Point2(1.5, 1.5), 3, 3};
  for (int j = 0; j < 3; ++j)
    for (int i = 0; i < 3; ++i) {
      const double a = 0.4 * i + 0.9 * j;
      grid.directions.emplace_back(std::cos(a), std::sin(a));
    }
  return DirectionField::from_grid(grid, Averaging::kCross);
}

uint64_t bits(double x) { return std::bit_cast<uint64_t>(x); }

// Every quad scored in chunks of 50 on lanes of 2 and of 4, and alone by quad_score: the same candidates, and eq. 6
// and eq. 7 the same bits, with and without a field weight.
TEST(PlanarScoring, LanesGiveEachQuadTheFiguresQuadScoreGivesItAlone) {
  const std::vector<Quad> quads = quads_of_every_kind();
  const DirectionField grid = turning_field();
  DirectionGrid none_grid;
  none_grid.spec = {Point2(-1, -1), Point2(3, 3), 2, 2};
  const Point2 diagonal(std::sqrt(0.5), std::sqrt(0.5));  // a cross 45° from (1, 0): their average cancels
  none_grid.directions = {Point2(1, 0), diagonal, diagonal, Point2(1, 0)};
  const DirectionField none = DirectionField::from_grid(none_grid, Averaging::kCross);  // zero on x = 0.5, y = 0.5
  size_t candidates = 0, not_candidates = 0, no_direction = 0;
  for (const DirectionField* field : {&grid, &none}) {
    for (const double weight : {0.0, 0.5, 1.0}) {
      for (const int width : {2, 4}) {
        for (size_t first = 0; first < quads.size(); first += 50) {
          std::vector<detail::PlanarCandidate> chunk;
          for (size_t i = first; i < std::min(quads.size(), first + 50); ++i)
            chunk.push_back({quads[i], static_cast<int32_t>(i), static_cast<int32_t>(i + 1)});
          detail::score_planar_quads(chunk, *field, weight, width);
          for (const auto& c : chunk) {
            std::array<Point3, 4> q3;
            for (int k = 0; k < 4; ++k) q3[k] = Point3(c.quad[k].x(), c.quad[k].y(), 0);
            const auto alone = quad_score(q3, *field, weight, c.t0, c.t1, -2.0);
            const std::string where = "quad " + std::to_string(c.t0) + ", width " + std::to_string(width) +
                                      ", weight " + std::to_string(weight);
            ASSERT_EQ(c.is_candidate, alone.has_value()) << where;
            if (!alone) {
              ++not_candidates;
              continue;
            }
            ++candidates;
            no_direction += weight > 0 && FieldView(*field).in_plane(c.quad, c.t0, c.t1).squaredNorm() == 0;
            EXPECT_EQ(bits(c.e_g), bits(alone->e_g)) << where << ": e_g " << c.e_g << " against " << alone->e_g;
            EXPECT_EQ(bits(c.e_d), bits(alone->e_d)) << where << ": e_d " << c.e_d << " against " << alone->e_d;
          }
        }
      }
    }
  }
  // The kinds were all there: candidates and quads that are none, and reads with no direction.
  EXPECT_GT(candidates, 10000u);
  EXPECT_GT(not_candidates, 1000u);
  EXPECT_GT(no_direction, 0u);
}

// Four quads at a time (the flips' pre-test, flip.cpp) on lanes of 2 and of 4: eq. 6 of each the bits of
// geometric_irregularity, 1 where it rejects the quad early.
TEST(PlanarScoring, FourIrregularitiesAreTheScalarFunctionsBits) {
  const std::vector<Quad> quads = quads_of_every_kind();
  size_t compared = 0;
  for (const int width : {2, 4}) {
    for (size_t first = 0; first + 4 <= quads.size(); first += 4) {
      const std::array<Quad, 4> four = {quads[first], quads[first + 1], quads[first + 2], quads[first + 3]};
      const std::array<double, 4> e_g = detail::four_irregularities(four, width);
      for (size_t i = 0; i < 4; ++i, ++compared) {
        const double alone = geometric_irregularity(four[i]);
        EXPECT_EQ(bits(e_g[i]), bits(alone))
            << "quad " << first + i << ", width " << width << ": " << e_g[i] << " against " << alone;
      }
    }
  }
  EXPECT_GT(compared, 2 * 6000u);
}

// The same with eq. 7 (remesh's search, quad_descent.cpp): four_figures on lanes of 2 and of 4 gives each quad's e_g
// and e_d the bits of geometric_irregularity and directionality_error, along a direction that turns from quad to
// quad, and along none (zero: e_d 0) on every fifth.
TEST(PlanarScoring, FourFiguresAreTheScalarFunctionsBits) {
  const std::vector<Quad> quads = quads_of_every_kind();
  size_t compared = 0, along_none = 0;
  for (const int width : {2, 4}) {
    for (size_t first = 0; first + 4 <= quads.size(); first += 4) {
      std::array<Quad, 4> four;
      std::array<Point2, 4> directions;
      for (size_t i = 0; i < 4; ++i) {
        const size_t q = first + i;
        const double a = 0.37 * static_cast<double>(q);
        four[i] = quads[q], directions[i] = q % 5 == 0 ? Point2::Zero() : Point2(std::cos(a), std::sin(a));
      }
      const detail::FourFigures figures = detail::four_figures(four, directions, width);
      for (size_t i = 0; i < 4; ++i, ++compared) {
        const double e_g = geometric_irregularity(four[i]), e_d = directionality_error(four[i], directions[i]);
        const std::string where = "quad " + std::to_string(first + i) + ", width " + std::to_string(width);
        EXPECT_EQ(bits(figures.e_g[i]), bits(e_g)) << where << ": e_g " << figures.e_g[i] << " against " << e_g;
        EXPECT_EQ(bits(figures.e_d[i]), bits(e_d)) << where << ": e_d " << figures.e_d[i] << " against " << e_d;
        along_none += directions[i].squaredNorm() == 0;
      }
    }
  }
  EXPECT_GT(compared, 2 * 6000u);
  EXPECT_GT(along_none, 0u);
}

}  // namespace
}  // namespace quadify
