// Requests and replies as the server tests build and read them.
#pragma once

#include <grpcpp/support/status.h>

#include "quadify/mesh.hpp"
#include "quadify/v1/quadify.pb.h"

namespace quadify::server {

inline v1::ConvertRequest request_for(const TriMesh& mesh) {
  v1::ConvertRequest request;
  v1::Mesh& m = *request.mutable_mesh();
  for (const Point3& p : mesh.vertices) {
    m.add_coordinates(p.x());
    m.add_coordinates(p.y());
  }
  for (const auto& t : mesh.triangles) {
    for (const Index v : t) m.add_triangles(v);
  }
  return request;
}

// The FaultReport in an INVALID_ARGUMENT status's details (empty if there is none).
inline v1::FaultReport faults_of(const grpc::Status& status) {
  v1::RpcStatus details;
  v1::FaultReport report;
  if (details.ParseFromString(status.error_details()) && details.details_size() == 1) {
    report.ParseFromString(details.details(0).value());
  }
  return report;
}

}  // namespace quadify::server
