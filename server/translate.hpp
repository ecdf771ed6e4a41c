// The proto ↔ core translation of a Convert call: the only place that knows both type systems.
#pragma once

#include "quadify/pipeline.hpp"
#include "quadify/status.hpp"
#include "quadify/v1/quadify.pb.h"

namespace quadify::server {

// A request in core terms, plus what is needed to answer in the request's own terms.
struct CoreRequest {
  TriMesh mesh;
  ConvertOptions options;
  int dimension = 2;   // of the request's coordinates: 2 or 3
  bool planar = true;  // every vertex at one z, plane_z (a 2D request: z = 0)
  double plane_z = 0;
};

// Reads the request; faults of its shape (lengths, dimension, unknown enum values) go to
// `faults`. The mesh's and options' contents are left to the core's validation.
void from_proto(const v1::ConvertRequest& request, CoreRequest& out, v1::FaultReport& faults);

// Fills the response from a successful conversion.
void to_proto(const ConvertResult& result, const CoreRequest& request, v1::ConvertResponse& response);

// The core's faults in proto terms.
v1::FaultKind to_proto(FaultKind kind);
v1::FaultReport to_proto(const Status& status);

}  // namespace quadify::server
