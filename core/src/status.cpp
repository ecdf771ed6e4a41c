#include "quadify/status.hpp"

#include <algorithm>
#include <array>

#include "quadify/option_names.hpp"

namespace quadify {
namespace {

constexpr std::array<OptionName<FaultKind>, 19> kFaultKinds{{
    {"empty_mesh", FaultKind::kEmptyMesh},
    {"non_finite_coordinate", FaultKind::kNonFiniteCoordinate},
    {"index_out_of_range", FaultKind::kIndexOutOfRange},
    {"repeated_vertex", FaultKind::kRepeatedVertex},
    {"zero_area", FaultKind::kZeroArea},
    {"duplicate_triangle", FaultKind::kDuplicateTriangle},
    {"non_manifold_edge", FaultKind::kNonManifoldEdge},
    {"overlapping_triangles", FaultKind::kOverlappingTriangles},
    {"bad_weight", FaultKind::kBadWeight},
    {"non_finite_field_vector", FaultKind::kNonFiniteFieldVector},
    {"zero_field_vector", FaultKind::kZeroFieldVector},
    {"non_finite_sample_point", FaultKind::kNonFiniteSamplePoint},
    {"malformed_grid", FaultKind::kMalformedGrid},
    {"bad_option", FaultKind::kBadOption},
    {"bad_region", FaultKind::kBadRegion},
    {"bad_constrained_edge", FaultKind::kBadConstrainedEdge},
    {"coordinate_range", FaultKind::kCoordinateRange},
    {"non_orientable", FaultKind::kNonOrientable},
    {"planar_field_on_surface", FaultKind::kPlanarFieldOnSurface},
}};

}  // namespace

template <>
std::span<const OptionName<FaultKind>> option_names() {
  return kFaultKinds;
}
template <>
std::string_view option_title<FaultKind>() {
  return "fault kind";
}

std::string_view fault_kind_name(FaultKind kind) { return option_name(kind); }

Status Status::invalid(std::vector<Fault> faults, size_t total) {
  Status status(StatusCode::kInvalidArgument, "");
  total = std::max(total, faults.size());
  status.message_ = std::to_string(total) + (total == 1 ? " fault" : " faults") + " in the input";
  if (!faults.empty()) status.message_ += "; first: " + faults.front().message;
  status.faults_ = std::move(faults);
  status.fault_count_ = total;
  return status;
}

void FaultList::add(FaultKind kind, int64_t index, std::string message) {
  faults_.push_back({kind, index, std::move(message)});
}

void FaultList::append(const FaultList& other) {
  faults_.insert(faults_.end(), other.faults_.begin(), other.faults_.end());
}

Status FaultList::to_status() const { return empty() ? Status::ok() : Status::invalid(faults_, faults_.size()); }

}  // namespace quadify
