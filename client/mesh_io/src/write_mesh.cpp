// Writers: Gmsh .msh 4.1 ASCII, VTK legacy ASCII UNSTRUCTURED_GRID, Wavefront .obj. Coordinates are written in
// the shortest form that reads back to the same double.
#include <algorithm>
#include <cctype>
#include <cerrno>
#include <charconv>
#include <cstdio>
#include <cstring>
#include <map>
#include <set>

#include "quadify/mesh_io.hpp"

namespace quadify::io {
namespace {

class Text {
 public:
  Text& operator<<(std::string_view s) {
    out_.append(s);
    return *this;
  }
  Text& operator<<(char c) {
    out_.push_back(c);
    return *this;
  }
  Text& operator<<(double v) { return number(v); }
  Text& operator<<(int64_t v) { return number(v); }
  Text& operator<<(int32_t v) { return number(v); }
  Text& operator<<(uint32_t v) { return number(v); }
  Text& operator<<(size_t v) { return number(v); }
  const std::string& str() const { return out_; }

 private:
  template <class T>
  Text& number(T v) {
    char buffer[32];
    const auto [end, ec] = std::to_chars(buffer, buffer + sizeof buffer, v);
    out_.append(buffer, end);
    return *this;
  }
  std::string out_;
};

// Index ranges and region list lengths; the message names the first fault.
std::string check_mesh(const QuadMesh& mesh) {
  const size_t n = mesh.vertices.size();
  for (size_t t = 0; t < mesh.triangles.size(); ++t) {
    for (Index v : mesh.triangles[t]) {
      if (v >= n)
        return "triangle " + std::to_string(t) + " refers to vertex " + std::to_string(v) + " of " + std::to_string(n);
    }
  }
  for (size_t q = 0; q < mesh.quads.size(); ++q) {
    for (Index v : mesh.quads[q]) {
      if (v >= n)
        return "quad " + std::to_string(q) + " refers to vertex " + std::to_string(v) + " of " + std::to_string(n);
    }
  }
  for (size_t e = 0; e < mesh.tagged_edges.size(); ++e) {
    if (mesh.tagged_edges[e].v0 >= n || mesh.tagged_edges[e].v1 >= n) {
      return "tagged edge " + std::to_string(e) + " refers to a vertex beyond the " + std::to_string(n);
    }
  }
  const bool regions = !mesh.triangle_regions.empty() || !mesh.quad_regions.empty();
  if (regions && mesh.triangle_regions.size() != mesh.triangles.size()) {
    return std::to_string(mesh.triangle_regions.size()) + " triangle regions for " +
           std::to_string(mesh.triangles.size()) + " triangles";
  }
  if (regions && mesh.quad_regions.size() != mesh.quads.size()) {
    return std::to_string(mesh.quad_regions.size()) + " quad regions for " + std::to_string(mesh.quads.size()) +
           " quads";
  }
  return {};
}

bool has_regions(const QuadMesh& mesh) { return !mesh.triangle_regions.empty() || !mesh.quad_regions.empty(); }

// ---- .msh 4.1 ----

std::string write_msh(const QuadMesh& mesh, Text& out) {
  // One surface entity per region (tag 1, 2, ... in region order), one curve entity per edge tag.
  std::set<int32_t> region_set(mesh.triangle_regions.begin(), mesh.triangle_regions.end());
  region_set.insert(mesh.quad_regions.begin(), mesh.quad_regions.end());
  if (!has_regions(mesh)) region_set.insert(0);
  if (*region_set.begin() < 0)
    return "region " + std::to_string(*region_set.begin()) + " cannot be a Gmsh physical tag";
  std::set<int32_t> tag_set;
  for (const auto& e : mesh.tagged_edges) tag_set.insert(e.tag);
  if (!tag_set.empty() && *tag_set.begin() <= 0) {
    return "edge tag " + std::to_string(*tag_set.begin()) + " cannot be a Gmsh physical tag (must be positive)";
  }
  const std::vector<int32_t> regions(region_set.begin(), region_set.end());
  const std::vector<int32_t> tags(tag_set.begin(), tag_set.end());
  auto surface_of = [&](int32_t region) {
    return static_cast<int64_t>(std::lower_bound(regions.begin(), regions.end(), region) - regions.begin()) + 1;
  };
  auto curve_of = [&](int32_t tag) {
    return static_cast<int64_t>(std::lower_bound(tags.begin(), tags.end(), tag) - tags.begin()) + 1;
  };

  double lo[2] = {0, 0}, hi[2] = {0, 0};
  for (size_t i = 0; i < mesh.vertices.size(); ++i) {
    for (int k = 0; k < 2; ++k) {
      lo[k] = i == 0 ? mesh.vertices[i][k] : std::min(lo[k], mesh.vertices[i][k]);
      hi[k] = i == 0 ? mesh.vertices[i][k] : std::max(hi[k], mesh.vertices[i][k]);
    }
  }
  auto box = [&] { out << lo[0] << ' ' << lo[1] << " 0 " << hi[0] << ' ' << hi[1] << " 0 "; };

  out << "$MeshFormat\n4.1 0 8\n$EndMeshFormat\n";
  const size_t named =
      static_cast<size_t>(std::count_if(regions.begin(), regions.end(), [](int32_t r) { return r > 0; }));
  if (named + tags.size() > 0) {
    out << "$PhysicalNames\n" << named + tags.size() << '\n';
    for (int32_t tag : tags) out << "1 " << tag << " \"edges " << tag << "\"\n";
    for (int32_t r : regions) {
      if (r > 0) out << "2 " << r << " \"region " << r << "\"\n";
    }
    out << "$EndPhysicalNames\n";
  }
  out << "$Entities\n0 " << tags.size() << ' ' << regions.size() << " 0\n";
  for (size_t c = 0; c < tags.size(); ++c) {
    out << c + 1 << ' ';
    box();
    out << "1 " << tags[c] << " 0\n";
  }
  for (size_t s = 0; s < regions.size(); ++s) {
    out << s + 1 << ' ';
    box();
    if (regions[s] > 0) {
      out << "1 " << regions[s] << " 0\n";
    } else {
      out << "0 0\n";
    }
  }
  out << "$EndEntities\n";

  const size_t n = mesh.vertices.size();
  out << "$Nodes\n" << (n > 0 ? 1 : 0) << ' ' << n << ' ' << (n > 0 ? 1 : 0) << ' ' << n << '\n';
  if (n > 0) {
    out << "2 1 0 " << n << '\n';
    for (size_t i = 1; i <= n; ++i) out << i << '\n';
    for (const auto& p : mesh.vertices) out << p.x() << ' ' << p.y() << " 0\n";
  }
  out << "$EndNodes\n";

  // Blocks: (entity dim, entity tag, element type) -> element indices.
  std::map<std::array<int64_t, 3>, std::vector<size_t>> blocks;
  for (size_t t = 0; t < mesh.triangles.size(); ++t) {
    blocks[{2, surface_of(has_regions(mesh) ? mesh.triangle_regions[t] : 0), 2}].push_back(t);
  }
  for (size_t q = 0; q < mesh.quads.size(); ++q) {
    blocks[{2, surface_of(has_regions(mesh) ? mesh.quad_regions[q] : 0), 3}].push_back(q);
  }
  for (size_t e = 0; e < mesh.tagged_edges.size(); ++e) blocks[{1, curve_of(mesh.tagged_edges[e].tag), 1}].push_back(e);
  const size_t total = mesh.triangles.size() + mesh.quads.size() + mesh.tagged_edges.size();
  out << "$Elements\n" << blocks.size() << ' ' << total << ' ' << (total > 0 ? 1 : 0) << ' ' << total << '\n';
  size_t element_tag = 1;
  for (const auto& [key, elements] : blocks) {
    out << key[0] << ' ' << key[1] << ' ' << key[2] << ' ' << elements.size() << '\n';
    for (size_t i : elements) {
      out << element_tag++;
      if (key[2] == 2) {
        for (Index v : mesh.triangles[i]) out << ' ' << v + 1;
      } else if (key[2] == 3) {
        for (Index v : mesh.quads[i]) out << ' ' << v + 1;
      } else {
        out << ' ' << mesh.tagged_edges[i].v0 + 1 << ' ' << mesh.tagged_edges[i].v1 + 1;
      }
      out << '\n';
    }
  }
  out << "$EndElements\n";
  return {};
}

// ---- .vtk ----

void write_vtk(const QuadMesh& mesh, Text& out) {
  const size_t cells = mesh.triangles.size() + mesh.quads.size();
  out << "# vtk DataFile Version 4.2\nquadify mesh\nASCII\nDATASET UNSTRUCTURED_GRID\n";
  out << "POINTS " << mesh.vertices.size() << " double\n";
  for (const auto& p : mesh.vertices) out << p.x() << ' ' << p.y() << " 0\n";
  out << "CELLS " << cells << ' ' << 4 * mesh.triangles.size() + 5 * mesh.quads.size() << '\n';
  for (const auto& t : mesh.triangles) out << "3 " << t[0] << ' ' << t[1] << ' ' << t[2] << '\n';
  for (const auto& q : mesh.quads) out << "4 " << q[0] << ' ' << q[1] << ' ' << q[2] << ' ' << q[3] << '\n';
  out << "CELL_TYPES " << cells << '\n';
  for (size_t t = 0; t < mesh.triangles.size(); ++t) out << "5\n";
  for (size_t q = 0; q < mesh.quads.size(); ++q) out << "9\n";
  if (has_regions(mesh)) {
    out << "CELL_DATA " << cells << "\nSCALARS region int 1\nLOOKUP_TABLE default\n";
    for (int32_t r : mesh.triangle_regions) out << r << '\n';
    for (int32_t r : mesh.quad_regions) out << r << '\n';
  }
}

// ---- .obj ----

void write_obj(const QuadMesh& mesh, Text& out) {
  out << "# written by quadify\n";
  for (const auto& p : mesh.vertices) out << "v " << p.x() << ' ' << p.y() << " 0\n";
  for (const auto& t : mesh.triangles) out << "f " << t[0] + 1 << ' ' << t[1] + 1 << ' ' << t[2] + 1 << '\n';
  for (const auto& q : mesh.quads) {
    out << "f " << q[0] + 1 << ' ' << q[1] + 1 << ' ' << q[2] + 1 << ' ' << q[3] + 1 << '\n';
  }
}

}  // namespace

std::string write_mesh(const std::filesystem::path& path, const QuadMesh& mesh) {
  const std::string name = path.string();
  const auto format = format_from_path(path);
  if (!format || (*format != MeshFormat::kMsh && *format != MeshFormat::kVtk && *format != MeshFormat::kObj)) {
    return name + ": cannot write this format (writable: .msh, .vtk, .obj)";
  }
  try {
    if (std::string fault = check_mesh(mesh); !fault.empty()) return name + ": invalid mesh: " + fault;
    Text out;
    if (*format == MeshFormat::kMsh) {
      if (std::string fault = write_msh(mesh, out); !fault.empty()) return name + ": " + fault;
    } else if (*format == MeshFormat::kVtk) {
      write_vtk(mesh, out);
    } else {
      write_obj(mesh, out);
    }
    std::FILE* file = std::fopen(path.c_str(), "wb");
    if (!file) return name + ": cannot open for writing: " + std::strerror(errno);
    const size_t written = std::fwrite(out.str().data(), 1, out.str().size(), file);
    const bool closed = std::fclose(file) == 0;
    if (written != out.str().size() || !closed) return name + ": write error";
    return {};
  } catch (const std::exception& e) {
    return name + ": " + e.what();
  }
}

}  // namespace quadify::io
