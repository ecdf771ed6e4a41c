// quadify: converts mesh files through a quadify-server, measures meshes, checks a server's health.
#include <CLI/CLI.hpp>

#include <cstdlib>
#include <string>

#include "batch.hpp"
#include "bench.hpp"
#include "commands.hpp"
#include "quadify/option_names.hpp"
#include "quadify/process_memory.hpp"

namespace {

// The options of a conversion, registered once for both `convert` and `convert-batch`.
void add_convert_settings(CLI::App& command, quadify::client::ConvertSettings& settings) {
  using namespace quadify::client;
  add_connection_options(command, settings.connection);
  command
      .add_option("--field", settings.field,
                  "uniform:DEG | direction:DX,DY,DZ (3D, projected onto the surface) | circular:CX,CY | radial:CX,CY | "
                  "samples:FILE.csv (x,y,dx,dy or x,y,z,dx,dy,dz) | point-data:NAME[:vector|:tensor] | "
                  "cell-data:NAME[…] (a data array of the input) | boundary")
      ->capture_default_str();
  command.add_option("--field-file", settings.field_file,
                     "take point-data:/cell-data: from FILE (an earlier result on the same mesh) instead of the input");
  command.add_option("--weight", settings.weight, "a of eq. 8: 0 shape only … 1 field only")
      ->check(CLI::Range(0.0, 1.0))
      ->capture_default_str();
  command
      .add_option(
          "--pairing", settings.pairing,
          "repair (greedy + alternating-path repair), greedy (the paper), optimal (most quads, then least score)")
      ->check(CLI::IsMember(quadify::option_name_list<quadify::PairingStrategy>()))
      ->capture_default_str();
  command
      .add_option("--repair-max-cost", settings.repair_max_cost,
                  "repair: skip an alternating path that raises the total score by more than C (default 2; inf: "
                  "as many quads as any pairing can form)")
      ->check(CLI::Validator(
          [](const std::string& text) {
            char* end = nullptr;
            const double c = std::strtod(text.c_str(), &end);
            return end != text.c_str() && *end == '\0' && c > 0 ? std::string() : "must be > 0 or inf, got " + text;
          },
          "C > 0 or inf"));
  command
      .add_option("--max-dihedral", settings.max_dihedral,
                  "surfaces: never pair two triangles whose normals differ by more than DEG degrees; their edge is "
                  "a feature edge, kept with tag 2147483647")
      ->check(CLI::Range(0.0, 180.0))
      ->capture_default_str();
  command.add_flag("--all-quad", settings.all_quad, "split into quads only (Figure 2)");
  command.add_option("--smooth", settings.smooth, "smoothing iterations (boundary nodes stay)")
      ->check(CLI::Range(0, 10000))
      ->capture_default_str();
  command
      .add_option("--smoothing", settings.smoothing,
                  "guarded (a move is kept only if no element inverts and the star's worst scaled Jacobian stays "
                  "at least 0.5, or as it was below that; after --retriangulate remesh, then a search of the quads "
                  "still far from square) or "
                  "laplacian (the paper's plain smoothing)")
      ->check(CLI::IsMember(quadify::option_name_list<quadify::SmoothingMethod>()))
      ->capture_default_str();
  command
      .add_option("--retriangulate", settings.retriangulate,
                  "before pairing: flip (flip interior edges toward field-aligned quads; every vertex stays) or remesh "
                  "(new interior vertices along the field; planar meshes); boundary, tagged edges and region borders "
                  "are kept")
      ->check(CLI::IsMember(quadify::option_name_list<quadify::Retriangulation>()))
      ->capture_default_str();
  command.add_option("--averaging", settings.averaging, "field averaging: cross (4-fold) or paper (plain vectors)")
      ->check(CLI::IsMember(quadify::option_name_list<quadify::Averaging>()))
      ->capture_default_str();
  command.add_option("--timeout", settings.timeout_seconds, "give up after SECONDS (default: no deadline)")
      ->check(CLI::PositiveNumber);
  command.add_flag("--binary", settings.binary,
                   "write binary .msh (4.1) or .vtk (legacy): faster to write and to read");
  command.add_flag("--all-faults", settings.all_faults,
                   "when the server rejects a mesh, list every one of its faults (default: the first few)");
}

}  // namespace

