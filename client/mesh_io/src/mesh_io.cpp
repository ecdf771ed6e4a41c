#include "quadify/mesh_io.hpp"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <new>
#include <system_error>

#include "reader_support.hpp"

namespace quadify::io {
namespace {

using detail::Cursor;
using detail::ParseError;
using detail::RawMesh;

std::string lower_extension(const std::filesystem::path& path) {
  std::string ext = path.extension().string();
  for (char& c : ext) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return ext;
}

// The whole file in memory; the readers parse from the buffer.
bool load_file(const std::filesystem::path& path, std::string& contents, std::string& error) {
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec)) {
    error = path.string() + ": " + (std::filesystem::exists(path, ec) ? "not a regular file" : "no such file");
    return false;
  }
  std::FILE* file = std::fopen(path.c_str(), "rb");
  if (!file) {
    error = path.string() + ": cannot open: " + std::strerror(errno);
    return false;
  }
  const auto size = std::filesystem::file_size(path, ec);
  if (ec) {
    std::fclose(file);
    error = path.string() + ": cannot get the file size: " + ec.message();
    return false;
  }
  contents.resize(size);
  const size_t got = size == 0 ? 0 : std::fread(contents.data(), 1, size, file);
  const bool failed = std::ferror(file) != 0;
  std::fclose(file);
  if (failed || got != size) {
    error = path.string() + ": read error";
    return false;
  }
  return true;
}

// Checks that the faces lie in one plane z = const, drops unused vertices and builds the QuadMesh.
void finish(RawMesh& raw, const std::string& file, ReadResult& result) {
  if (raw.triangles.empty() && raw.quads.empty()) throw ParseError{file + ": no triangles or quads found"};
  std::vector<Index> remap(raw.vertices.size(), detail::TagMap::kAbsent);
  for (const auto& t : raw.triangles) {
    for (Index v : t) remap[v] = 0;
  }
  for (const auto& q : raw.quads) {
    for (Index v : q) remap[v] = 0;
  }
  for (const auto& e : raw.tagged_edges) remap[e.v0] = remap[e.v1] = 0;

  double extent = 0, z0 = 0;
  bool first = true;
  size_t first_vertex = 0;
  for (size_t i = 0; i < raw.vertices.size(); ++i) {
    if (remap[i] != 0) continue;
    if (first) z0 = raw.vertices[i][2], first_vertex = i, first = false;
    extent = std::max({extent, std::abs(raw.vertices[i][0]), std::abs(raw.vertices[i][1])});
  }
  const double tolerance = 1e-12 * std::max(1.0, extent);
  Index next = 0;
  QuadMesh& mesh = result.mesh;
  mesh = {};
  for (size_t i = 0; i < raw.vertices.size(); ++i) {
    if (remap[i] != 0) continue;
    if (std::abs(raw.vertices[i][2] - z0) > tolerance) {
      throw ParseError{file + ": vertex " + std::to_string(i) + " has z = " + std::to_string(raw.vertices[i][2]) +
                       " but vertex " + std::to_string(first_vertex) + " has z = " + std::to_string(z0) +
                       "; only planar meshes (one z for all vertices) are supported"};
    }
    remap[i] = next++;
    mesh.vertices.emplace_back(raw.vertices[i][0], raw.vertices[i][1]);
  }
  if (next != raw.vertices.size()) {
    result.notes.push_back("dropped " + std::to_string(raw.vertices.size() - next) +
                           " vertices no face or tagged edge uses");
  }
  if (z0 != 0) result.notes.push_back("the mesh lies in the plane z = " + std::to_string(z0));
  mesh.triangles.reserve(raw.triangles.size());
  for (const auto& t : raw.triangles) mesh.triangles.push_back({remap[t[0]], remap[t[1]], remap[t[2]]});
  mesh.quads.reserve(raw.quads.size());
  for (const auto& q : raw.quads) mesh.quads.push_back({remap[q[0]], remap[q[1]], remap[q[2]], remap[q[3]]});
  for (const auto& e : raw.tagged_edges) mesh.tagged_edges.push_back({remap[e.v0], remap[e.v1], e.tag});
  if (raw.has_regions) {
    mesh.triangle_regions = std::move(raw.triangle_regions);
    mesh.quad_regions = std::move(raw.quad_regions);
  }
  for (const auto& [kind, count] : raw.skipped) result.notes.push_back("skipped " + std::to_string(count) + " " + kind);
  for (auto& note : raw.notes) result.notes.push_back(std::move(note));
  result.region_names = std::move(raw.region_names);
  result.edge_tag_names = std::move(raw.edge_tag_names);
}

