#include "report.hpp"

#include <charconv>
#include <cmath>
#include <cstdio>
#include <fstream>

namespace quadify::client {

Report report_of(const ConvertResult& result) {
  Report report;
  report.metrics = result.metrics;
  for (size_t s = 0; s < kStageCount; ++s)
    report.timings_ms.emplace_back(std::string(stage_name(static_cast<Stage>(s))), result.stage_ms[s]);
  report.total_ms = result.total_ms;
  report.warnings = result.warnings;
  report.retriangulation = result.retriangulation;
  return report;
}

nlohmann::json to_json(const Report& report) {
  const Metrics& m = report.metrics;
  nlohmann::json timings = nlohmann::json::object();
  for (const auto& [stage, ms] : report.timings_ms) timings[stage] = ms;
  timings["total"] = report.total_ms;
  nlohmann::json json = {
      {"quads", m.quads},
      {"triangles", m.triangles},
      {"vertices", m.vertices},
      {"e_g", m.mean_e_g},
      {"e_d", m.mean_e_d},
      {"e_t", m.e_t},
      {"e_t_interior", m.e_t_interior},
      {"max_e_g", m.max_e_g},
      {"min_scaled_jacobian", m.min_scaled_jacobian},
      {"inverted_elements", m.inverted_elements},
      {"unmeasured_elements", m.unmeasured_elements},
      {"max_warp_deg", m.max_warp_deg},
      {"max_aspect_ratio", m.max_aspect_ratio},
      {"timings_ms", timings},
      {"warnings", report.warnings},
  };
  if (!report.retriangulate.empty()) {
    json["retriangulate"] = {{"method", report.retriangulate},
                             {"edges_flipped", report.retriangulation.edges_flipped},
                             {"vertices_added", report.retriangulation.vertices_added}};
  }
  if (!report.client_ms.empty()) {
    nlohmann::json client = nlohmann::json::object();
    for (const auto& [stage, ms] : report.client_ms) client[stage] = ms;
    json["client_ms"] = client;
  }
  return json;
}

std::string summary_line(const Report& report) {
  const Metrics& m = report.metrics;
  char line[512];
  std::snprintf(line, sizeof line,
                "quads %zu, triangles %zu, vertices %zu | e_g %.4f (max %.4f), e_d %.4f, e_t %.4f | "
                "min scaled Jacobian %.4f, inverted %zu | %.1f ms",
                m.quads, m.triangles, m.vertices, m.mean_e_g, m.max_e_g, m.mean_e_d, m.e_t, m.min_scaled_jacobian,
                m.inverted_elements, report.total_ms);
  std::string text = line;
  if (!report.retriangulate.empty()) {
    text += " | " + report.retriangulate + ": " + std::to_string(report.retriangulation.edges_flipped) +
            " edges flipped, " + std::to_string(report.retriangulation.vertices_added) + " vertices placed";
  }
  return text;
}

std::string write_elements_csv(const std::filesystem::path& path, const QuadMesh& mesh,
                               std::span<const ElementFigures> elements) {
  std::ofstream out(path);
  if (!out) return path.string() + ": cannot open for writing";
  char buffer[32];
  auto field = [&](double x) {
    out << ',';
    if (std::isnan(x)) return;
    out.write(buffer, std::to_chars(buffer, buffer + sizeof buffer, x).ptr - buffer);
  };
  auto row = [&](const char* type, size_t index, auto corners, const ElementFigures& figures) {
    Point3 centre = Point3::Zero();
    for (Index v : corners) centre += mesh.vertices[v];
    centre /= static_cast<double>(corners.size());
    out << type << ',' << index;
    for (double x : {centre.x(), centre.y(), centre.z(), figures.e_g, figures.e_d, figures.scaled_jacobian}) field(x);
    out << '\n';
  };
  out << "type,index,x,y,z,e_g,e_d,scaled_jacobian\n";
  for (size_t q = 0; q < mesh.quads.size(); ++q) row("quad", q, mesh.quads[q], elements[q]);
  for (size_t t = 0; t < mesh.triangles.size(); ++t)
    row("triangle", t, mesh.triangles[t], elements[mesh.quads.size() + t]);
  out.close();
  if (!out) return path.string() + ": write failed";
  return {};
}

std::string write_json(const std::filesystem::path& path, const nlohmann::json& json) {
  std::ofstream out(path);
  if (!out) return path.string() + ": cannot open for writing";
  out << json.dump(2) << '\n';
  out.close();
  if (!out) return path.string() + ": write failed";
  return {};
}

}  // namespace quadify::client
