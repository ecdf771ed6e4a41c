#include "quadify/field.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdint>
#include <limits>
#include <random>
#include <string>
#include <utility>
#include <vector>

#include "angles.hpp"
#include "field/grid_cell.hpp"
#include "fixtures.hpp"
#include "quadify/validation.hpp"

namespace quadify {
namespace {

double degrees_of(const Point2& d) { return std::atan2(d.y(), d.x()) * 180 / M_PI; }

DirectionGrid two_by_two(Point2 d00, Point2 d10, Point2 d01, Point2 d11) {
  DirectionGrid grid;
  grid.spec = {Point2(0, 0), Point2(1, 1), 2, 2};
  grid.directions = {d00, d10, d01, d11};  // row by row: (0,0), (1,0), then (0,1), (1,1)
  return grid;
}

// grid_cell finds the cell without std::floor: the same cell and parameter, bit for bit, as floor(u) clamped to
// [0, n − 2] gives, for ratios below, inside, on the lines of and beyond grids of 2, 3 and 100 points, signed zeros,
// infinities and NaN.
TEST(GridField, CellIsTheClampedFloorOfTheRatio) {
  const auto reference = [](double p, double origin, double spacing, int n) {
    const double ratio = (p - origin) / spacing;
    const double u = std::isnan(ratio) ? 0.0 : ratio;
    const int i = static_cast<int>(std::clamp(std::floor(u), 0.0, static_cast<double>(n - 2)));
    return std::pair<int, double>{i, std::clamp(u - i, 0.0, 1.0)};
  };
  std::vector<double> points = {-0.0,
                                0.0,
                                -1e-300,
                                1e-300,
                                0.5,
                                1.0,
                                1.5,
                                2.0,
                                97.0,
                                98.0,
                                98.5,
                                99.0,
                                150.0,
                                -3.5,
                                std::nextafter(1.0, 0.0),
                                std::nextafter(98.0, 0.0),
                                std::nextafter(98.0, 200.0),
                                std::numeric_limits<double>::infinity(),
                                -std::numeric_limits<double>::infinity(),
                                std::numeric_limits<double>::quiet_NaN(),
                                1e300,
                                -1e300};
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> anywhere(-10, 110);
  for (int k = 0; k < 10000; ++k) points.push_back(anywhere(rng));
  for (const int n : {2, 3, 100})
    for (const double p : points) {
      const auto [i, s] = detail::grid_cell(p, 0.0, 1.0, n);
      const auto [ri, rs] = reference(p, 0.0, 1.0, n);
      EXPECT_EQ(i, ri) << p << " on " << n << " points";
      EXPECT_EQ(std::bit_cast<uint64_t>(s), std::bit_cast<uint64_t>(rs)) << p << " on " << n << " points";
    }
}

TEST(GridField, BilinearInterpolationInPaperMode) {
  const auto field =
      DirectionField::from_grid(two_by_two(Point2(1, 0), Point2(1, 0), Point2(0, 1), Point2(0, 1)), Averaging::kPaper);
  // At (0.5, 0.25): eq. 5 gives 0.75·(1,0) + 0.25·(0,1), normalised.
  const Point2 d = field.direction_at(Point2(0.5, 0.25));
  EXPECT_NEAR(d.x(), 0.75 / std::sqrt(0.625), 1e-14);
  EXPECT_NEAR(d.y(), 0.25 / std::sqrt(0.625), 1e-14);
  // Outside the grid the nearest cell clamps: (5, −3) reads the corner (1, 0).
  const Point2 outside = field.direction_at(Point2(5, -3));
  EXPECT_NEAR(outside.x(), 1.0, 1e-15);
  EXPECT_NEAR(outside.y(), 0.0, 1e-15);
}

TEST(GridField, CrossModeTreatsPerpendicularDirectionsAsTheSame) {
  const auto grid = two_by_two(at_degrees(0), at_degrees(90), at_degrees(180), at_degrees(-90));
  const Point2 cross = DirectionField::from_grid(grid, Averaging::kCross).direction_at(Point2(0.5, 0.5));
  EXPECT_NEAR(std::abs(cross.x()), 1.0, 1e-12);  // all four are the same quad alignment: 0°
  // The plain vector sum of 0°, 90°, 180°, −90° cancels: no direction at the centre.
  EXPECT_EQ(DirectionField::from_grid(grid, Averaging::kPaper).direction_at(Point2(0.5, 0.5)), Point2::Zero());
}

TEST(GridField, CrossModeAveragesAngles) {
  // 10° and 30° on the two columns: halfway, (cos 40°, sin 40°) and (cos 120°, sin 120°) average to 80°,
  // which reads back as 20°.
  const auto grid = two_by_two(at_degrees(10), at_degrees(30), at_degrees(10), at_degrees(30));
  EXPECT_NEAR(degrees_of(DirectionField::from_grid(grid, Averaging::kCross).direction_at(Point2(0.5, 0.7))), 20.0,
              1e-12);
}

TEST(GridField, NonFinitePointHasNoDirection) {
  const auto field =
      DirectionField::from_grid(two_by_two(Point2(1, 0), Point2(1, 0), Point2(1, 0), Point2(1, 0)), Averaging::kCross);
  for (const Point2& p : {Point2(NAN, 0.5), Point2(0.5, NAN), Point2(INFINITY, -INFINITY)})
    EXPECT_EQ(field.direction_at(p), Point2::Zero()) << p.transpose();
  // A finite point far outside still reads the nearest cell.
  EXPECT_NEAR(field.direction_at(Point2(1e300, -1e300)).x(), 1.0, 1e-15);
}

// A grid of one value decodes the values near it once (direction_field.hpp, near_uniform_): every point must
// still read what decoding its own interpolated value gives, bit for bit. The test interpolates eq. 5 itself and
// decodes with the public decode_direction, at points inside the grid's one cell (where the weights round) and
// outside it, in both averagings and at several angles.
TEST(GridField, AUniformGridReadsWhatDecodingEachPointsValueGivesBitForBit) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> unit(0, 1);
  const auto same_bits = [](double a, double b) { return std::bit_cast<uint64_t>(a) == std::bit_cast<uint64_t>(b); };
  for (const Averaging averaging : {Averaging::kCross, Averaging::kPaper}) {
    // Also signed zeros: the bit patterns next to -0.0 wrap (a NaN's on one side), which the lookup must survive.
    std::vector<std::pair<std::string, Point2>> directions;
    for (const double degrees : {0.0, 30.0, 45.0, 100.0, -170.0})
      directions.emplace_back(std::to_string(degrees) + "°", at_degrees(degrees));
    for (const Point2& d : {Point2(-0.0, 1.0), Point2(-1.0, -0.0), Point2(0.0, -1.0)}) {
      directions.emplace_back("(" + std::to_string(d.x()) + ", " + std::to_string(d.y()) + ")", d);
    }
    for (const auto& [degrees, d] : directions) {
      const DirectionField field = DirectionField::from_grid(two_by_two(d, d, d, d), averaging);
      const Point2 v = encode_direction(d.normalized(), averaging);  // what the grid holds at each point
      for (int k = 0; k < 20000; ++k) {
        const double x = k % 10 == 0 ? 4 * unit(rng) - 2 : unit(rng), y = k % 10 == 0 ? 4 * unit(rng) - 2 : unit(rng);
        const double s = std::clamp(x, 0.0, 1.0), t = std::clamp(y, 0.0, 1.0);
        const double w00 = (1 - s) * (1 - t), w01 = (1 - s) * t, w10 = s * (1 - t), w11 = s * t;
        const Point2 value = w00 * v + w01 * v + w10 * v + w11 * v;
        const Point2 expected = decode_direction(value, w00 + w01 + w10 + w11, averaging);
        const Point2 got = field.direction_at(Point2(x, y));
        ASSERT_TRUE(same_bits(got.x(), expected.x()) && same_bits(got.y(), expected.y()))
            << degrees << "° at (" << x << ", " << y << "): " << got.transpose() << " against " << expected.transpose();
      }
    }
  }
}

TEST(SampleField, InverseSquareWeightsOfEquationNine) {
  FieldSamples samples;
  samples.points = {Point2(0, 0), Point2(3, 0)};
  samples.directions = {Point2(2, 0), Point2(0, 5)};      // any length: the paper's d_k are unit vectors
  const GridSpec spec{Point2(1, 0), Point2(1, 1), 2, 2};  // grid point (0, 0) sits at (1, 0)
  // At (1, 0): weights 1/1² and 1/2²: d = (1, 0) + (0, 1)/4.
  const auto paper = DirectionField::from_samples(samples, spec, Averaging::kPaper);
  EXPECT_NEAR(paper.encoded_values()[0].x(), 1.0, 1e-15);
  EXPECT_NEAR(paper.encoded_values()[0].y(), 0.25, 1e-15);
  EXPECT_NEAR(degrees_of(paper.direction_at(Point2(1, 0))), std::atan(0.25) * 180 / M_PI, 1e-12);
  // As crosses both are (1, 0): the sum is (1.25, 0) and the direction 0°.
  const auto cross = DirectionField::from_samples(samples, spec, Averaging::kCross);
  EXPECT_NEAR(cross.encoded_values()[0].x(), 1.25, 1e-15);
  EXPECT_NEAR(degrees_of(cross.direction_at(Point2(1, 0))), 0.0, 1e-12);
}

TEST(SampleField, SampleOnAGridPointTakesThatPoint) {
  FieldSamples samples;
  samples.points = {Point2(1, 0), Point2(1.5, 0.5)};
  samples.directions = {at_degrees(30), at_degrees(-60)};
  const auto field = DirectionField::from_samples(samples, {Point2(1, 0), Point2(1, 1), 2, 2}, Averaging::kPaper);
  EXPECT_NEAR(degrees_of(field.direction_at(Point2(1, 0))), 30.0, 1e-12);
}

TEST(SampleField, AtMostKSamplesPerCellTamesClusters) {
  // 50 identical samples at 0° in the cell at the origin and one at 90° far away, on a 3 × 2 grid of
  // unit cells. Read at grid point (2, 0), which is 2 from the cluster and 1 from the lone sample.
  FieldSamples samples;
  for (int k = 0; k < 50; ++k) {
    samples.points.push_back(Point2(0.5, 0.5));
    samples.directions.push_back(at_degrees(0));
  }
  samples.points.push_back(Point2(2.5, 0.5));
  samples.directions.push_back(at_degrees(90));
  const GridSpec spec{Point2(0, 0), Point2(1, 1), 4, 2};
  // Distances² to grid point (2, 0): cluster 1.5² + 0.5² = 2.5, lone sample 0.5² + 0.5² = 0.5.
  const auto all = DirectionField::from_samples(samples, spec, Averaging::kPaper, 0);
  EXPECT_NEAR(all.encoded_values()[2].x(), 50 / 2.5, 1e-12);
  EXPECT_NEAR(all.encoded_values()[2].y(), 1 / 0.5, 1e-12);
  const auto one_per_cell = DirectionField::from_samples(samples, spec, Averaging::kPaper, 1);
  EXPECT_NEAR(one_per_cell.encoded_values()[2].x(), 1 / 2.5, 1e-12);
  EXPECT_NEAR(one_per_cell.encoded_values()[2].y(), 1 / 0.5, 1e-12);
}

TEST(BoundaryField, PaperModeCancelsAtTheCentreOfASquareAndCrossModeDoesNot) {
  TriMesh square = testing::structured_grid(8, 8, 0.25);  // the square [0, 2]²
  const MeshCheck check = validate_and_orient(square);
  ASSERT_TRUE(check.status.is_ok());
  const FieldSamples samples = boundary_samples(square, check.adjacency);
  ASSERT_EQ(samples.points.size(), 32u);                      // 8 boundary edges a side
  const GridSpec spec{Point2(0, 0), Point2(0.5, 0.5), 5, 5};  // grid point 12 is the centre (1, 1)
  double weight_sum = 0;  // eq. 9's weights, which the grid stores in units of its cell area (0.5 × 0.5)
  for (const Point2& p : samples.points) weight_sum += 0.25 / (p - Point2(1, 1)).squaredNorm();

  const auto paper = DirectionField::from_samples(samples, spec, Averaging::kPaper);
  EXPECT_LT(paper.encoded_values()[12].norm(), 1e-12 * weight_sum);
  EXPECT_EQ(paper.direction_at(Point2(1, 1)), Point2::Zero());

  const auto cross = DirectionField::from_samples(samples, spec, Averaging::kCross);
  EXPECT_NEAR(cross.encoded_values()[12].x(), weight_sum, 1e-9 * weight_sum);  // every tangent is 0° or 90°
  const Point2 d = cross.direction_at(Point2(1, 1));
  EXPECT_NEAR(std::abs(d.x() * d.y()), 0.0, 1e-12);
  EXPECT_NEAR(d.norm(), 1.0, 1e-12);
}

TEST(BoundaryField, SamplesSitAtBoundaryMidpointsAlongCounterClockwiseTangents) {
  TriMesh mesh = testing::structured_grid(1, 1);
  const MeshCheck check = validate_and_orient(mesh);
  const FieldSamples s = boundary_samples(mesh, check.adjacency);
  ASSERT_EQ(s.points.size(), 4u);
  for (size_t k = 0; k < 4; ++k) {
    // On the unit square, the counter-clockwise tangent at midpoint m is (0.5 − m.y, m.x − 0.5)·2.
    const Point2& m = s.points[k];
    EXPECT_NEAR(s.directions[k].x(), 2 * (0.5 - m.y()), 1e-15);
    EXPECT_NEAR(s.directions[k].y(), 2 * (m.x() - 0.5), 1e-15);
  }
}

TEST(ChooseGrid, AboutTwoEdgeLengthsACellAndCapped) {
  // 10 × 5 unit squares: edges 1, 1 and √2, so the mean edge is (2 + √2)/3 and the cell 2(2 + √2)/3 ≈ 2.276.
  const TriMesh mesh = testing::structured_grid(10, 5);
  const double cell = 2 * (2 + std::sqrt(2.0)) / 3;
  const GridSpec spec = choose_grid(mesh);
  EXPECT_EQ(spec.nx, static_cast<int>(std::ceil(10 / cell)) + 1);
  EXPECT_EQ(spec.ny, static_cast<int>(std::ceil(5 / cell)) + 1);
  EXPECT_NEAR(spec.origin.x() + (spec.nx - 1) * spec.spacing.x(), 10.0, 1e-12);
  const GridSpec capped = choose_grid(testing::structured_grid(400, 10), 64);
  EXPECT_EQ(capped.nx, 64);
}

TEST(FieldFaults, GridAndSampleFaultsNameTheirIndex) {
  DirectionGrid grid = two_by_two(Point2(1, 0), Point2(0, 0), Point2(NAN, 1), Point2(1, 1));
  FaultList faults;
  check_grid(grid, faults);
  const Status s = faults.to_status();
  ASSERT_EQ(s.faults().size(), 2u);
  EXPECT_EQ(s.faults()[0].kind, FaultKind::kZeroFieldVector);
  EXPECT_EQ(s.faults()[0].index, 1);
  EXPECT_EQ(s.faults()[1].kind, FaultKind::kNonFiniteFieldVector);
  EXPECT_EQ(s.faults()[1].index, 2);

  DirectionGrid short_grid = grid;
  short_grid.directions.pop_back();
  short_grid.spec.spacing = Point2(0, 1);
  FaultList grid_faults;
  check_grid(short_grid, grid_faults);
  ASSERT_EQ(grid_faults.total(), 2u);
  EXPECT_EQ(grid_faults.to_status().faults()[0].kind, FaultKind::kMalformedGrid);

  FieldSamples samples;
  samples.points = {Point2(0, 0), Point2(INFINITY, 0)};
  samples.directions = {Point2(0, 0), Point2(1, 0)};
  FaultList sample_faults;
  check_samples(samples, sample_faults);
  const Status ss = sample_faults.to_status();
  ASSERT_EQ(ss.faults().size(), 2u);
  EXPECT_EQ(ss.faults()[0].kind, FaultKind::kZeroFieldVector);
  EXPECT_EQ(ss.faults()[0].index, 0);
  EXPECT_EQ(ss.faults()[1].kind, FaultKind::kNonFiniteSamplePoint);
  EXPECT_EQ(ss.faults()[1].index, 1);
}

}  // namespace
}  // namespace quadify
