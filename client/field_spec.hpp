// The client's --field SPEC: parsing, the samples CSV, and analytic fields turned into a grid the core
// interpolates to within a tolerance of the analytic direction.
#pragma once

#include <filesystem>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "attached_source.hpp"
#include "quadify/field.hpp"
#include "quadify/mesh.hpp"
#include "quadify/pipeline.hpp"

namespace quadify::client {

enum class FieldKind {
  kBoundary,   // `boundary[:idw|:laplace]`: built by the core from the mesh's boundary edges
  kUniform,    // `uniform:DEG`: one direction, DEG degrees counter-clockwise from +x
  kCircular,   // `circular:CX,CY`: tangent to the circles about (CX, CY)
  kRadial,     // `radial:CX,CY`: along the rays from (CX, CY)
  kSamples,    // `samples:FILE.csv`: lines x,y,dx,dy or x,y,z,dx,dy,dz
  kDirection,  // `direction:DX,DY,DZ`: one 3D direction, projected onto each element's tangent plane
  kAttached,   // `point-data:NAME[:vector|:tensor]`, `cell-data:NAME[…]`: a data array of the input (or --field-file)
};

struct FieldSpec {
  FieldKind kind = FieldKind::kBoundary;
  double degrees = 0;                  // kUniform
  Point2 center = Point2::Zero();      // kCircular, kRadial
  std::filesystem::path samples;       // kSamples
  Point3 direction = Point3::UnitX();  // kDirection
  AttachedSpec attached;               // kAttached
  FieldSource boundary =
      FieldSource::kBoundary;  // kBoundary: kBoundary (recommended), kBoundaryIdw or kBoundaryLaplace
};

// nullopt with `error` naming the problem when `text` is not a SPEC.
std::optional<FieldSpec> parse_field_spec(std::string_view text, std::string& error);

// Reads `x,y,dx,dy` lines, or `x,y,z,dx,dy,dz` lines (samples in space, for surface meshes; the first sample line
// decides for the file), '#' comments, blank lines and one header line allowed; false with `error` "FILE:LINE: …"
// on the first bad line, a zero direction or an empty file.
bool read_samples_csv(const std::filesystem::path& path, FieldSamples& out, std::string& error);
// The same for a file's text already in memory; `name` stands for the file in messages.
bool parse_samples_csv(std::string_view text, const std::string& name, FieldSamples& out, std::string& error);

// The analytic direction of a uniform, circular or radial spec at p (zero at the centre).
Point2 analytic_direction(const FieldSpec& spec, const Point2& p);

// Angle in degrees between two directions, modulo the symmetry of the averaging (90° for crosses, 180°
// for plain vectors); 90 if either is zero.
double direction_error_degrees(const Point2& a, const Point2& b, Averaging averaging);

// A grid holding the analytic directions exactly at its points, refined until bilinear interpolation (as the
// core does it) is within `tolerance_degrees` at every check point, or until `max_points_per_axis`.
struct AnalyticGrid {
  DirectionGrid grid;
  double max_error_degrees = 0;  // over the check points
  size_t refinements = 0;
  std::optional<std::string> warning;  // set when the tolerance could not be met everywhere
};
AnalyticGrid analytic_grid(const FieldSpec& spec, const std::vector<Point2>& check_points, Averaging averaging,
                           double tolerance_degrees = 0.5, int max_points_per_axis = 1024);

// Points where the field matters: finite vertices, and the centroid and edge midpoints of every triangle
// whose indices are in range (the mesh need not be valid).
std::vector<Point2> field_check_points(const TriMesh& mesh);

// The field part of a request for this spec and mesh. False with `error` for an unreadable samples file.
bool make_field_options(const FieldSpec& spec, const TriMesh& mesh, Averaging averaging, FieldOptions& out,
                        std::vector<std::string>& notes, std::string& error);

// The field the core builds from `options` for a valid triangle mesh (used for pictures).
DirectionField build_field(const TriMesh& mesh, const FieldOptions& options);

// A finished mesh as triangles, for the fields that live on them: its triangles, then each quad cut along q1–q3
// into (q0, q1, q3) and (q1, q2, q3) (for a conversion's output without split or smoothing, the input's triangles).
TriMesh cut_into_triangles(const QuadMesh& mesh);
// Sets the mesh's quad_sources and triangle_sources to those triangles (what compute_metrics reads a field on).
void set_cut_sources(QuadMesh& mesh);
// The field of `options` on `cut` (cut_into_triangles of a mesh with `triangle_count` triangles) as the pipeline's
// field stage builds it: for a surface in space, and for an attached field on any mesh. Boundary fields need the
// cut triangles to be a valid mesh (the fault is named at the element of the file); the others do not.
Status build_field_on_cut(const TriMesh& cut, size_t triangle_count, const FieldOptions& options,
                          double max_dihedral_deg, MeshField& out, std::vector<std::string>& warnings);

// The field for a finished mesh of quads and triangles (counter-clockwise): boundary samples from its boundary
// edges, or the spec's samples or grid, whatever the elements' shapes. Grids are sized from the mesh's triangles,
// each quad cut along q1–q3: for a converted mesh without split or smoothing, the conversion's own field. False
// with `error` for an unreadable samples file, and for boundary:laplace when those triangles are not a valid mesh
// (it solves on them). Warnings about the field (as convert gives them: an analytic field that turns too fast for
// its grid) are added to `notes` if given.
bool build_field_for_mesh(const QuadMesh& mesh, const FieldSpec& spec, Averaging averaging, DirectionField& out,
                          std::string& error, std::vector<std::string>* notes = nullptr);

}  // namespace quadify::client
