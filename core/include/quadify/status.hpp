// Errors the core reports: a code, a message, and for invalid input every fault found.
#pragma once

#include <cstdint>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

namespace quadify {

enum class StatusCode { kOk, kInvalidArgument, kCancelled, kResourceExhausted, kUnimplemented, kInternal };

// What is wrong with an input, and where. `index` is the element, vertex or sample at fault (-1: none).
enum class FaultKind {
  kEmptyMesh,
  kNonFiniteCoordinate,   // index: vertex
  kIndexOutOfRange,       // index: triangle
  kRepeatedVertex,        // index: triangle
  kZeroArea,              // index: triangle
  kDuplicateTriangle,     // index: the later of the two triangles
  kNonManifoldEdge,       // index: the first triangle on the edge (the message names the edge)
  kOverlappingTriangles,  // index: triangle that folds over its neighbour across a shared edge, or overlaps others
  kBadWeight,             // index: -1
  kNonFiniteFieldVector,  // index: sample or grid point
  kZeroFieldVector,       // index: sample or grid point
  kNonFiniteSamplePoint,  // index: sample
  kMalformedGrid,         // index: -1 (message says which part)
  kBadOption,             // index: -1 (message names the option)
  kBadRegion,             // index: triangle (region list length or value)
  kBadConstrainedEdge,    // index: constrained edge
  kCoordinateRange,       // index: triangle whose edges are too long or too short for double precision
  kNonOrientable,         // index: triangle where the orientation walk of its surface closes inconsistently
  kPlanarFieldOnSurface,  // index: -1; a field source that exists only in the plane, given a surface mesh
};

std::string_view fault_kind_name(FaultKind kind);

struct Fault {
  FaultKind kind;
  int64_t index = -1;
  std::string message;
};

class Status {
 public:
  Status() = default;
  Status(StatusCode code, std::string message) : code_(code), message_(std::move(message)) {}

  static Status ok() { return {}; }
  static Status cancelled(std::string why) { return {StatusCode::kCancelled, std::move(why)}; }
  // An invalid-argument status listing faults; `total` counts all found (at least faults.size(): more when the list
  // was cut short, as in the gRPC trailers).
  static Status invalid(std::vector<Fault> faults, size_t total);

  bool is_ok() const { return code_ == StatusCode::kOk; }
  StatusCode code() const { return code_; }
  const std::string& message() const { return message_; }
  const std::vector<Fault>& faults() const { return faults_; }
  size_t fault_count() const { return fault_count_; }

 private:
  StatusCode code_ = StatusCode::kOk;
  std::string message_;
  std::vector<Fault> faults_;
  size_t fault_count_ = 0;
};

// Collects every fault found. The checks add at most one fault per element (vertex, triangle, edge, sample) and
// per kind, so the list is bounded by the input's size; whoever shows it chooses how many to show.
class FaultList {
 public:
  void add(FaultKind kind, int64_t index, std::string message);
  void append(const FaultList& other);  // other's faults after these
  bool empty() const { return faults_.empty(); }
  size_t total() const { return faults_.size(); }
  Status to_status() const;

 private:
  std::vector<Fault> faults_;
};

}  // namespace quadify
