// The whole conversion: validate, adjacency, field, score, sort, pair, assemble, split, smooth, measure.
#pragma once

#include <array>
#include <string>
#include <vector>

#include "quadify/control.hpp"
#include "quadify/cross_field.hpp"
#include "quadify/field.hpp"
#include "quadify/mesh.hpp"
#include "quadify/metrics.hpp"
#include "quadify/pairing.hpp"
#include "quadify/repair.hpp"
#include "quadify/smoothing.hpp"
#include "quadify/status.hpp"

namespace quadify {

enum class FieldSource {
  kBoundary,         // the recommended boundary-aligned field: today kBoundaryIdw
  kSamples,          // user samples, eq. 9
  kGrid,             // a user grid, eq. 5 only
  kBoundaryIdw,      // §4.4 samples on the domain boundary, averaged by eq. 9
  kBoundaryLaplace,  // harmonic field held to the boundary tangents (cross_field.hpp); samples, if any, pull it
};

struct FieldOptions {
  FieldSource source = FieldSource::kBoundary;
  Averaging averaging = Averaging::kCross;
  FieldSamples samples;                // kSamples; kBoundaryLaplace: optional soft constraints
  DirectionGrid grid;                  // kGrid
  int max_grid_points_per_axis = 128;  // resolution of the grid built from samples (2 … 4096)
  int max_samples_per_cell = 0;        // §4.4 remedy for clustered samples (0: use all)
};

struct ConvertOptions {
  double weight = 0.5;  // a of eq. 8, in [0, 1]
  PairingStrategy pairing = PairingStrategy::kGreedy;
  // kRepair: an augmenting path may raise the total score by at most this (> 0; +∞: no bound and no search
  // budget, RepairLimits::unbounded(): maximum cardinality, as many quads as kOptimal). See RepairLimits.
  double repair_max_path_cost = RepairLimits{}.max_path_cost;
  bool all_quad = false;
  int smoothing_iterations = 0;                           // 0 … 10000
  SmoothingMethod smoothing = SmoothingMethod::kGuarded;  // never inverts an element; kLaplacian is the paper's
  FieldOptions field;
  int threads = 0;  // 0: all cores; the result does not depend on it
};

struct ConvertResult {
  Status status;
  QuadMesh mesh;
  Metrics metrics;
  std::vector<std::string> warnings;
  std::array<double, kStageCount> stage_ms{};  // indexed by Stage
  double total_ms = 0;
};

// The direction field the options describe, on a validated mesh (the pipeline's field stage, for callers
// that need the same field, e.g. to draw it). Option faults are not checked here: see check_options.
Status build_field(const TriMesh& mesh, const TriAdjacency& adjacency, const FieldOptions& options,
                   const RunControl& control, int threads, DirectionField& out);

// Faults of the options alone (weight, field, resolution, smoothing), without a mesh.
void check_options(const ConvertOptions& options, FaultList& faults);

// Never throws; every fault of the input is in result.status.
ConvertResult convert(TriMesh mesh, const ConvertOptions& options, const RunControl& control = {});

}  // namespace quadify
