// The Convert call's messages <-> core types, both ways: the client writes requests and reads responses with it,
// the server reads requests and writes responses. The only place that knows both type systems (enums: enums.hpp,
// faults: faults.hpp).
#pragma once

#include "quadify/pipeline.hpp"
#include "quadify/status.hpp"
#include "quadify/v1/quadify.pb.h"

namespace quadify::wire {

// A request in core terms, plus what is needed to answer in the request's own terms.
struct CoreRequest {
  TriMesh mesh;
  ConvertOptions options;
  int dimension = 2;   // of the request's coordinates: 2 or 3
  bool planar = true;  // every vertex at one z, plane_z (a 2D request: z = 0)
  double plane_z = 0;
};

// ---- Requests

// The request for a mesh and options: 2D coordinates when every z is 0 (a planar mesh off z = 0 goes as 3D, so that
// its z comes back exactly), else 3D.
v1::ConvertRequest to_proto(const TriMesh& mesh, const ConvertOptions& options);

// Reads the request into `out` (replaced; what the request leaves unset keeps the core's default). Faults of its
// shape (lengths, dimension, unknown enum values) go to `faults`; the mesh's and options' contents are left to the
// core's validation.
void from_proto(const v1::ConvertRequest& request, CoreRequest& out, v1::FaultReport& faults);

// ---- Responses

// Fills the response from a successful conversion of `request` (its dimension; a planar 3D request's z exactly).
void to_proto(const ConvertResult& result, const CoreRequest& request, v1::ConvertResponse& response);

// The response's mesh, metrics, warnings and stage timings into `out` (replaced; status OK). kInvalidArgument naming
// the array when the response is inconsistent (lengths that do not fit, an index out of range). Timings of stages
// this build does not know are dropped.
Status from_proto(const v1::ConvertResponse& response, ConvertResult& out);

void to_proto(const Metrics& metrics, v1::Metrics& out);
Metrics from_proto(const v1::Metrics& metrics);

}  // namespace quadify::wire
