// Errors the core reports: a code, a message, and for invalid input every fault found (capped).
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
  kOverlappingTriangles,  // index: triangle that folds over its neighbour across a shared edge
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
  static constexpr size_t kMaxFaults = 100;

  Status() = default;
  Status(StatusCode code, std::string message) : code_(code), message_(std::move(message)) {}

  static Status ok() { return {}; }
  static Status cancelled(std::string why) { return {StatusCode::kCancelled, std::move(why)}; }
  // An invalid-argument status listing faults; `total` counts all found, `faults` keeps at most kMaxFaults.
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

// Collects faults up to Status::kMaxFaults while counting all of them.
class FaultList {
 public:
  void add(FaultKind kind, int64_t index, std::string message);
  void append(const FaultList& other);  // other's faults after these, still capped, all counted
  bool empty() const { return total_ == 0; }
  size_t total() const { return total_; }
  Status to_status() const;

 private:
  std::vector<Fault> faults_;
  size_t total_ = 0;
};

}  // namespace quadify
