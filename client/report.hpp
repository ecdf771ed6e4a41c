// What the client reports about a mesh: the metrics as one JSON object and as one readable line.
#pragma once

#include <filesystem>
#include <span>
#include <string>
#include <utility>
#include <vector>

#include <nlohmann/json.hpp>

#include "quadify/metrics.hpp"
#include "quadify/pipeline.hpp"

namespace quadify::client {

struct Report {
  Metrics metrics;
  std::vector<std::pair<std::string, double>> timings_ms;  // per stage, in order; "total" is added last
  double total_ms = 0;
  std::vector<std::string> warnings;
  // With a retriangulation (issue 13): its name and counts; empty name: none.
  std::string retriangulate;
  RetriangulationStats retriangulation;
  // convert only: the client's own stages (read, field, request, connect, rpc, response, write), in order. "rpc" is the
  // call's wall time, so rpc − total is what the wire and both ends' encoding and decoding cost.
  std::vector<std::pair<std::string, double>> client_ms;
};

// A conversion's metrics, warnings and timings (every stage, in pipeline order).
Report report_of(const ConvertResult& result);

// Keys: quads, triangles, vertices, e_g, e_d, e_t, e_t_interior, max_e_g, min_scaled_jacobian,
// inverted_elements, unmeasured_elements, timings_ms {stage…, total}, warnings, retriangulate {method, edges_flipped,
// vertices_added} (with one), and for convert client_ms {read, field,
// request, connect, rpc, response, write}.
nlohmann::json to_json(const Report& report);
// "quads 980, triangles 12, vertices 1010 | e_g 0.142 (max 0.611) e_d 0.083 e_t 0.051 | min scaled Jacobian 0.43 | 12.3
// ms"
std::string summary_line(const Report& report);
// One row per element of `mesh` with compute_metrics' `elements` (quads, then triangles): "type,index,x,y,z,e_g,e_d,
// scaled_jacobian", index counting the elements of its type in the mesh's order from 0, (x, y, z) the mean of its
// corners, a figure that was not measured (a triangle's e_g and e_d) empty; numbers in their shortest exact form.
// Empty on success, else the error.
std::string write_elements_csv(const std::filesystem::path& path, const QuadMesh& mesh,
                               std::span<const ElementFigures> elements);
// Empty on success, else the error.
std::string write_json(const std::filesystem::path& path, const nlohmann::json& json);

}  // namespace quadify::client
