// Writers: Gmsh .msh 4.1 and VTK legacy UNSTRUCTURED_GRID (ASCII or binary), Wavefront .obj. Everything goes out
// through one large buffer (output.hpp); coordinates in text are the shortest form that reads back to the same
// double, in binary the double itself.
#include <algorithm>
#include <array>
#include <map>
#include <set>

#include "output.hpp"
#include "quadify/mesh_io.hpp"

namespace quadify::io {
namespace {

using detail::Output;

// A vertex as the files hold it: x, y, z.
std::array<double, 3> xyz(const Point3& p) { return {p.x(), p.y(), p.z()}; }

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

// The fields of a .msh 4.1 record: ASCII separated by spaces, one record a line, or binary (size_t and int as
// this machine stores them, like Gmsh itself).
class MshFields {
 public:
  MshFields(Output& out, bool binary) : out_(out), binary_(binary) {}

  MshFields& size(uint64_t v) { return field(v); }
  MshFields& integer(int32_t v) { return field(v); }
  MshFields& real(double v) { return field(v); }
  void end() {
    if (!binary_) out_ << '\n';
    first_ = true;
  }
  void section_end(std::string_view name) {  // binary data ends with a newline before $EndName
    if (binary_) out_ << '\n';
    out_ << "$End" << name << '\n';
  }