void read_into(const std::filesystem::path& path, MeshFormat format, ReadResult& result) {
  RawMesh raw;
  std::string contents, error;
  if (format == MeshFormat::kTriangle) {
    std::filesystem::path node_path = path, ele_path = path;
    node_path.replace_extension(".node");
    ele_path.replace_extension(".ele");
    std::string ele_contents;
    if (!load_file(node_path, contents, error) || !load_file(ele_path, ele_contents, error)) throw ParseError{error};
    Cursor node(contents, node_path.string()), ele(ele_contents, ele_path.string());
    detail::read_triangle(node, ele, raw);
    finish(raw, path.string(), result);
    return;
  }
  if (!load_file(path, contents, error)) throw ParseError{error};
  Cursor cursor(contents, path.string());
  switch (format) {
    case MeshFormat::kMsh:
      detail::read_msh(cursor, raw);
      break;
    case MeshFormat::kVtk:
      detail::read_vtk(cursor, raw);
      break;
    case MeshFormat::kObj:
      detail::read_obj(cursor, raw);
      break;
    case MeshFormat::kOff:
      detail::read_off(cursor, raw);
      break;
    case MeshFormat::kTriangle:
      break;
  }
  finish(raw, path.string(), result);
}

}  // namespace

std::optional<MeshFormat> format_from_path(const std::filesystem::path& path) {
  const std::string ext = lower_extension(path);
  if (ext == ".msh") return MeshFormat::kMsh;
  if (ext == ".vtk") return MeshFormat::kVtk;
  if (ext == ".obj") return MeshFormat::kObj;
  if (ext == ".off") return MeshFormat::kOff;
  if (ext == ".node" || ext == ".ele") return MeshFormat::kTriangle;
  return std::nullopt;
}

ReadResult read_mesh(const std::filesystem::path& path) {
  ReadResult result;
  const auto format = format_from_path(path);
  if (!format) {
    result.error = path.string() + ": unknown mesh format (expected .msh, .vtk, .obj, .off, .node or .ele)";
    return result;
  }
  try {
    read_into(path, *format, result);
    result.ok = true;
  } catch (const ParseError& e) {
    result = {};
    result.error = e.message;
  } catch (const std::bad_alloc&) {
    result = {};
    result.error = path.string() + ": out of memory while reading";
  } catch (const std::exception& e) {
    result = {};
    result.error = path.string() + ": " + e.what();
  }
  return result;
}

bool to_tri_mesh(const QuadMesh& mesh, TriMesh& out, std::string& error) {
  if (!mesh.quads.empty()) {
    error = "the mesh has " + std::to_string(mesh.quads.size()) + " quads; conversion takes triangles only";
    return false;
  }
  if (!mesh.triangle_regions.empty() && mesh.triangle_regions.size() != mesh.triangles.size()) {
    error = "the mesh has " + std::to_string(mesh.triangle_regions.size()) + " triangle regions for " +
            std::to_string(mesh.triangles.size()) + " triangles";
    return false;
  }
  out.vertices = mesh.vertices;
  out.triangles = mesh.triangles;
  out.regions = mesh.triangle_regions;
  out.tagged_edges = mesh.tagged_edges;
  error.clear();
  return true;
}

}  // namespace quadify::io