int main(int argc, char** argv) {
  quadify::proto::tune_process_memory(argv);
  using namespace quadify::client;
  CLI::App app{"quadify: planar triangle meshes to quad meshes along a direction field (Itoh & Shimada 2002)"};
  app.require_subcommand(1);
  app.footer(
      "Exit codes: 0 success, 1 other failure, 2 bad usage, 3 bad input (file or mesh faults), "
      "4 server unreachable, timed out or busy.");

  ConvertArgs convert;
  CLI::App* convert_cmd = app.add_subcommand("convert", "convert a triangle mesh file to a quad mesh file");
  convert_cmd->add_option("INPUT", convert.input, "triangle mesh: .msh, .vtk, .obj, .off, .stl, .node/.ele")
      ->required();
  convert_cmd->add_option("-o,--output", convert.output, "quad mesh to write: .msh, .vtk or .obj")->required();
  add_convert_settings(*convert_cmd, convert);
  convert_cmd->add_option("--metrics-json", convert.metrics_json, "write the metrics of OUTPUT as one JSON object");
  convert_cmd->add_option("--write-retriangulated", convert.retriangulated,
                          "with --retriangulate: write the triangulation that was converted (its triangles are the "
                          "sources of OUTPUT's elements)");
  convert_cmd->add_option("--svg", convert.svg, "draw OUTPUT: quads shaded by e_g, triangles, field, legend");
  convert_cmd
      ->add_option("--view", convert.view,
                   "the SVG's orthographic view of a surface: normal (along its mean normal; a planar mesh from +z), "
                   "x, y, z (from that axis) or iso (from 1,1,1); faces are drawn back to front")
      ->check(CLI::IsMember({"normal", "x", "y", "z", "iso"}))
      ->capture_default_str();

  BatchArgs batch;
  CLI::App* batch_cmd = app.add_subcommand(
      "convert-batch",
      "convert many files, N at a time over one connection; exit 3 if any file failed (the others are written)");
  batch_cmd->add_option("INPUT", batch.inputs, "triangle meshes: .msh, .vtk, .obj, .off, .stl, .node/.ele")->required();
  batch_cmd->add_option("-o,--output-dir", batch.output_dir, "folder for the quad meshes (made if missing)")
      ->required();
  batch_cmd->add_option("--jobs", batch.jobs, "conversions at once")->check(CLI::Range(1, 256))->capture_default_str();
  batch_cmd->add_option("--format", batch.format, "output format: OUTDIR/NAME.FORMAT for INPUT NAME.*")
      ->check(CLI::IsMember({"msh", "vtk", "obj"}))
      ->capture_default_str();
  batch_cmd->add_option("--report", batch.report,
                        "CSV, one row per INPUT in order: file,status,quads,triangles,e_g,e_d,milliseconds,error");
  add_convert_settings(*batch_cmd, batch);

  MetricsArgs metrics;
  CLI::App* metrics_cmd = app.add_subcommand("metrics", "the quality metrics of any mesh file (no server needed)");
  metrics_cmd->add_option("MESH", metrics.mesh, "mesh: .msh, .vtk, .obj, .off, .stl, .node/.ele")->required();
  metrics_cmd
      ->add_option(
          "--field", metrics.field,
          "the field e_d is measured against (SPEC as for convert). boundary: from MESH's own boundary "
          "sides (and a surface's feature edges), on MESH's triangles with each quad cut between its second and "
          "fourth corners; for convert's output without --all-quad that is the field convert measured with. "
          "point-data:NAME[:vector|:tensor] reads MESH's (or --field-file's) array; cell-data: a triangle mesh's")
      ->capture_default_str();
  metrics_cmd->add_option("--field-file", metrics.field_file,
                          "take point-data:/cell-data: from FILE (e.g. the conversion's input) instead of MESH");
  metrics_cmd
      ->add_option("--max-dihedral", metrics.max_dihedral,
                   "surfaces: the feature angle of the boundary field, in degrees (as for convert)")
      ->check(CLI::Range(0.0, 180.0))
      ->capture_default_str();
  metrics_cmd->add_option("--averaging", metrics.averaging, "cross or paper")
      ->check(CLI::IsMember(quadify::option_name_list<quadify::Averaging>()))
      ->capture_default_str();
  metrics_cmd->add_option("--metrics-json", metrics.metrics_json, "write the metrics as one JSON object");
  metrics_cmd->add_option("--elements-csv", metrics.elements_csv,
                          "write each element's e_g, e_d and scaled Jacobian with its centre, one CSV row per element "
                          "(quads, then triangles), to find the bad ones");

  HealthArgs health;
  CLI::App* health_cmd = app.add_subcommand("health", "exit 0 when the server reports SERVING");
  add_connection_options(*health_cmd, health.connection);
  health_cmd->add_option("--timeout", health.timeout_seconds, "give up after SECONDS")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();

  BenchArgs bench;
  CLI::App* bench_cmd = add_bench_command(app, bench);
  add_convert_settings(*bench_cmd, bench);

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e) == 0 ? kExitOk : kExitUsage;
  }
  if (*convert_cmd) return run_convert(convert);
  if (*batch_cmd) return run_convert_batch(batch);
  if (*metrics_cmd) return run_metrics(metrics);
  if (*bench_cmd) return run_bench(bench);
  return run_health(health);
}
