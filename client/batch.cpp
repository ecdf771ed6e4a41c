#include "batch.hpp"

#include <unistd.h>

#include <atomic>
#include <chrono>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <map>
#include <mutex>
#include <thread>

#include "rpc.hpp"

namespace quadify::client {
namespace {

std::string status_name(int exit_code) {
  switch (exit_code) {
    case kExitOk:
      return "ok";
    case kExitBadInput:
      return "bad_input";
    case kExitUnreachable:
      return "unreachable";
    case kExitUsage:
      return "usage";
    default:
      return "failed";
  }
}

// A message on one line: a fault list's lines joined with "; ".
std::string one_line(const std::string& text) {
  std::string line;
  for (size_t i = 0; i < text.size(); ++i) {
    if (text[i] != '\n') {
      line += text[i];
      continue;
    }
    line += "; ";
    while (i + 1 < text.size() && text[i + 1] == ' ') ++i;
  }
  return line;
}

std::string csv_field(const std::string& text) {
  if (text.find_first_of(",\"\n\r") == std::string::npos) return text;
  std::string quoted = "\"";
  for (const char c : text) quoted += c == '"' ? std::string("\"\"") : std::string(1, c);
  return quoted + "\"";
}

std::string number(double value, const char* format) {
  char text[64];
  std::snprintf(text, sizeof text, format, value);
  return text;
}

// One input through the same steps as `quadify convert`, on a shared stub.
BatchRow convert_one(const std::string& input, const std::filesystem::path& output, const FieldSpec& spec,
                     const ConvertSettings& settings, const Connection& connection,
                     v1::MeshConverter::StubInterface& stub, std::vector<std::string>& warnings) {
  const auto start = std::chrono::steady_clock::now();
  BatchRow row;
  row.file = input;
  const Outcome outcome = [&]() -> Outcome {
    TriMesh mesh;
    std::vector<std::string> notes;
    std::vector<io::DataArray> arrays;
    const Outcome read = read_input(input, mesh, notes, &arrays);
    for (const std::string& note : notes) warnings.push_back("note: " + note);
    if (!read.ok()) return read;
    ConvertOptions options;
    if (Outcome made = make_options(settings, spec, mesh, options, warnings, arrays); !made.ok()) return made;
    v1::ConvertResponse response;
    v1::ConvertRequest request = wire::to_proto(mesh, options);
    request.set_faults_in_response(settings.all_faults);
    if (Outcome called = call_convert(connection, stub, request, settings, response); !called.ok()) {
      return called;
    }
    QuadMesh result;
    Report report;
    if (Outcome decoded = decode_response(response, result, report); !decoded.ok()) return decoded;
    warnings.insert(warnings.end(), report.warnings.begin(), report.warnings.end());
    if (Outcome written = write_output(output, result, settings.binary); !written.ok()) return written;
    row.quads = report.metrics.quads;
    row.triangles = report.metrics.triangles;
    row.e_g = report.metrics.mean_e_g;
    row.e_d = report.metrics.mean_e_d;
    return {};
  }();
  row.status = status_name(outcome.exit_code);
  row.error = one_line(outcome.message);
  row.milliseconds = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
  return row;
}

// What the user sees while the batch runs: on a terminal a bar on stderr redrawn as files finish, with failures and
// warnings printed above it; otherwise a line per file (converted files on stdout, failures on stderr).
class Progress {
 public:
  Progress(size_t total, bool terminal) : total_(total), terminal_(terminal) {
    if (terminal_) draw();
  }

  void finished(const BatchRow& row, const std::filesystem::path& output, const std::vector<std::string>& warnings) {
    std::lock_guard lock(mutex_);
    ++done_;
    if (row.status != "ok") ++failed_;
    if (terminal_) std::cerr << "\r\033[K";
    for (const std::string& warning : warnings)
      std::cerr << "quadify: warning: " << row.file << ": " << warning << "\n";
    if (row.status != "ok") {
      // A reader's error already starts with the file's name; the server's does not.
      const bool named = row.error.rfind(row.file, 0) == 0;
      std::cerr << "quadify: " << (named ? "" : row.file + ": ") << row.error << "\n";
    } else if (!terminal_) {
      std::cout << "ok " << row.file << " -> " << output.string() << ": quads " << row.quads << ", triangles "
                << row.triangles << ", " << number(row.milliseconds, "%.0f") << " ms" << std::endl;
    }
    if (terminal_) draw();
  }

  void close() {
    if (terminal_) std::cerr << "\n";
  }