 private:
  template <class T>
  MshFields& field(T v) {
    if (binary_) {
      out_.binary(v, false);
    } else {
      if (!first_) out_ << ' ';
      out_ << v;
    }
    first_ = false;
    return *this;
  }
  Output& out_;
  bool binary_;
  bool first_ = true;
};

// The physical groups of a .msh: the regions (0 when the mesh has none) and the edge tags, each sorted.
struct MshGroups {
  std::vector<int32_t> regions, tags;
};

// Fails when a region or edge tag cannot be a Gmsh physical tag.
std::string msh_groups(const QuadMesh& mesh, MshGroups& groups) {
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
  groups = {{region_set.begin(), region_set.end()}, {tag_set.begin(), tag_set.end()}};
  return {};
}

void write_msh(const QuadMesh& mesh, const MshGroups& groups, bool binary, Output& out) {
  // One surface entity per region (tag 1, 2, ... in region order), one curve entity per edge tag.
  const std::vector<int32_t>& regions = groups.regions;
  const std::vector<int32_t>& tags = groups.tags;
  auto surface_of = [&](int32_t region) {
    return static_cast<int32_t>(std::lower_bound(regions.begin(), regions.end(), region) - regions.begin()) + 1;
  };
  auto curve_of = [&](int32_t tag) {
    return static_cast<int32_t>(std::lower_bound(tags.begin(), tags.end(), tag) - tags.begin()) + 1;
  };

  std::array<double, 3> lo{0, 0, 0}, hi{0, 0, 0};
  for (size_t i = 0; i < mesh.vertices.size(); ++i) {
    const auto p = xyz(mesh.vertices[i]);
    for (int k = 0; k < 3; ++k) {
      lo[k] = i == 0 ? p[k] : std::min(lo[k], p[k]);
      hi[k] = i == 0 ? p[k] : std::max(hi[k], p[k]);
    }
  }
  MshFields f(out, binary);
  auto box = [&] {
    for (double v : lo) f.real(v);
    for (double v : hi) f.real(v);
  };

  out << "$MeshFormat\n4.1 " << (binary ? "1" : "0") << " 8\n";
  if (binary) {
    out.binary(int32_t{1}, false);
    out << '\n';
  }
  out << "$EndMeshFormat\n";
  const size_t named =
      static_cast<size_t>(std::count_if(regions.begin(), regions.end(), [](int32_t r) { return r > 0; }));
  if (named + tags.size() > 0) {  // ASCII in binary files too
    out << "$PhysicalNames\n" << named + tags.size() << '\n';
    for (int32_t tag : tags) out << "1 " << tag << " \"edges " << tag << "\"\n";
    for (int32_t r : regions) {
      if (r > 0) out << "2 " << r << " \"region " << r << "\"\n";
    }
    out << "$EndPhysicalNames\n";
  }
  out << "$Entities\n";
  f.size(0).size(tags.size()).size(regions.size()).size(0).end();
  for (size_t c = 0; c < tags.size(); ++c) {
    f.integer(static_cast<int32_t>(c + 1));
    box();
    f.size(1).integer(tags[c]).size(0).end();
  }
  for (size_t s = 0; s < regions.size(); ++s) {
    f.integer(static_cast<int32_t>(s + 1));
    box();
    regions[s] > 0 ? f.size(1).integer(regions[s]).size(0).end() : f.size(0).size(0).end();
  }
  f.section_end("Entities");

  const size_t n = mesh.vertices.size();
  out << "$Nodes\n";
  f.size(n > 0 ? 1 : 0).size(n).size(n > 0 ? 1 : 0).size(n).end();
  if (n > 0) {
    f.integer(2).integer(1).integer(0).size(n).end();
    for (size_t i = 1; i <= n; ++i) f.size(i).end();
    for (const auto& p : mesh.vertices) {
      for (double v : xyz(p)) f.real(v);
      f.end();
    }
  }
  f.section_end("Nodes");

  // Blocks: (entity dim, entity tag, element type) -> element indices.
  std::map<std::array<int32_t, 3>, std::vector<size_t>> blocks;
  for (size_t t = 0; t < mesh.triangles.size(); ++t) {
    blocks[{2, surface_of(has_regions(mesh) ? mesh.triangle_regions[t] : 0), 2}].push_back(t);
  }
  for (size_t q = 0; q < mesh.quads.size(); ++q) {
    blocks[{2, surface_of(has_regions(mesh) ? mesh.quad_regions[q] : 0), 3}].push_back(q);
  }
  for (size_t e = 0; e < mesh.tagged_edges.size(); ++e) blocks[{1, curve_of(mesh.tagged_edges[e].tag), 1}].push_back(e);
  const size_t total = mesh.triangles.size() + mesh.quads.size() + mesh.tagged_edges.size();
  out << "$Elements\n";
  f.size(blocks.size()).size(total).size(total > 0 ? 1 : 0).size(total).end();
  uint64_t element_tag = 1;
  for (const auto& [key, elements] : blocks) {
    f.integer(key[0]).integer(key[1]).integer(key[2]).size(elements.size()).end();
    for (size_t i : elements) {
      f.size(element_tag++);
      if (key[2] == 2) {
        for (Index v : mesh.triangles[i]) f.size(v + uint64_t{1});
      } else if (key[2] == 3) {
        for (Index v : mesh.quads[i]) f.size(v + uint64_t{1});
      } else {
        f.size(mesh.tagged_edges[i].v0 + uint64_t{1}).size(mesh.tagged_edges[i].v1 + uint64_t{1});
      }
      f.end();
    }
  }
  f.section_end("Elements");
}

// ---- .vtk (legacy, version 4.2 cell layout; binary is big-endian) ----

void write_vtk(const QuadMesh& mesh, bool binary, Output& out) {
  const size_t cells = mesh.triangles.size() + mesh.quads.size();
  auto one_a_line = [&](int32_t v) {  // CELL_TYPES and CELL_DATA values
    if (binary) {
      out.binary(v, true);
    } else {
      out << v << '\n';
    }
  };
  out << "# vtk DataFile Version 4.2\nquadify mesh\n"
      << (binary ? "BINARY" : "ASCII") << "\nDATASET UNSTRUCTURED_GRID\n";
  out << "POINTS " << mesh.vertices.size() << " double\n";
  for (const auto& p : mesh.vertices) {
    const auto c = xyz(p);
    if (binary) {
      for (double v : c) out.binary(v, true);
    } else {
      out << c[0] << ' ' << c[1] << ' ' << c[2] << '\n';
    }
  }
  if (binary) out << '\n';
  out << "CELLS " << cells << ' ' << 4 * mesh.triangles.size() + 5 * mesh.quads.size() << '\n';
  if (binary) {
    for (const auto& t : mesh.triangles) {
      out.binary(int32_t{3}, true);
      for (Index v : t) out.binary(static_cast<int32_t>(v), true);
    }
    for (const auto& q : mesh.quads) {
      out.binary(int32_t{4}, true);
      for (Index v : q) out.binary(static_cast<int32_t>(v), true);
    }
    out << '\n';
  } else {
    for (const auto& t : mesh.triangles) out << "3 " << t[0] << ' ' << t[1] << ' ' << t[2] << '\n';
    for (const auto& q : mesh.quads) out << "4 " << q[0] << ' ' << q[1] << ' ' << q[2] << ' ' << q[3] << '\n';
  }
  out << "CELL_TYPES " << cells << '\n';
  for (size_t t = 0; t < mesh.triangles.size(); ++t) one_a_line(5);
  for (size_t q = 0; q < mesh.quads.size(); ++q) one_a_line(9);
  if (binary) out << '\n';
  if (has_regions(mesh)) {
    out << "CELL_DATA " << cells << "\nSCALARS region int 1\nLOOKUP_TABLE default\n";
    for (int32_t r : mesh.triangle_regions) one_a_line(r);
    for (int32_t r : mesh.quad_regions) one_a_line(r);
    if (binary) out << '\n';
  }
}

// ---- .obj ----

void write_obj(const QuadMesh& mesh, Output& out) {
  out << "# written by quadify\n";
  for (const auto& p : mesh.vertices) {
    const auto c = xyz(p);
    out << "v " << c[0] << ' ' << c[1] << ' ' << c[2] << '\n';
  }
  for (const auto& t : mesh.triangles) out << "f " << t[0] + 1 << ' ' << t[1] + 1 << ' ' << t[2] + 1 << '\n';
  for (const auto& q : mesh.quads) {
    out << "f " << q[0] + 1 << ' ' << q[1] + 1 << ' ' << q[2] + 1 << ' ' << q[3] + 1 << '\n';
  }
}

}  // namespace

std::string write_mesh(const std::filesystem::path& path, const QuadMesh& mesh, const WriteOptions& options) {
  const std::string name = path.string();
  const auto format = format_from_path(path);
  if (!format || (*format != MeshFormat::kMsh && *format != MeshFormat::kVtk && *format != MeshFormat::kObj)) {
    return name + ": cannot write this format (writable: .msh, .vtk, .obj)";
  }
  if (options.binary && *format == MeshFormat::kObj) return name + ": .obj has no binary form (binary: .msh, .vtk)";
  try {
    if (std::string fault = check_mesh(mesh); !fault.empty()) return name + ": invalid mesh: " + fault;
    MshGroups groups;
    if (*format == MeshFormat::kMsh) {
      if (std::string fault = msh_groups(mesh, groups); !fault.empty()) return name + ": " + fault;
    }
    Output out;
    if (!out.open(path)) return out.error();
    if (*format == MeshFormat::kMsh) {
      write_msh(mesh, groups, options.binary, out);
    } else if (*format == MeshFormat::kVtk) {
      write_vtk(mesh, options.binary, out);
    } else {
      write_obj(mesh, out);
    }
    return out.close();
  } catch (const std::exception& e) {
    return name + ": " + e.what();
  }
}

}  // namespace quadify::io
