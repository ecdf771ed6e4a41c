// The client's subcommands, each returning the process's exit code.
#pragma once

#include <optional>
#include <string>

#include "channel.hpp"
#include "quadify/option_names.hpp"

namespace quadify::client {

enum ExitCode : int {
  kExitOk = 0,
  kExitFailure = 1,      // anything else: the server failed internally, the output could not be written
  kExitUsage = 2,        // bad command line, field SPEC, or an option the server does not implement
  kExitBadInput = 3,     // unreadable mesh or samples file, or the server rejected the mesh (faults printed)
  kExitUnreachable = 4,  // no server at the address, the call timed out, or the server was busy (retry later)
};

// What a conversion is asked for and where it is sent: the options `convert` and `convert-batch` share.
struct ConvertSettings {
  ConnectionOptions connection;
  std::string field = "boundary";
  std::string field_file;  // --field-file: the data array of point-data:/cell-data: comes from this file
  double weight = 0.5;
  std::string pairing = std::string(option_name(kDefaultPairing));
  double repair_max_cost = 0;  // 0: the core's default
  double max_dihedral = 30;    // degrees: surfaces' feature edges
  bool all_quad = false;
  int smooth = 0;
  std::string smoothing = "guarded";
  std::string averaging = "cross";
  std::string retriangulate = "none";  // none, flip or remesh (issue 13)
  double timeout_seconds = 0;          // 0: no deadline
  bool all_faults = false;             // ask for the server's full fault report, not the first faults only
  bool binary = false;                 // write binary .msh / .vtk
};

struct ConvertArgs : ConvertSettings {
  std::string input, output;
  std::string metrics_json, svg;
  std::string retriangulated;   // --write-retriangulated: the triangulation that was converted (with --retriangulate)
  std::string view = "normal";  // the SVG's view: normal, x, y, z or iso
};
int run_convert(const ConvertArgs& args);

struct MetricsArgs {
  std::string mesh;
  std::string field = "boundary";
  std::string field_file;    // as ConvertSettings::field_file: point-data:/cell-data: from this file
  double max_dihedral = 30;  // degrees: a surface's feature edges, for its boundary field
  std::string averaging = "cross";
  std::string metrics_json;
  std::string elements_csv;  // each element's figures (report.hpp's write_elements_csv)
};
int run_metrics(const MetricsArgs& args);

struct HealthArgs {
  ConnectionOptions connection;
  double timeout_seconds = 5;
};
int run_health(const HealthArgs& args);

}  // namespace quadify::client
