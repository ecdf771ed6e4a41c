// Times quadify_mesh_io on one file: RUNS reads of MESH, then RUNS writes of what was read to OUTDIR/out.vtk and
// OUTDIR/out.msh (ASCII, as the client writes by default; binary with --binary, each then read back RUNS times).
// Prints one line per step and run, in milliseconds.
// Usage: mesh_io_bench MESH OUTDIR [RUNS] [--binary | --read-only]
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <string>

#include "quadify/mesh_io.hpp"

namespace {

template <class F>
double milliseconds(F f) {
  const auto start = std::chrono::steady_clock::now();
  f();
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
}

}  // namespace

int main(int argc, char** argv) {
  const bool binary = argc == 5 && std::string(argv[4]) == "--binary";
  const bool read_only = argc == 5 && std::string(argv[4]) == "--read-only";
  if (argc < 3 || argc > 5 || (argc == 5 && !binary && !read_only)) {
    std::fprintf(stderr, "usage: mesh_io_bench MESH OUTDIR [RUNS] [--binary | --read-only]\n");
    return 2;
  }
  const std::filesystem::path input = argv[1], outdir = argv[2];
  const int runs = argc >= 4 ? std::atoi(argv[3]) : 3;
  quadify::io::ReadResult read;
  for (int r = 0; r < runs; ++r) {
    const double ms = milliseconds([&] { read = quadify::io::read_mesh(input); });
    if (!read.ok) {
      std::fprintf(stderr, "mesh_io_bench: %s\n", read.error.c_str());
      return 1;
    }
    std::printf("read %s %.1f\n", input.filename().c_str(), ms);
  }
  for (const char* name : {"out.vtk", "out.msh"}) {
    if (read_only) break;
    for (int r = 0; r < runs; ++r) {
      std::string error;
      const double ms =
          milliseconds([&] { error = quadify::io::write_mesh(outdir / name, read.mesh, {.binary = binary}); });
      if (!error.empty()) {
        std::fprintf(stderr, "mesh_io_bench: %s\n", error.c_str());
        return 1;
      }
      std::printf("write %s%s %.1f\n", binary ? "binary " : "", name, ms);
    }
    for (int r = 0; binary && r < runs; ++r) {
      quadify::io::ReadResult back;
      const double ms = milliseconds([&] { back = quadify::io::read_mesh(outdir / name); });
      if (!back.ok) {
        std::fprintf(stderr, "mesh_io_bench: %s\n", back.error.c_str());
        return 1;
      }
      std::printf("read binary %s %.1f\n", name, ms);
    }
  }
  std::printf("%zu triangles, %zu quads, %zu vertices\n", read.mesh.triangles.size(), read.mesh.quads.size(),
              read.mesh.vertices.size());
  return 0;
}
