// A picture of a converted mesh: quads shaded by e_g, leftover triangles marked, the field as short strokes,
// and a legend. Plain SVG 1.1 that browsers render as is.
#pragma once

#include <filesystem>
#include <optional>
#include <string>

#include "quadify/field.hpp"
#include "quadify/mesh.hpp"
#include "quadify/metrics.hpp"

namespace quadify::client {

// The direction a surface is looked at from (orthographic): along its mean normal (a planar mesh: from +z, x to
// the right and y up, as always), from +x, +y or +z, or from (1, 1, 1).
enum class SvgView { kNormal, kX, kY, kZ, kIso };

struct SvgOptions {
  int width = 1000;                 // pixels, legend included
  int height = 800;                 // at most; shorter when the mesh is wide
  size_t max_field_strokes = 400;   // strokes at evenly chosen element centres
  std::string title;                // shown above the legend
  SvgView view = SvgView::kNormal;  // faces are drawn back to front along it
};

// "normal", "x", "y", "z" or "iso"; nullopt for any other name.
std::optional<SvgView> parse_view(const std::string& name);

// The document as text.
std::string render_svg(const QuadMesh& mesh, const DirectionField& field, const Metrics& metrics,
                       const SvgOptions& options = {});
// Empty on success, else the error.
std::string write_svg(const std::filesystem::path& path, const QuadMesh& mesh, const DirectionField& field,
                      const Metrics& metrics, const SvgOptions& options = {});

}  // namespace quadify::client
