// quadify: converts mesh files through a quadify-server, measures meshes, checks a server's health.
#include <CLI/CLI.hpp>

#include <cstdlib>
#include <string>

#include "commands.hpp"
#include "quadify/process_memory.hpp"

int main(int argc, char** argv) {
  quadify::proto::tune_process_memory(argv);
  using namespace quadify::client;
  CLI::App app{"quadify: planar triangle meshes to quad meshes along a direction field (Itoh & Shimada 2002)"};
  app.require_subcommand(1);
  app.footer(
      "Exit codes: 0 success, 1 other failure, 2 bad usage, 3 bad input (file or mesh faults), "
      "4 server unreachable or timed out.");

  ConvertArgs convert;
  CLI::App* convert_cmd = app.add_subcommand("convert", "convert a triangle mesh file to a quad mesh file");
  convert_cmd->add_option("INPUT", convert.input, "triangle mesh: .msh, .vtk, .obj, .off, .node/.ele")->required();
  convert_cmd->add_option("-o,--output", convert.output, "quad mesh to write: .msh, .vtk or .obj")->required();
  add_connection_options(*convert_cmd, convert.connection);
  convert_cmd
      ->add_option("--field", convert.field,
                   "uniform:DEG | circular:CX,CY | radial:CX,CY | samples:FILE.csv (x,y,dx,dy) | boundary")
      ->capture_default_str();
  convert_cmd->add_option("--weight", convert.weight, "a of eq. 8: 0 shape only … 1 field only")
      ->check(CLI::Range(0.0, 1.0))
      ->capture_default_str();
  convert_cmd
      ->add_option(
          "--pairing", convert.pairing,
          "greedy (the paper), repair (greedy + alternating-path repair), optimal (most quads, then least score)")
      ->check(CLI::IsMember({"greedy", "repair", "optimal"}))
      ->capture_default_str();
  convert_cmd
      ->add_option("--repair-max-cost", convert.repair_max_cost,
                   "repair: skip an alternating path that raises the total score by more than C (default 2; inf: "
                   "as many quads as any pairing can form)")
      ->check(CLI::Validator(
          [](const std::string& text) {
            char* end = nullptr;
            const double c = std::strtod(text.c_str(), &end);
            return end != text.c_str() && *end == '\0' && c > 0 ? std::string() : "must be > 0 or inf, got " + text;
          },
          "C > 0 or inf"));
  convert_cmd->add_flag("--all-quad", convert.all_quad, "split into quads only (Figure 2)");
  convert_cmd->add_option("--smooth", convert.smooth, "smoothing iterations (boundary nodes stay)")
      ->check(CLI::Range(0, 10000))
      ->capture_default_str();
  convert_cmd
      ->add_option("--smoothing", convert.smoothing,
                   "guarded (a move is kept only if no element inverts and the star's worst quality holds) or "
                   "laplacian (the paper's plain smoothing)")
      ->check(CLI::IsMember({"guarded", "laplacian"}))
      ->capture_default_str();
  convert_cmd->add_option("--averaging", convert.averaging, "field averaging: cross (4-fold) or paper (plain vectors)")
      ->check(CLI::IsMember({"cross", "paper"}))
      ->capture_default_str();
  convert_cmd->add_option("--metrics-json", convert.metrics_json, "write the metrics of OUTPUT as one JSON object");
  convert_cmd->add_option("--svg", convert.svg, "draw OUTPUT: quads shaded by e_g, triangles, field, legend");
  convert_cmd->add_flag("--all-faults", convert.all_faults,
                        "when the server rejects the mesh, list up to 100 of its faults (default: the first few)");
  convert_cmd->add_option("--timeout", convert.timeout_seconds, "give up after SECONDS (default: no deadline)")
      ->check(CLI::PositiveNumber);

  MetricsArgs metrics;
  CLI::App* metrics_cmd = app.add_subcommand("metrics", "the quality metrics of any mesh file (no server needed)");
  metrics_cmd->add_option("MESH", metrics.mesh, "mesh: .msh, .vtk, .obj, .off, .node/.ele")->required();
  metrics_cmd
      ->add_option(
          "--field", metrics.field,
          "the field e_d is measured against (SPEC as for convert). boundary: from MESH's own boundary "
          "sides, on a grid sized from MESH's triangles with each quad cut between its second and fourth corners; for "
          "convert's output without --all-quad that is the field convert measured with")
      ->capture_default_str();
  metrics_cmd->add_option("--averaging", metrics.averaging, "cross or paper")
      ->check(CLI::IsMember({"cross", "paper"}))
      ->capture_default_str();
  metrics_cmd->add_option("--metrics-json", metrics.metrics_json, "write the metrics as one JSON object");

  HealthArgs health;
  CLI::App* health_cmd = app.add_subcommand("health", "exit 0 when the server reports SERVING");
  add_connection_options(*health_cmd, health.connection);
  health_cmd->add_option("--timeout", health.timeout_seconds, "give up after SECONDS")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e) == 0 ? kExitOk : kExitUsage;
  }
  if (*convert_cmd) return run_convert(convert);
  if (*metrics_cmd) return run_metrics(metrics);
  return run_health(health);
}
