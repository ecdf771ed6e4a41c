#include "quadify/mesh_io.hpp"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstring>
#include <limits>
#include <new>
#include <system_error>
#include <unordered_map>

#include <fcntl.h>
#include <sys/mman.h>
#include <sys/stat.h>
#include <unistd.h>

#include "reader_support.hpp"

namespace quadify::io {
namespace {

using detail::Cursor;
using detail::ParseError;
using detail::RawMesh;
using detail::TagMap;

std::string lower_extension(const std::filesystem::path& path) {
  std::string ext = path.extension().string();
  for (char& c : ext) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return ext;
}

// A file's bytes, memory-mapped read-only (read into a buffer where mapping is not possible).
class FileBytes {
 public:
  FileBytes() = default;
  FileBytes(const FileBytes&) = delete;
  FileBytes& operator=(const FileBytes&) = delete;
  ~FileBytes() {
    if (mapped_) ::munmap(mapped_, size_);
  }

  bool open(const std::filesystem::path& path, std::string& error) {
    std::error_code ec;
    if (!std::filesystem::is_regular_file(path, ec)) {
      error = path.string() + ": " + (std::filesystem::exists(path, ec) ? "not a regular file" : "no such file");
      return false;
    }
    const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
    if (fd < 0) {
      error = path.string() + ": cannot open: " + std::strerror(errno);
      return false;
    }
    struct stat info {};
    bool ok = ::fstat(fd, &info) == 0;
    size_ = ok ? static_cast<size_t>(info.st_size) : 0;
    if (ok && size_ > 0) {
      void* map = ::mmap(nullptr, size_, PROT_READ, MAP_PRIVATE | MAP_POPULATE, fd, 0);
      if (map != MAP_FAILED) {
        mapped_ = map;
      } else {
        buffer_.resize(size_);
        size_t got = 0;
        while (ok && got < size_) {
          const ssize_t n = ::read(fd, buffer_.data() + got, size_ - got);
          ok = n > 0;
          got += ok ? static_cast<size_t>(n) : 0;
        }
      }
    }
    ::close(fd);
    if (!ok) error = path.string() + ": read error: " + std::strerror(errno);
    return ok;
  }

  std::string_view view() const {
    return mapped_ ? std::string_view(static_cast<const char*>(mapped_), size_) : std::string_view(buffer_);
  }

