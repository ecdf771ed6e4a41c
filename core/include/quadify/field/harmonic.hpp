// A smooth boundary-aligned direction field: Laplace's equation for the encoded direction z (exp 4iθ for
// crosses) on the input mesh with P1 elements, z fixed on the boundary to the tangent; θ = arg(z)/4.
// The smooth alternative to §4.4's inverse-square field.
#pragma once

#include <array>
#include <cstdint>
#include <vector>

#include "quadify/control.hpp"
#include "quadify/field/direction_field.hpp"
#include "quadify/mesh.hpp"
#include "quadify/numerical/linear_solve.hpp"
#include "quadify/status.hpp"

namespace quadify {

// A penalty ½·weight·|Σ_k barycentric[k]·z[vertices[k]] − value|² pulling z at a point of a triangle.
struct SoftConstraint {
  std::array<Index, 3> vertices{};
  std::array<double, 3> barycentric{};
  Point2 value = Point2::Zero();
  double weight = 1;  // against the cotangent stiffness, whose entries are O(1) whatever the mesh's scale
};

using HarmonicSolver = numerical::LinearSolver;  // kMultigrid, kCholesky, kConjugateGradient(Diagonal)

struct HarmonicOptions {
  HarmonicSolver solver = HarmonicSolver::kMultigrid;  // linear in the mesh size; Cholesky is 5× slower at 1M
  double tolerance = 1e-6;      // iterative solvers: relative residual (z to about 1e-6: directions to ~1e-4°)
  int max_iterations = 100000;  // iterative solvers
};

struct HarmonicStats {
  size_t unknowns = 0;  // vertices solved for
  size_t nonzeros = 0;  // of the factor (kCholesky) or of the matrix (iterative solvers)
  int iterations = 0;   // iterative solvers: both components (kMultigrid solves them together)
  size_t levels = 0;    // kMultigrid
};

// Minimises the P1 Dirichlet energy ½ Σ_t ∫_t |∇z|² of both components of z (the cotangent stiffness matrix),
// plus the soft constraints, with z[v] = values[v] held where fixed[v] (fixed and values: one per vertex).
// On return `values` holds z at every vertex used by a triangle; unused vertices keep what they had. Every
// connected part of the mesh needs a fixed vertex or a soft constraint (planar meshes: any boundary vertex).
// `topology` is the mesh's (build_adjacency(mesh).topology). Returns ok, kCancelled (values unchanged), or
// kInternal when the factorisation or the iteration fails. Polls `control` between steps (as Stage::kField).
Status solve_harmonic(const TriMesh& mesh, const EdgeTopology& topology, const std::vector<uint8_t>& fixed,
                      std::vector<Point2>& values, const std::vector<SoftConstraint>& soft = {},
                      const HarmonicOptions& options = {}, const RunControl& control = {},
                      HarmonicStats* stats = nullptr);

struct BoundaryFieldOptions {
  Averaging averaging = Averaging::kCross;  // kCross: z = exp 4iθ; kPaper: z = the tangent itself
  bool align_to_tagged_edges = true;        // tagged interior edges are held to their tangent, as the boundary
  double sample_weight = 10;                // SoftConstraint::weight of each user sample
  HarmonicOptions solver;
};

// The boundary-aligned harmonic field. A boundary (or tagged-edge) vertex is held to the normalised sum of
// the encoded tangents of its boundary and tagged edges: at a right-angle corner both encode the same
// value; where they cancel (kCross: tangents 45° apart) it is held to zero, a singular point. Each user
// sample becomes a soft constraint on the triangle containing it (nearest triangle if outside the mesh).
// `mesh` validated and counter-clockwise; unusable samples (non-finite, zero direction) are skipped.
// On kCancelled or failure `out` is left as it was.
Status boundary_harmonic_field(const TriMesh& mesh, const TriAdjacency& adjacency, const FieldSamples& samples,
                               const BoundaryFieldOptions& options, const RunControl& control, DirectionField& out);

}  // namespace quadify
