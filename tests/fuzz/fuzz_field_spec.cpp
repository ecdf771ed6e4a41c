// libFuzzer target: the `--field SPEC` parser and, for the analytic fields it accepts, the grid the client builds
// for them. The input's first line is the SPEC; each further line "X Y" is a point the field must be right at
// (at most 64; without any, the corners and centre of a 4 x 3 rectangle).
#include <charconv>
#include <cmath>
#include <vector>

#include "field_spec.hpp"
#include "fuzz_support.hpp"

namespace {

std::vector<quadify::Point2> check_points(std::string_view text) {
  std::vector<quadify::Point2> points;
  while (!text.empty() && points.size() < 64) {
    const size_t end = text.find('\n');
    std::string_view line = text.substr(0, end);
    text = end == std::string_view::npos ? std::string_view() : text.substr(end + 1);
    double x = 0, y = 0;
    const auto [after_x, ec_x] = std::from_chars(line.data(), line.data() + line.size(), x);
    if (ec_x != std::errc() || after_x == line.data() + line.size()) continue;
    const auto [after_y, ec_y] = std::from_chars(after_x + 1, line.data() + line.size(), y);
    if (ec_y == std::errc()) points.emplace_back(x, y);
  }
  if (points.empty()) points = {{0, 0}, {4, 0}, {4, 3}, {0, 3}, {2, 1.5}};
  return points;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using quadify::fuzz::require;
  using namespace quadify::client;
  const std::string_view input = quadify::fuzz::as_text(data, size);
  const size_t newline = input.find('\n');
  std::string error;
  const auto spec = parse_field_spec(input.substr(0, newline), error);
  if (!spec) {
    require(!error.empty(), "a SPEC refused without a reason");
    return 0;
  }
  if (spec->kind != FieldKind::kUniform && spec->kind != FieldKind::kCircular && spec->kind != FieldKind::kRadial) {
    return 0;
  }
  const auto points = check_points(newline == std::string_view::npos ? std::string_view() : input.substr(newline + 1));
  for (const auto averaging : {quadify::Averaging::kCross, quadify::Averaging::kPaper}) {
    // 64 points per axis at most (the CLI allows 1024) keeps one run fast; the refinement is the same.
    const AnalyticGrid grid = analytic_grid(*spec, points, averaging, 0.5, 64);
    const auto& s = grid.grid.spec;
    require(s.nx >= 2 && s.ny >= 2, "a grid with fewer than 2 points on an axis");
    require(grid.grid.directions.size() == static_cast<size_t>(s.nx) * static_cast<size_t>(s.ny),
            "grid directions do not match its size");
    require(grid.warning || grid.max_error_degrees <= 0.5, "an analytic grid off by more than the tolerance");
  }
  return 0;
}