 private:
  void draw() {
    constexpr size_t kWidth = 30;
    const size_t filled = total_ == 0 ? kWidth : kWidth * done_ / total_;
    std::cerr << "[" << std::string(filled, '#') << std::string(kWidth - filled, '.') << "] " << done_ << "/" << total_
              << " files";
    if (failed_ > 0) std::cerr << ", " << failed_ << " failed";
    std::cerr << std::flush;
  }

  std::mutex mutex_;
  const size_t total_;
  const bool terminal_;
  size_t done_ = 0, failed_ = 0;
};

}  // namespace

std::string report_csv(const std::vector<BatchRow>& rows) {
  std::string csv = "file,status,quads,triangles,e_g,e_d,milliseconds,error\n";
  for (const BatchRow& row : rows) {
    const bool ok = row.status == "ok";
    for (const std::string& field :
         {csv_field(row.file), row.status, ok ? std::to_string(row.quads) : "", ok ? std::to_string(row.triangles) : "",
          ok ? number(row.e_g, "%.6g") : "", ok ? number(row.e_d, "%.6g") : "", number(row.milliseconds, "%.1f")}) {
      csv += field;
      csv += ',';
    }
    csv += csv_field(row.error);
    csv += '\n';
  }
  return csv;
}

Outcome output_paths(const std::vector<std::string>& inputs, const std::filesystem::path& output_dir,
                     const std::string& format, std::vector<std::filesystem::path>& paths) {
  paths.clear();
  std::map<std::filesystem::path, std::string> writer;  // output -> the input that writes it
  for (const std::string& input : inputs) {
    std::filesystem::path output = output_dir / std::filesystem::path(input).stem();
    output += "." + format;
    const auto [it, inserted] = writer.emplace(output.lexically_normal(), input);
    if (!inserted) {
      return {kExitUsage, input + " and " + it->second + " would both be written to " + output.string()};
    }
    paths.push_back(std::move(output));
  }
  return {};
}

int run_convert_batch(const BatchArgs& args) {
  auto complain = [](const Outcome& outcome) {
    std::cerr << "quadify: " << outcome.message << "\n";
    return outcome.exit_code;
  };
  FieldSpec spec;
  if (Outcome parsed = parse_field(args.field, spec); !parsed.ok()) return complain(parsed);
  if (args.binary && args.format == "obj") return complain({kExitUsage, "--binary writes msh or vtk; obj has none"});
  std::vector<std::filesystem::path> outputs;
  if (Outcome named = output_paths(args.inputs, args.output_dir, args.format, outputs); !named.ok()) {
    return complain(named);
  }
  std::error_code error;
  std::filesystem::create_directories(args.output_dir, error);
  if (error) return complain({kExitFailure, "-o " + args.output_dir + ": cannot make the folder: " + error.message()});
  std::ofstream report;
  if (!args.report.empty()) {  // opened now, so that a bad path stops the batch before it starts
    report.open(args.report, std::ios::binary);
    if (!report) return complain({kExitFailure, "--report " + args.report + ": cannot write the file"});
  }

  const auto start = std::chrono::steady_clock::now();
  std::string connect_error;
  const auto connection = connect(with_environment(args.connection), connect_error);
  if (!connection) return complain({kExitUsage, connect_error});
  const auto stub = v1::MeshConverter::NewStub(connection->channel);
  std::vector<BatchRow> rows(args.inputs.size());
  Progress progress(rows.size(), isatty(STDERR_FILENO) == 1);
  std::atomic<size_t> next{0};
  auto work = [&] {
    for (size_t i; (i = next.fetch_add(1)) < rows.size();) {
      std::vector<std::string> warnings;
      rows[i] = convert_one(args.inputs[i], outputs[i], spec, args, *connection, *stub, warnings);
      progress.finished(rows[i], outputs[i], warnings);
    }
  };
  std::vector<std::thread> workers;
  const size_t jobs = std::min(rows.size(), static_cast<size_t>(std::max(1, args.jobs)));
  for (size_t j = 0; j < jobs; ++j) workers.emplace_back(work);
  for (std::thread& worker : workers) worker.join();
  progress.close();

  size_t failed = 0;
  for (const BatchRow& row : rows) failed += row.status != "ok";
  if (report.is_open()) {
    report << report_csv(rows);
    report.close();
    if (!report) return complain({kExitFailure, "--report " + args.report + ": cannot write the file"});
  }
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  std::cout << "converted " << rows.size() - failed << " of " << rows.size() << " files in " << number(seconds, "%.1f")
            << " s" << (failed > 0 ? "; " + std::to_string(failed) + " failed" : "") << std::endl;
  return failed > 0 ? kExitBadInput : kExitOk;
}

}  // namespace quadify::client