 private:
  void* mapped_ = nullptr;
  size_t size_ = 0;
  std::string buffer_;
};

// The arrays' rows in mesh order: vertex rows through `remap` (raw vertex -> mesh vertex), cell rows through the
// triangles' ids. Rows the file does not give are NaN, and counted in the notes.
void place_arrays(RawMesh& raw, const std::vector<Index>& remap, size_t vertex_count, ReadResult& result) {
  for (auto& [array, items] : raw.arrays) {
    const bool by_vertex = array.location == DataLocation::kVertex;
    const size_t rows = array.values.size() / static_cast<size_t>(array.components);
    const auto width = static_cast<size_t>(array.components);
    const size_t count = by_vertex ? vertex_count : raw.triangles.size();
    std::vector<double> values(count * width, std::numeric_limits<double>::quiet_NaN());
    std::vector<char> given(count, 0);
    if (by_vertex) {
      for (size_t r = 0; r < rows; ++r) {
        const size_t raw_vertex = items.empty() ? r : static_cast<size_t>(items[r]);
        const Index v = raw_vertex < remap.size() ? remap[raw_vertex] : TagMap::kAbsent;
        if (v == TagMap::kAbsent) continue;  // a vertex no face uses
        std::copy_n(array.values.begin() + static_cast<ptrdiff_t>(r * width), width, values.begin() + v * width);
        given[v] = 1;
      }
    } else if (!raw.triangle_ids.empty()) {
      std::unordered_map<int64_t, size_t> row_of;  // cell id -> row, where rows are not simply the cells in order
      if (!items.empty()) {
        row_of.reserve(rows);
        for (size_t r = 0; r < rows; ++r) row_of.emplace(items[r], r);
      }
      for (size_t t = 0; t < count; ++t) {
        const int64_t id = raw.triangle_ids[t];
        size_t r = static_cast<size_t>(id);
        if (!items.empty()) {
          const auto it = row_of.find(id);
          if (it == row_of.end()) continue;
          r = it->second;
        } else if (id < 0 || r >= rows) {
          continue;
        }
        std::copy_n(array.values.begin() + static_cast<ptrdiff_t>(r * width), width, values.begin() + t * width);
        given[t] = 1;
      }
    }
    const auto missing = static_cast<size_t>(std::count(given.begin(), given.end(), 0));
    if (missing > 0) {
      result.notes.push_back("data array \"" + array.name + "\": " + std::to_string(missing) + " of " +
                             std::to_string(count) + (by_vertex ? " vertices" : " triangles") +
                             " have no value in the file (NaN)");
    }
    array.values = std::move(values);
    result.data_arrays.push_back(std::move(array));
  }
}

// Drops unused vertices, tells a planar mesh (one z for every vertex a face or tagged edge uses, within 1e-12 of the
// extent: its z are then made exactly that one) from a 3D one, and builds the QuadMesh.
void finish(RawMesh& raw, const std::string& file, ReadResult& result) {
  if (raw.triangles.empty() && raw.quads.empty()) throw ParseError{file + ": no triangles or quads found"};
  std::vector<Index> remap(raw.vertices.size(), TagMap::kAbsent);
  for (const auto& t : raw.triangles) {
    for (Index v : t) remap[v] = 0;
  }
  for (const auto& q : raw.quads) {
    for (Index v : q) remap[v] = 0;
  }
  for (const auto& e : raw.tagged_edges) remap[e.v0] = remap[e.v1] = 0;

  std::vector<Point3>& points = raw.vertices.points;
  double extent = 0, z0 = 0;
  bool first = true;
  for (size_t i = 0; i < points.size(); ++i) {
    if (remap[i] != 0) continue;
    if (first) z0 = points[i].z();
    first = false;
    extent = std::max({extent, std::abs(points[i].x()), std::abs(points[i].y())});
  }
  const double tolerance = 1e-12 * std::max(1.0, extent);
  Index next = 0;
  bool planar = true;
  for (size_t i = 0; i < points.size(); ++i) {
    if (remap[i] != 0) continue;
    planar = planar && std::abs(points[i].z() - z0) <= tolerance;
    remap[i] = next++;
  }
  QuadMesh& mesh = result.mesh;
  mesh = {};
  if (next == points.size()) {
    mesh.vertices = std::move(points);
  } else {
    mesh.vertices.reserve(next);
    for (size_t i = 0; i < points.size(); ++i) {
      if (remap[i] != TagMap::kAbsent) mesh.vertices.push_back(points[i]);
    }
    result.notes.push_back("dropped " + std::to_string(points.size() - next) + " vertices no face or tagged edge uses");
  }
  result.dimension = planar ? 2 : 3;
  if (planar) {
    for (Point3& p : mesh.vertices) p.z() = z0;
  }
  if (planar && z0 != 0) result.notes.push_back("the mesh lies in the plane z = " + std::to_string(z0));
  place_arrays(raw, remap, next, result);
  if (next != remap.size()) {  // renumber; otherwise the indices stand
    for (auto& t : raw.triangles) t = {remap[t[0]], remap[t[1]], remap[t[2]]};
    for (auto& q : raw.quads) q = {remap[q[0]], remap[q[1]], remap[q[2]], remap[q[3]]};
    for (auto& e : raw.tagged_edges) e = {remap[e.v0], remap[e.v1], e.tag};
  }
  mesh.triangles = std::move(raw.triangles);
  mesh.quads = std::move(raw.quads);
  mesh.tagged_edges = std::move(raw.tagged_edges);
  if (raw.has_regions) {
    mesh.triangle_regions = std::move(raw.triangle_regions);
    mesh.quad_regions = std::move(raw.quad_regions);
  }
  for (const auto& [kind, count] : raw.skipped) result.notes.push_back("skipped " + std::to_string(count) + " " + kind);
  for (auto& note : raw.notes) result.notes.push_back(std::move(note));
  result.region_names = std::move(raw.region_names);
  result.edge_tag_names = std::move(raw.edge_tag_names);
}

void parse(MeshFormat format, const FileView& file, const FileView& ele, ReadResult& result) {
  RawMesh raw;
  Cursor cursor(file.bytes, file.name);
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
    case MeshFormat::kStl:
      detail::read_stl(cursor, raw);
      break;
    case MeshFormat::kTriangle: {
      Cursor ele_cursor(ele.bytes, ele.name);
      detail::read_triangle(cursor, ele_cursor, raw);
      break;
    }
  }
  finish(raw, file.name, result);
}

// Runs `read` and turns whatever it throws into ReadResult::error, naming `name`.
template <class Read>
ReadResult guarded(const std::string& name, Read read) {
  ReadResult result;
  try {
    read(result);
    result.ok = true;
  } catch (const ParseError& e) {
    result = {};
    result.error = e.message;
  } catch (const std::bad_alloc&) {
    result = {};
    result.error = name + ": out of memory while reading";
  } catch (const std::exception& e) {
    result = {};
    result.error = name + ": " + e.what();
  }
  return result;
}

}  // namespace

std::optional<MeshFormat> format_from_path(const std::filesystem::path& path) {
  const std::string ext = lower_extension(path);
  if (ext == ".msh") return MeshFormat::kMsh;
  if (ext == ".vtk") return MeshFormat::kVtk;
  if (ext == ".obj") return MeshFormat::kObj;
  if (ext == ".off") return MeshFormat::kOff;
  if (ext == ".stl") return MeshFormat::kStl;
  if (ext == ".node" || ext == ".ele") return MeshFormat::kTriangle;
  return std::nullopt;
}

ReadResult read_mesh(const std::filesystem::path& path) {
  const auto format = format_from_path(path);
  if (!format) {
    ReadResult result;
    result.error = path.string() + ": unknown mesh format (expected .msh, .vtk, .obj, .off, .stl, .node or .ele)";
    return result;
  }
  return guarded(path.string(), [&](ReadResult& result) {
    std::string error;
    if (*format == MeshFormat::kTriangle) {
      std::filesystem::path node_path = path, ele_path = path;
      node_path.replace_extension(".node");
      ele_path.replace_extension(".ele");
      FileBytes node_bytes, ele_bytes;
      if (!node_bytes.open(node_path, error) || !ele_bytes.open(ele_path, error)) throw ParseError{error};
      parse(*format, {node_bytes.view(), node_path.string()}, {ele_bytes.view(), ele_path.string()}, result);
      return;
    }
    FileBytes bytes;
    if (!bytes.open(path, error)) throw ParseError{error};
    parse(*format, {bytes.view(), path.string()}, {}, result);
  });
}

ReadResult read_mesh(MeshFormat format, const FileView& file, const FileView& ele) {
  return guarded(file.name, [&](ReadResult& result) { parse(format, file, ele, result); });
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
