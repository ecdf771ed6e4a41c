#include "quadify/status.hpp"

#include <algorithm>

namespace quadify {

std::string_view fault_kind_name(FaultKind kind) {
  switch (kind) {
    case FaultKind::kEmptyMesh:
      return "empty_mesh";
    case FaultKind::kNonFiniteCoordinate:
      return "non_finite_coordinate";
    case FaultKind::kIndexOutOfRange:
      return "index_out_of_range";
    case FaultKind::kRepeatedVertex:
      return "repeated_vertex";
    case FaultKind::kZeroArea:
      return "zero_area";
    case FaultKind::kDuplicateTriangle:
      return "duplicate_triangle";
    case FaultKind::kNonManifoldEdge:
      return "non_manifold_edge";
    case FaultKind::kOverlappingTriangles:
      return "overlapping_triangles";
    case FaultKind::kBadWeight:
      return "bad_weight";
    case FaultKind::kNonFiniteFieldVector:
      return "non_finite_field_vector";
    case FaultKind::kZeroFieldVector:
      return "zero_field_vector";
    case FaultKind::kNonFiniteSamplePoint:
      return "non_finite_sample_point";
    case FaultKind::kMalformedGrid:
      return "malformed_grid";
    case FaultKind::kBadOption:
      return "bad_option";
    case FaultKind::kBadRegion:
      return "bad_region";
    case FaultKind::kBadConstrainedEdge:
      return "bad_constrained_edge";
    case FaultKind::kCoordinateRange:
      return "coordinate_range";
    case FaultKind::kNonOrientable:
      return "non_orientable";
    case FaultKind::kPlanarFieldOnSurface:
      return "planar_field_on_surface";
  }
  return "unknown";
}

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
