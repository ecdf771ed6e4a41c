// Sparse user samples (§4.4, eq. 9): DirectionField::from_samples averages them on a grid (planar meshes);
// samples_at_vertices averages them at the vertices of a surface mesh.
#pragma once

#include <array>
#include <vector>

#include "quadify/control.hpp"
#include "quadify/field/direction_field.hpp"
#include "quadify/status.hpp"

namespace quadify {

// Faults of a sample set (kBadOption, kNonFiniteSamplePoint, kNonFiniteFieldVector, kZeroFieldVector), added to
// `faults`.
void check_samples(const FieldSamples& samples, FaultList& faults);

// Eq. 9 on a surface: at every vertex of a triangle, the samples' unit directions weighted by 1/r² over the 3D
// distance r from the sample to the vertex (samples closer than 1e-9 mean edge lengths to it alone decide it).
// kCross averages each direction's cross (cos 4θ, sin 4θ) in the vertex's tangent plane (area-weighted normal),
// so a direction is first projected onto that plane (one perpendicular to it has no say there); kPaper sums the
// 3D vectors as they are. Each value is the averaged direction scaled by |Σ w·encoded| / Σ w (1 where the
// samples agree, towards 0 where they cancel; zero below 1e-9), a vector of the vertex's tangent plane in kCross.
// Vertices of no triangle get zero. Meshes of more than `exact_vertex_limit` used vertices get eq. 9 at one vertex
// per cube of about two mean edge lengths (at most 128 along the longest axis, as the planar grid), blended at
// every vertex from the cubes around it (samples.cpp says how): eq. 9 costs vertices × samples, and that bounds
// the vertices. Samples checked (check_samples). Runs on up to `threads` threads (0: all cores) and on the CPU's
// widest vector registers; the values depend on neither. Returns ok or kCancelled (`values` then unspecified).
Status samples_at_vertices(const TriMesh& mesh, const std::vector<Point3>& points,
                           const std::vector<Point3>& directions, Averaging averaging, std::vector<Point3>& values,
                           const RunControl& control = {}, int threads = 0,
                           size_t exact_vertex_limit = size_t{1} << 15);

}  // namespace quadify
