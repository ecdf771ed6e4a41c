// `quadify convert-batch`: many files converted N at a time over one channel, a report row for each.
#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include "commands.hpp"
#include "conversion.hpp"

namespace quadify::client {

struct BatchArgs : ConvertSettings {
  std::vector<std::string> inputs;
  std::string output_dir;
  int jobs = 4;
  std::string format = "msh";  // msh, vtk or obj
  std::string report;          // CSV path; empty: none
};

// One input's outcome, as its report row says it.
struct BatchRow {
  std::string file;
  std::string status = "ok";  // ok, bad_input, unreachable, usage or failed (the exit code convert would give)
  size_t quads = 0, triangles = 0;
  double e_g = 0, e_d = 0;
  double milliseconds = 0;  // read, field, call, decode and write, as this client saw them
  std::string error;        // one line; empty when ok
};

// "file,status,quads,triangles,e_g,e_d,milliseconds,error" and one line per row; metrics blank for failed rows.
std::string report_csv(const std::vector<BatchRow>& rows);

// OUTDIR/STEM.FORMAT for every input, in order; kExitUsage naming both inputs when two would write the same file.
Outcome output_paths(const std::vector<std::string>& inputs, const std::filesystem::path& output_dir,
                     const std::string& format, std::vector<std::filesystem::path>& paths);

// Converts every input (each failure reported and passed over); exit 0, 3 if any input failed, 2 on bad usage.
int run_convert_batch(const BatchArgs& args);

}  // namespace quadify::client
