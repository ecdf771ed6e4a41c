// The whole conversion: validate, adjacency, field, score, sort, pair, assemble, split, smooth, measure.
#pragma once

#include <array>
#include <string>
#include <vector>

#include "quadify/control.hpp"
#include "quadify/field.hpp"
#include "quadify/field/field_options.hpp"
#include "quadify/field/harmonic.hpp"
#include "quadify/mesh.hpp"
#include "quadify/metrics.hpp"
#include "quadify/pairing.hpp"
#include "quadify/repair.hpp"
#include "quadify/retriangulate.hpp"
#include "quadify/smoothing.hpp"
#include "quadify/status.hpp"

namespace quadify {

struct ConvertOptions {
  double weight = 0.5;  // a of eq. 8, in [0, 1]
  PairingStrategy pairing = kDefaultPairing;
  // kRepair: an augmenting path may raise the total score by at most this (> 0; +∞: no bound and no search
  // budget, RepairLimits::unbounded(): maximum cardinality, as many quads as kOptimal). See RepairLimits.
  double repair_max_path_cost = RepairLimits{}.max_path_cost;
  bool all_quad = false;
  int smoothing_iterations = 0;                           // 0 … 10000
  SmoothingMethod smoothing = SmoothingMethod::kGuarded;  // never inverts an element; kLaplacian is the paper's
  FieldOptions field;
  // A surface's pair whose two triangles' normals differ by more than this (degrees, in [0, 180]) is no candidate:
  // its edge is a feature edge, added to the tagged edges with kFeatureEdgeTag. Planar meshes have none.
  double max_dihedral_deg = 30;
  // Changes the input triangulation before scoring (retriangulate.hpp). An attached field per triangle cannot
  // follow the new triangles (nor one per vertex the new vertices of kRemesh): such a request is refused.
  Retriangulation retriangulate = Retriangulation::kNone;
  int threads = 0;  // 0: all cores; the result does not depend on it
};

struct ConvertResult {
  Status status;
  QuadMesh mesh;
  Metrics metrics;
  std::vector<std::string> warnings;
  // With ConvertOptions::retriangulate: the triangulation that was converted (the element sources index its
  // triangles; its vertices are the first of mesh.vertices, before any smoothing moved them), and its counts.
  // Empty otherwise.
  TriMesh retriangulated;
  RetriangulationStats retriangulation;
  std::array<double, kStageCount> stage_ms{};  // indexed by Stage
  double total_ms = 0;
};

// Faults of the options alone (weight, field, resolution, smoothing), without a mesh.
void check_options(const ConvertOptions& options, FaultList& faults);

// Never throws; every fault of the input is in result.status.
ConvertResult convert(TriMesh mesh, const ConvertOptions& options, const RunControl& control = {});

}  // namespace quadify
