// The harmonic direction field on a surface mesh (Knöppel, Crane, Pinkall and Schröder 2013, "Globally optimal
// direction fields"; geometry-central's direction fields follow it): Laplace's equation for the n-direction field
// (n = 4 for crosses, 1 for plain vectors) with the discrete Levi-Civita connection, boundary, feature and tagged
// edge tangents held fixed. On a planar mesh it is the planar harmonic field of harmonic.hpp.
#pragma once

#include <array>
#include <vector>

#include "quadify/control.hpp"
#include "quadify/field/direction_field.hpp"
#include "quadify/field/harmonic.hpp"
#include "quadify/mesh.hpp"
#include "quadify/status.hpp"

namespace quadify {

struct SurfaceHarmonicOptions {
  Averaging averaging = Averaging::kCross;  // kCross: power n = 4; kPaper: n = 1
  double max_dihedral_deg = 30;             // interior edges whose normals differ more are held to their tangent
  bool align_to_tagged_edges = true;        // tagged interior edges are held to their tangent (v0 → v1)
  HarmonicOptions solver;
};

// Each vertex gets a tangent space: the angles of its triangle corners, measured counter-clockwise from its first
// outgoing edge and scaled to sum to 2π at an interior vertex (a boundary vertex's fan flattens as it is). An
// edge a→b carries a vector at a to b by the rotation exp(i(θ_ba + π − θ_ab)), θ_xy the angle of edge x→y in x's
// space (the discrete Levi-Civita connection). z, the n-th power of the direction in each vertex's space,
// minimises Σ_edges w_ab |z_b − r_ab^n z_a|² with cotangent weights w_ab (the P1 stiffness, as harmonic.hpp),
// with z held at every vertex of a constraint edge (boundary; feature, normals more than max_dihedral_deg apart;
// tagged) to the normalised sum of the n-th powers of its constraint edges' tangents (zero where they cancel:
// a singular point, as in harmonic.hpp).
// `values` gets one 3D vector per vertex: the direction arg(z)/n turned into a vector in the plane of one of the
// vertex's triangles, of length |z| (1 on the constraints, less where the field turns quickly: the value the
// evaluation interpolates); zero for vertices of no triangle. Triangles consistently oriented (validated);
// `adjacency` the mesh's. Every connected part needs a constraint edge, else kInvalidArgument naming a triangle of
// the part. Returns ok, that fault, kCancelled, or kInternal when the solve fails (`values` then unspecified).
Status surface_harmonic_field(const TriMesh& mesh, const TriAdjacency& adjacency, const SurfaceHarmonicOptions& options,
                              const RunControl& control, std::vector<Point3>& values, HarmonicStats* stats = nullptr);

}  // namespace quadify
