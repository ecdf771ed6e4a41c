#include "quadify/metrics.hpp"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstdlib>
#include <limits>
#include <span>

#include "parallel.hpp"
#include "quadify/quality.hpp"

namespace quadify {
namespace {

// Eq. 12's node figures of a mesh's edges (build_edge_topology).
NodeDegrees node_degrees(size_t vertex_count, const EdgeTopology& topo, int threads) {
  NodeDegrees nodes{std::vector<uint32_t>(vertex_count, 0), std::vector<uint8_t>(vertex_count, 0)};
  detail::for_each_block(topo.edges.size(), threads, [&](size_t, size_t begin, size_t end) {
    for (size_t e = begin; e < end; ++e) {
      for (Index v : topo.edges[e]) {
        std::atomic_ref<uint32_t>(nodes.degree[v]).fetch_add(1, std::memory_order_relaxed);
        if (topo.edge_face_count[e] == 1)
          std::atomic_ref<uint8_t>(nodes.on_boundary[v]).store(1, std::memory_order_relaxed);
      }
    }
  });
  return nodes;
}

}  // namespace

NodeDegrees paired_node_degrees(const TriMesh& mesh, const TriAdjacency& adjacency, std::span<const int32_t> mate) {
  // One pass in triangle order, each edge counted from the triangle with the larger id beside it (or its only one).
  // Serial: plain increments in spatial order cost less than atomic ones on every core. Whether a side counts is a
  // coin toss to a branch predictor: it is added as 0 or 1 instead (a quarter of the time the branch took).
  NodeDegrees nodes{std::vector<uint32_t>(mesh.vertices.size(), 0), std::vector<uint8_t>(mesh.vertices.size(), 0)};
  for (size_t t = 0; t < mesh.triangles.size(); ++t) {
    const auto& tri = mesh.triangles[t];
    for (int k = 0; k < 3; ++k) {
      const int32_t nb = adjacency.neighbor[t][k];
      // Not counted there, nor a diagonal.
      const uint32_t counts = !(nb > static_cast<int32_t>(t)) & !(nb != kNone && mate[t] == nb);
      const Index a = tri[k], b = tri[(k + 1) % 3];
      nodes.degree[a] += counts;
      nodes.degree[b] += counts;
      if (nb == kNone) nodes.on_boundary[a] = nodes.on_boundary[b] = 1;
    }
  }
  return nodes;
}

Metrics compute_metrics(const QuadMesh& mesh, const FieldView& field, int threads,
                        std::span<const uint32_t> quad_position, const FromPairing& known,
                        std::vector<ElementFigures>* elements) {
  const std::span<const QuadFigures> scored = known.figures;
  Metrics m;
  m.quads = mesh.quads.size();
  m.triangles = mesh.triangles.size();
  m.vertices = mesh.vertices.size();
  const auto& V = mesh.vertices;

  // Eqs. 10 and 11, summed per fixed block of quad_position and then in block order: the same figures for any
  // thread count, and for any numbering of the same quads given their positions.
  // Degenerate quads have finite scores by definition (e_g and e_d score a zero side 1, the Jacobian 0). A score
  // that is not a finite number means the quad cannot be measured at all (finite corners whose differences
  // overflow, or no finite direction at its centroid): such a quad is left out of the sums, the maximum and the
  // minimum and counted instead, so that it neither makes a mean NaN (which JSON cannot carry) nor passes unseen.
  struct Sums {
    double e_g = 0, e_d = 0, max_e_g = 0, min_sj = 2, max_aspect = 0;
    WarpMaximum warp;
    size_t inverted = 0, unmeasured = 0;
  };
  const bool planar = field.is_planar();
  const size_t nq = mesh.quads.size();
  std::vector<Sums> blocks(detail::block_count(nq));
  std::vector<double> quad_e_g(nq), quad_e_d(nq);  // by position; NaN: not measured
  if (elements != nullptr) elements->assign(nq + mesh.triangles.size(), ElementFigures{});
  detail::for_each_block(nq, threads, [&](size_t b, size_t begin, size_t end) {
    Sums& s = blocks[b];
    for (size_t i = begin; i < end; ++i) {
      const auto& idx = mesh.quads[i];
      const auto q3 = corners3(V, idx);
      // The field on the quad's source triangles (a surface field: none, not measured; a grid needs none).
      const auto source = i < mesh.quad_sources.size() ? mesh.quad_sources[i] : std::array<int32_t, 2>{kNone, kNone};
      // Scoring's figures of this quad, if it kept them: the ones computed below, bit for bit.
      const bool carried = i < scored.size() && !std::isnan(scored[i].e_g);
      double e_g, e_d, sj;
      QuadSplits splits;          // a surface quad's, for its normal and its warp
      QuadSidesOf<Point3> sides;  // and its sides, for the Jacobian and the aspect ratio
      if (!planar) {
        splits = quad_splits(q3);
        sides = quad_sides(q3);
      }
      if (planar) {
        const Quad q = corners(V, idx);
        const bool has_direction = quad_centroid(q).allFinite() && (field.is_grid() || source[0] != kNone);
        e_g = carried ? scored[i].e_g : geometric_irregularity(q);
        e_d = !has_direction ? std::numeric_limits<double>::quiet_NaN()
              : carried      ? scored[i].e_d
                             : directionality_error(q, field.in_plane(q, source[0], source[1]));
        sj = scaled_jacobian(q);
      } else if (carried) {
        e_g = scored[i].e_g;
        e_d = scored[i].e_d;
        sj = surface_scaled_jacobian(sides, quad_normal(q3, splits));  // the normal of the frame scoring read it in
      } else {                                                         // in the quad's best-fit plane
        const SurfaceQuad q = surface_quad(q3, splits);
        e_g = geometric_irregularity(q.in_plane);
        e_d = source[0] != kNone ? directionality_error(q, field, source[0], source[1])
                                 : std::numeric_limits<double>::quiet_NaN();
        sj = surface_scaled_jacobian(sides, q.frame.n);  // the frame's normal is the quad's
      }
      const size_t at = quad_position.empty() ? i : quad_position[i];
      const bool measured = std::isfinite(e_g) && std::isfinite(e_d) && std::isfinite(sj);
      if (elements != nullptr && measured) (*elements)[i] = {e_g, e_d, sj};
      if (!measured) {
        ++s.unmeasured;
        quad_e_g[at] = std::numeric_limits<double>::quiet_NaN();
        continue;
      }
      quad_e_g[at] = e_g;
      quad_e_d[at] = e_d;
      s.max_e_g = std::max(s.max_e_g, e_g);
      s.min_sj = std::min(s.min_sj, sj);
      s.inverted += sj <= 0 ? 1 : 0;
      // A side of length 0 has an infinite aspect ratio: left out of the maximum (the Jacobian shows it).
      if (planar) {
        s.warp.add(q3);
      } else {
        s.warp.add(q3, splits);
      }
      const double aspect = planar ? aspect_ratio(q3) : aspect_ratio(sides.length);  // the same lengths
      if (std::isfinite(aspect)) s.max_aspect = std::max(s.max_aspect, aspect);
    }
  });
  detail::for_each_block(nq, threads, [&](size_t b, size_t begin, size_t end) {
    for (size_t p = begin; p < end; ++p) {
      if (std::isnan(quad_e_g[p])) continue;
      blocks[b].e_g += quad_e_g[p];
      blocks[b].e_d += quad_e_d[p];
    }
  });
  double sum_g = 0, sum_d = 0;
  size_t unmeasured_quads = 0;
  m.min_scaled_jacobian = 2.0;
  for (const Sums& s : blocks) {
    sum_g += s.e_g;
    sum_d += s.e_d;
    m.max_e_g = std::max(m.max_e_g, s.max_e_g);
    m.min_scaled_jacobian = std::min(m.min_scaled_jacobian, s.min_sj);
    m.inverted_elements += s.inverted;
    m.max_warp_deg = std::max(m.max_warp_deg, s.warp.value());
    m.max_aspect_ratio = std::max(m.max_aspect_ratio, s.max_aspect);
    unmeasured_quads += s.unmeasured;
  }
  const size_t measured_quads = m.quads - unmeasured_quads;
  m.unmeasured_elements = unmeasured_quads;
  // The leftover triangles: minima, maxima and counts, the same in any order.
  std::vector<Sums> triangle_blocks(detail::block_count(mesh.triangles.size()));
  detail::for_each_block(mesh.triangles.size(), threads, [&](size_t b, size_t begin, size_t end) {
    Sums& s = triangle_blocks[b];
    for (size_t i = begin; i < end; ++i) {
      const auto p = corners3(V, mesh.triangles[i]);
      const TangentFrame frame = planar ? TangentFrame{} : triangle_frame(p[0], p[1], p[2]);  // its own normal
      const double sj = triangle_scaled_jacobian(frame.to_plane(p[0]), frame.to_plane(p[1]), frame.to_plane(p[2]));
      const double aspect = aspect_ratio(p);
      if (!std::isfinite(sj)) {
        ++s.unmeasured;
      } else {
        if (elements != nullptr) (*elements)[nq + i].scaled_jacobian = sj;
        s.inverted += sj <= 0;
        s.min_sj = std::min(s.min_sj, sj);
        if (std::isfinite(aspect)) s.max_aspect = std::max(s.max_aspect, aspect);
      }
    }
  });
  for (const Sums& s : triangle_blocks) {
    m.unmeasured_elements += s.unmeasured;
    m.inverted_elements += s.inverted;
    m.min_scaled_jacobian = std::min(m.min_scaled_jacobian, s.min_sj);
    m.max_aspect_ratio = std::max(m.max_aspect_ratio, s.max_aspect);
  }
  if (m.min_scaled_jacobian > 1.0) m.min_scaled_jacobian = 1.0;  // no element measured
  if (measured_quads > 0) {
    m.mean_e_g = sum_g / static_cast<double>(measured_quads);
    m.mean_e_d = sum_d / static_cast<double>(measured_quads);
  }

  // Eq. 12: dv is the number of nodes sharing an element edge with the node.
  const NodeDegrees built =
      known.degrees
          ? NodeDegrees{}
          : node_degrees(V.size(), build_edge_topology(V.size(), mesh.quads, mesh.triangles, threads), threads);
  const std::vector<uint32_t>& degree = known.degrees ? known.degrees->degree : built.degree;
  const std::vector<uint8_t>& on_boundary = known.degrees ? known.degrees->on_boundary : built.on_boundary;
  // Sums of integers: exact in any order.
  struct Counts {
    size_t all = 0, interior_sum = 0, nodes = 0, interior = 0;
  };
  std::vector<Counts> vertex_blocks(detail::block_count(V.size()));
  detail::for_each_block(V.size(), threads, [&](size_t b, size_t begin, size_t end) {
    Counts& c = vertex_blocks[b];
    for (size_t v = begin; v < end; ++v) {
      if (degree[v] == 0) continue;  // not part of any element
      const int dv = static_cast<int>(degree[v]);
      const int D = on_boundary[v] ? 2 : 4;
      c.all += static_cast<size_t>(std::abs(dv - D));
      ++c.nodes;
      if (!on_boundary[v]) {
        c.interior_sum += static_cast<size_t>(std::abs(dv - 4));
        ++c.interior;
      }
    }
  });
  Counts total;
  for (const Counts& c : vertex_blocks) {
    total.all += c.all;
    total.interior_sum += c.interior_sum;
    total.nodes += c.nodes;
    total.interior += c.interior;
  }
  const double sum_all = static_cast<double>(total.all), sum_interior = static_cast<double>(total.interior_sum);
  const size_t nodes = total.nodes, interior = total.interior;
  m.e_t = nodes ? sum_all / static_cast<double>(nodes) : 0.0;
  m.e_t_interior = interior ? sum_interior / static_cast<double>(interior) : 0.0;
  return m;
}

}  // namespace quadify
