// A picture of a converted mesh: quads shaded by e_g, leftover triangles marked, the field as short strokes,
// and a legend. Plain SVG 1.1 that browsers render as is.
#pragma once

#include <filesystem>
#include <string>

#include "quadify/field.hpp"
#include "quadify/mesh.hpp"
#include "quadify/metrics.hpp"

namespace quadify::client {

struct SvgOptions {
  int width = 1000;                // pixels, legend included
  int height = 800;                // at most; shorter when the mesh is wide
  size_t max_field_strokes = 400;  // strokes at evenly chosen element centres
  std::string title;               // shown above the legend
};

// The document as text.
std::string render_svg(const QuadMesh& mesh, const DirectionField& field, const Metrics& metrics,
                       const SvgOptions& options = {});
// Empty on success, else the error.
std::string write_svg(const std::filesystem::path& path, const QuadMesh& mesh, const DirectionField& field,
                      const Metrics& metrics, const SvgOptions& options = {});

}  // namespace quadify::client
