// The quality figures of §5 (eqs. 10–12) and the FEM validity measure.
#pragma once

#include <cstdint>
#include <limits>
#include <span>
#include <vector>

#include "quadify/field/direction_field.hpp"
#include "quadify/field/surface_field.hpp"
#include "quadify/mesh.hpp"
#include "quadify/quality.hpp"

namespace quadify {

struct Metrics {
  size_t quads = 0;
  size_t triangles = 0;
  size_t vertices = 0;
  double mean_e_g = 0;             // eq. 10, over quads
  double mean_e_d = 0;             // eq. 11, over quads
  double e_t = 0;                  // eq. 12 as the paper writes it: D = 4 inside, 2 on the boundary
  double e_t_interior = 0;         // eq. 12 over interior nodes only
  double max_e_g = 0;              // worst quad
  double min_scaled_jacobian = 1;  // over quads and triangles (normalised: 1 square / equilateral); ≤ 0 invalid
  size_t inverted_elements = 0;    // elements with scaled Jacobian ≤ 0
  // Elements with a score that is not a number (finite corners whose differences overflow, or a field that
  // gives no finite direction): left out of every mean, maximum and minimum above and counted here, so that one
  // such element neither turns a mean into NaN nor hides; the means are over the measured quads (0 if none).
  size_t unmeasured_elements = 0;
  // The shell checks of a pre-processor, over the measured elements: the largest angle between the two triangles
  // of either diagonal split of a quad (0 for planar quads), and longest over shortest side (1: square, equilateral).
  double max_warp_deg = 0;
  double max_aspect_ratio = 0;  // 0 if no element was measured
};

// Eq. 12's node figures of a mesh: per vertex, how many nodes share an element edge with it (0: in no element), and
// whether it lies on an edge of one face.
struct NodeDegrees {
  std::vector<uint32_t> degree;
  std::vector<uint8_t> on_boundary;
};

// One element's figures, for finding the bad ones (compute_metrics' `elements`): NaN where the element was not
// measured (as Metrics::unmeasured_elements counts), and a triangle's e_g and e_d.
struct ElementFigures {
  double e_g = std::numeric_limits<double>::quiet_NaN();
  double e_d = std::numeric_limits<double>::quiet_NaN();
  double scaled_jacobian = std::numeric_limits<double>::quiet_NaN();
};

// Those of the quad-dominant mesh that pairing `mate` (pairing.hpp's Pairing::mate) makes of a validated `mesh`:
// the edges of its triangles less each pair's shared side (a boundary edge stays one), without that mesh's edges.
NodeDegrees paired_node_degrees(const TriMesh& mesh, const TriAdjacency& adjacency, std::span<const int32_t> mate);

// What the metrics of a quad-dominant mesh can take from the stages that made it, when nothing changed it since;
// each part may be left empty.
struct FromPairing {
  std::span<const QuadFigures> figures;  // each quad's e_g and e_d (pairing.hpp's quad_figures); NaN e_g: computed
  const NodeDegrees* degrees = nullptr;  // paired_node_degrees of the mesh the quads were assembled from
};

// A planar field measures in the plane (x, y); a surface field, each quad in its best-fit plane (quality.hpp's
// SurfaceQuad) with the field on the quad's source triangles (a quad with none is not measured) and each triangle
// in its own plane. Runs on up to `threads` threads (0: all cores); the figures do not depend on it.
// `quad_position` (empty: the mesh's order) is each quad's place in the order the means are summed in: the figures
// of a renumbered mesh given the positions of its quads in the original are the original's, bit for bit.
// `known` gives what scoring and pairing already computed: the same bits as computing it here.
// `elements`, if given, is set to each element's figures: the quads' in the mesh's order, then the triangles'. The
// means above are the means of its quads' (those measured).
Metrics compute_metrics(const QuadMesh& mesh, const FieldView& field, int threads = 0,
                        std::span<const uint32_t> quad_position = {}, const FromPairing& known = {},
                        std::vector<ElementFigures>* elements = nullptr);

}  // namespace quadify
