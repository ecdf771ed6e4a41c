#include "quadify/pipeline.hpp"

#include <chrono>
#include <cmath>
#include <exception>
#include <new>
#include <optional>
#include <span>
#include <string>
#include <variant>

#include "parallel.hpp"
#include "pipeline_numbering.hpp"
#include "quadify/metrics.hpp"
#include "quadify/option_names.hpp"
#include "quadify/pairing_strategy.hpp"
#include "quadify/quality.hpp"
#include "quadify/split.hpp"
#include "quadify/surface.hpp"
#include "quadify/validation.hpp"
#include "release.hpp"
#include "spatial_order.hpp"

namespace quadify {
namespace {

constexpr int kMaxSmoothingIterations = 10000;

class StageClock {
 public:
  explicit StageClock(ConvertResult& result) : result_(result), start_(now()), lap_(start_) {}
  void lap(Stage stage) {
    const auto t = now();
    result_.stage_ms[static_cast<size_t>(stage)] += ms(lap_, t);
    lap_ = t;
  }
  void finish() { result_.total_ms = ms(start_, now()); }
  // The result, ended with `status` and the total time.
  ConvertResult stop(Status status) {
    result_.status = std::move(status);
    finish();
    return std::move(result_);
  }

 private:
  using Clock = std::chrono::steady_clock;
  static Clock::time_point now() { return Clock::now(); }
  static double ms(Clock::time_point a, Clock::time_point b) {
    return std::chrono::duration<double, std::milli>(b - a).count();
  }
  ConvertResult& result_;
  Clock::time_point start_, lap_;
};

// The mesh's faults (in `status`) followed by the options' faults (`more`), reported together as one status.
Status merge(const Status& status, const FaultList& more) {
  if (status.is_ok()) return more.to_status();
  if (status.code() != StatusCode::kInvalidArgument) return status;
  std::vector<Fault> faults = status.faults();
  size_t total = status.fault_count();
  if (!more.empty()) {
    const Status extra = more.to_status();
    faults.insert(faults.end(), extra.faults().begin(), extra.faults().end());
    total += extra.fault_count();
  }
  return Status::invalid(std::move(faults), total);
}

// Unpairs every pair that is not a candidate (adjacent, strictly convex quad), so that no strategy can emit an
// invalid element; returns how many pairs it dropped (0 unless a strategy has a bug). The check runs in parallel
// blocks; the (rare) unpairing after it, in triangle order.
size_t drop_invalid_pairs(const TriMesh& mesh, const TriAdjacency& adjacency, bool planar, Pairing& pairing,
                          int threads) {
  std::vector<std::vector<Index>> invalid(detail::block_count(pairing.mate.size()));
  detail::for_each_block(pairing.mate.size(), threads, [&](size_t b, size_t begin, size_t end) {
    for (size_t t = begin; t < end; ++t) {
      const int32_t m = pairing.mate[t];
      if (m == kNone || m < static_cast<int32_t>(t)) continue;
      int side = 0;
      while (side < 3 && adjacency.neighbor[t][side] != m) ++side;
      bool valid = side < 3 && pairing.mate[m] == static_cast<int32_t>(t);
      if (valid) {
        const auto q = quad_of(mesh, static_cast<Index>(t), side, static_cast<Index>(m));
        valid =
            is_strictly_convex(planar ? corners(mesh.vertices, q) : surface_quad(corners3(mesh.vertices, q)).in_plane);
      }
      if (!valid) invalid[b].push_back(static_cast<Index>(t));
    }
  });
  size_t dropped = 0;
  for (const auto& block : invalid) {
    for (Index t : block) {
      const int32_t m = pairing.mate[t];
      pairing.mate[t] = kNone;
      if (pairing.mate[m] == static_cast<int32_t>(t)) pairing.mate[m] = kNone;
      --pairing.pairs;
      ++dropped;
    }
  }
  return dropped;
}

// Whether the field of these options is read point by point in the plane, whatever the mesh's numbering (then it is
// built on the mesh in spatial order; any other is built on the input's numbering, which its sums follow).
bool field_reads_points_only(const FieldOptions& field) {
  return field.source == FieldSource::kGrid || field.source == FieldSource::kSamples ||
         field.source == FieldSource::kDirection;
}

// What validation fixed or noticed in a mesh it accepts, as the result's warnings.
// `input_vertex[v]`: the input's number of vertex v of the validated mesh (empty: the same).
void add_validation_warnings(const MeshCheck& check, std::span<const Index> input_vertex,
                             std::vector<std::string>& warnings) {
  const auto id = [&](Index v) { return std::to_string(input_vertex.empty() ? v : input_vertex[v]); };
  if (check.reoriented > 0) {
    warnings.push_back(std::to_string(check.reoriented) +
                       (check.planar ? " clockwise triangles were reoriented"
                                     : " triangles were reoriented to agree with their neighbours"));
  }
  if (check.unused_vertices > 0) {
    warnings.push_back(std::to_string(check.unused_vertices) + " vertices are used by no triangle");
  }
  if (check.t_junction) {
    const TJunction& t = *check.t_junction;
    warnings.push_back("vertex " + id(t.vertex) + " lies inside boundary edge (" + id(t.from) + ", " + id(t.to) +
                       "): the mesh does not conform there (a T-junction), and was not checked for overlaps");
  }
  if (!check.overlap_unchecked.empty()) warnings.push_back(check.overlap_unchecked);
}

// Issue 13's kFlip, as a stage of run(): flips the validated mesh's interior edges in place (in whatever numbering
// run() gives it), with its adjacency, then builds again what else the later stages read of it: unless the field is
// one of the plane (read by point, whatever the triangles), the field on the new triangles. The flipped mesh needs no
// second validation: a flip keeps every vertex, boundary edge and orientation, and makes no degenerate triangle.
// `scored`: where the field is one of the plane, the quads the flips scored and left as they were, for scoring to take
// (ScoredSides; `input_triangle` the ids scoring reads too).
Status flip_stage(TriMesh& mesh, TriAdjacency& adjacency, MeshField& field, const ConvertOptions& options,
                  std::span<const Index> input_triangle, const RunControl& control, StageClock& clock,
                  ConvertResult& result, ScoredSides& scored) {
  RetriangulationContext context{options.weight, options.max_dihedral_deg, options.threads, &control};
  context.input_triangle = input_triangle;
  const bool read_by_point = std::holds_alternative<DirectionField>(field);
  Status status = flip_toward_field(mesh, adjacency, FieldView(field, mesh, options.threads), context,
                                    result.retriangulation, read_by_point ? &scored : nullptr);
  if (!status.is_ok()) return status;
  // The flips and the adjacency they patched.
  clock.lap(Stage::kRetriangulate);
  if (result.retriangulation.edges_flipped == 0) return Status::ok();  // the mesh, its adjacency and field as they were
  if (read_by_point) return Status::ok();
  status = build_field(mesh, adjacency, options.field, control, options.threads, field,
                       {options.max_dihedral_deg, &result.warnings});
  if (status.code() == StatusCode::kCancelled) return Status::cancelled("cancelled during field");
  return status;
}

// `planar_field`: a field of the plane already built for this domain (a retriangulation's first pass), read by point
// instead of building the options' field again; null: built here. `remeshed`: the mesh is remesh's (guarded smoothing
// then ends with the search of the quads still far from square, descend_on_smoothed_quads).
ConvertResult run(TriMesh input, const ConvertOptions& options, const RunControl& control, detail::Numbering numbering,
                  const DirectionField* planar_field = nullptr, bool remeshed = false) {
  ConvertResult result;
  StageClock clock(result);
  auto stop = [&](Status status) { return clock.stop(std::move(status)); };
  auto cancelled = [&](Stage stage) {
    return stop(Status::cancelled("cancelled during " + std::string(stage_name(stage))));
  };

  FaultList option_faults;
  check_options(options, option_faults);
  // A planar mesh of many triangles runs every stage in spatial order (spatial_order.hpp) and is put back in the
  // input's numbering at the end: the same result, with neighbours close in memory (pipeline_numbering.hpp). (A
  // surface runs in the input's numbering, and so does an attached field, whose values the stages read by the
  // input's vertex and triangle indices.)
  const bool ordered =
      numbering != detail::Numbering::kInput &&
      (numbering == detail::Numbering::kSpatial || input.triangles.size() >= detail::kMinTrianglesInSpatialOrder) &&
      detail::can_order(input, options.threads) && is_planar(input.vertices) &&
      options.field.source != FieldSource::kAttached;
  detail::SpatialOrder order;
  TriMesh renumbered_mesh;
  if (ordered) {
    order = detail::spatial_order(input, options.threads);
    renumbered_mesh = detail::renumbered(input, order, options.threads);
  }
  TriMesh& mesh = ordered ? renumbered_mesh : input;
  const std::span<const Index> input_triangle = order.triangles.input;
  MeshCheck check = validate_and_orient(mesh, control, options.threads);
  if (ordered && !check.status.is_ok() && check.status.code() != StatusCode::kCancelled) {
    check = validate_and_orient(input, control, options.threads);  // its faults, named in the input's numbering
  }
  if (check.status.code() == StatusCode::kCancelled) return stop(check.status);
  if (!check.status.is_ok() || !option_faults.empty()) return stop(merge(check.status, option_faults));
  add_validation_warnings(check, order.vertices.input, result.warnings);
  if (ordered)
    detail::release(input.triangles);  // the renumbered mesh has them (oriented); the rest is kept for the output
  TriAdjacency adjacency = std::move(check.adjacency);  // validation built it on the way
  const size_t input_tagged_edges = mesh.tagged_edges.size();
  std::vector<uint8_t> feature_flags;  // a surface's, per edge of the adjacency's topology (the field reads them too)
  if (!check.planar) {                 // feature edges are kept as tagged edges are
    feature_flags = feature_edge_flags(adjacency.topology, triangle_normals(mesh, options.threads),
                                       options.max_dihedral_deg, options.threads);
    const auto features = feature_edges(adjacency.topology, feature_flags);
    mesh.tagged_edges.insert(mesh.tagged_edges.end(), features.begin(), features.end());
  }
  clock.lap(Stage::kValidate);

  MeshField field;
  const SurfaceFieldContext field_context{options.max_dihedral_deg, &result.warnings,
                                          check.planar ? nullptr : &feature_flags};
  Status field_status;
  if (planar_field && check.planar) {
    field = *planar_field;
  } else if (ordered && !field_reads_points_only(options.field)) {
    // The input's own numbering (the vertices lent for the while): a planar field, read by point afterwards.
    TriMesh in_input_order;
    in_input_order.vertices = std::move(input.vertices);
    in_input_order.triangles = detail::input_triangles(mesh, order, options.threads);
    in_input_order.regions = input.regions;
    in_input_order.tagged_edges = input.tagged_edges;
    field_status = build_field(in_input_order, build_adjacency(in_input_order, options.threads), options.field, control,
                               options.threads, field, field_context);
    input.vertices = std::move(in_input_order.vertices);
  } else {
    field_status = build_field(mesh, adjacency, options.field, control, options.threads, field, field_context);
  }
  if (field_status.code() == StatusCode::kCancelled) return cancelled(Stage::kField);
  if (!field_status.is_ok()) return stop(field_status);
  ScoredSides flips_scored;  // kFlip: the quads the flips scored already
  if (options.retriangulate == Retriangulation::kFlip) {
    clock.lap(Stage::kField);
    if (Status status =
            flip_stage(mesh, adjacency, field, options, input_triangle, control, clock, result, flips_scored);
        !status.is_ok())
      return stop(std::move(status));
    // The triangulation converted, in the input's numbering: the input's vertices and tagged edges (not the
    // features added above), the flipped triangles each in the slot of the input triangle whose place it took.
    result.retriangulated.vertices = ordered ? input.vertices : mesh.vertices;
    result.retriangulated.triangles = ordered ? detail::input_triangles(mesh, order, options.threads) : mesh.triangles;
    result.retriangulated.regions = ordered ? input.regions : mesh.regions;
    const std::vector<TaggedEdge>& tagged = ordered ? input.tagged_edges : mesh.tagged_edges;
    result.retriangulated.tagged_edges.assign(tagged.begin(),
                                              tagged.begin() + static_cast<std::ptrdiff_t>(input_tagged_edges));
  }
  const FieldView field_view(field, mesh, options.threads);
  clock.lap(Stage::kField);

  // The metrics take each quad's e_g and e_d from scoring when the quads they measure are the ones scored (no
  // split or smoothing after assembly) and scoring computed both (a > 0).
  const bool post_processed = options.all_quad || options.smoothing_iterations > 0;
  const bool keep_figures = !post_processed && options.weight > 0;
  std::vector<QuadFigures> figures_by_edge;
  std::vector<Candidate> candidates;
  if (!score_candidates(mesh, adjacency, field_view, options.weight, candidates, control, options.threads,
                        options.max_dihedral_deg, input_triangle, keep_figures ? &figures_by_edge : nullptr,
                        flips_scored.empty() ? nullptr : &flips_scored))
    return cancelled(Stage::kScoring);
  flips_scored = {};
  clock.lap(Stage::kScoring);
  sort_candidates(candidates, options.threads, input_triangle);
  if (control.cancelled && control.cancelled()) return cancelled(Stage::kSorting);
  clock.lap(Stage::kSorting);
  const PairingStrategyInfo* strategy = find_pairing_strategy(options.pairing);  // check_options: never null
  PairingResult paired = strategy->run(
      {mesh, adjacency, candidates, options.repair_max_path_cost, control, options.threads, input_triangle});
  if (control.cancelled && control.cancelled()) return cancelled(Stage::kPairing);
  detail::release(candidates);
  const size_t dropped =
      paired.all_candidates ? 0 : drop_invalid_pairs(mesh, adjacency, check.planar, paired.pairing, options.threads);
  if (dropped > 0) {
    result.warnings.push_back(std::to_string(dropped) +
                              " pairs the pairing strategy made were not valid quads and were left as triangles "
                              "(a bug: please report the input)");
  }
  clock.lap(Stage::kPairing);

  const bool on_surface = !check.planar;
  QuadMesh dominant = assemble(mesh, adjacency, paired.pairing, input_triangle, options.threads);
  clock.lap(Stage::kAssembly);
  // What the metrics take from scoring and pairing, gathered while the pairing is at hand (and timed as theirs).
  std::vector<QuadFigures> scored;  // of dominant's quads
  NodeDegrees node_degrees;         // of dominant
  if (!post_processed) node_degrees = paired_node_degrees(mesh, adjacency, paired.pairing.mate);
  if (keep_figures) {
    scored = quad_figures(dominant, adjacency, figures_by_edge, options.threads);
    detail::release(figures_by_edge);
  }
  paired = {};
  clock.lap(Stage::kMetrics);
  std::vector<uint32_t> quad_position;  // of the renumbered mesh's quads in the result
  if (ordered) {
    result.mesh = detail::to_input_numbering(dominant, order, std::move(input.vertices), std::move(input.tagged_edges),
                                             options.threads, quad_position);
    order = {};                         // input_triangle is not read after this
    if (post_processed) dominant = {};  // the metrics measure the result then
  } else {
    result.mesh = std::move(dominant);
  }
  clock.lap(Stage::kAssembly);
  // A mesh off the plane: new and moved vertices are kept on the input triangles.
  if (options.all_quad) {
    result.mesh = split_to_all_quads(result.mesh, on_surface ? &mesh : nullptr, options.threads);
    if (control.cancelled && control.cancelled()) return cancelled(Stage::kSplit);
    clock.lap(Stage::kSplit);
  }
  if (options.smoothing_iterations > 0) {
    std::optional<SurfaceProjection> projection;
    std::optional<SurfaceConstraint> constraint;
    if (on_surface) {
      projection.emplace(mesh.vertices, mesh.triangles, adjacency.neighbor);
      constraint = surface_constraint(result.mesh, mesh, *projection, options.max_dihedral_deg);
    }
    if (!smooth(result.mesh, options.smoothing_iterations, options.smoothing, control,
                constraint ? &*constraint : nullptr, options.threads))
      return cancelled(Stage::kSmoothing);
    // On remesh's mesh, the quads still far from square are searched (its own points were, before the split).
    if (remeshed && options.smoothing == SmoothingMethod::kGuarded) {
      descend_on_smoothed_quads(result.mesh, field_view, control, options.threads);
      if (control.cancelled && control.cancelled()) return cancelled(Stage::kSmoothing);
    }
    clock.lap(Stage::kSmoothing);
  }
  adjacency = {};  // the metrics build the result's own edges: the peak is lower without the input's
  // Unchanged since assembly, the quads are measured in spatial order, their means summed in the result's order.
  const FromPairing known{scored, post_processed ? nullptr : &node_degrees};
  result.metrics = ordered && !post_processed
                       ? compute_metrics(dominant, field_view, options.threads, quad_position, known)
                       : compute_metrics(result.mesh, field_view, options.threads, {}, known);
  clock.lap(Stage::kMetrics);
  if (result.metrics.inverted_elements > 0) {
    const bool plain_smoothing = options.smoothing_iterations > 0 && options.smoothing == SmoothingMethod::kLaplacian;
    result.warnings.push_back(std::to_string(result.metrics.inverted_elements) +
                              " elements have a scaled Jacobian <= 0" +
                              (plain_smoothing ? " (plain Laplacian smoothing folded them; guarded smoothing does not)"
                                               : " (a bug: please report the input)"));
  }
  if (result.metrics.unmeasured_elements > 0) {
    result.warnings.push_back(std::to_string(result.metrics.unmeasured_elements) +
                              " elements could not be measured (a score is not a number: coordinates too far apart "
                              "for double precision?); the metrics leave them out");
  }
  return stop(Status::ok());
}

// Issue 13's kRemesh: validates the input and builds its field, remeshes it, and converts the result as an input of
// its own; the result carries the triangulation that was converted, both passes' times and the input's warnings.
// (kFlip is a stage of run().)
ConvertResult run_remeshed(TriMesh input, const ConvertOptions& options, const RunControl& control,
                           detail::Numbering numbering) {
  ConvertResult first;
  StageClock clock(first);
  auto stop = [&](Status status) { return clock.stop(std::move(status)); };
  FaultList option_faults;
  check_options(options, option_faults);
  MeshCheck check = validate_and_orient(input, control, options.threads);
  if (check.status.code() == StatusCode::kCancelled) return stop(check.status);
  if (!check.status.is_ok() || !option_faults.empty()) return stop(merge(check.status, option_faults));
  if (!check.planar) {
    return stop(Status::invalid(
        {{FaultKind::kBadOption, -1, "retriangulate: remesh places vertices in the plane: planar meshes only"}}, 1));
  }
  add_validation_warnings(check, {}, first.warnings);
  clock.lap(Stage::kValidate);

  MeshField field;
  const Status field_status = build_field(input, check.adjacency, options.field, control, options.threads, field,
                                          {options.max_dihedral_deg, &first.warnings});
  if (!field_status.is_ok()) return stop(field_status);
  clock.lap(Stage::kField);

  const RetriangulationContext context{options.weight, options.max_dihedral_deg, options.threads, &control};
  TriMesh retriangulated;
  const Status status = remesh_along_field(input, check.adjacency, FieldView(field, input, options.threads), context,
                                           retriangulated, first.retriangulation);
  input = {};
  check.adjacency = {};
  if (!status.is_ok()) return stop(status);
  // The field of the plane is read by point: the second pass reads it as built here, on the user's own mesh.
  const DirectionField* planar_field = std::get_if<DirectionField>(&field);
  TriMesh second_input = retriangulated;  // the result keeps the triangulation, the second pass consumes its copy
  clock.lap(Stage::kRetriangulate);
  clock.finish();  // the first pass's total; the second pass times itself

  ConvertOptions rest = options;
  rest.retriangulate = Retriangulation::kNone;
  ConvertResult result = run(std::move(second_input), rest, control, numbering, planar_field, true);
  if (!result.status.is_ok() && result.status.code() != StatusCode::kCancelled &&
      result.status.code() != StatusCode::kResourceExhausted) {
    result.status = {StatusCode::kInternal,
                     "the retriangulated mesh could not be converted (a bug: please report "
                     "the input): " +
                         result.status.message()};
  }
  for (size_t s = 0; s < kStageCount; ++s) result.stage_ms[s] += first.stage_ms[s];
  result.total_ms += first.total_ms;
  result.warnings.insert(result.warnings.begin(), first.warnings.begin(), first.warnings.end());
  result.retriangulated = std::move(retriangulated);
  result.retriangulation = first.retriangulation;
  return result;
}

}  // namespace

std::string_view stage_name(Stage stage) {
  switch (stage) {
    case Stage::kValidate:
      return "validate";
    case Stage::kAdjacency:
      return "adjacency";
    case Stage::kField:
      return "field";
    case Stage::kRetriangulate:
      return "retriangulate";
    case Stage::kScoring:
      return "scoring";
    case Stage::kSorting:
      return "sorting";
    case Stage::kPairing:
      return "pairing";
    case Stage::kAssembly:
      return "assembly";
    case Stage::kSplit:
      return "split";
    case Stage::kSmoothing:
      return "smoothing";
    case Stage::kMetrics:
      return "metrics";
  }
  return "unknown";
}

void check_options(const ConvertOptions& options, FaultList& faults) {
  if (!(options.weight >= 0 && options.weight <= 1)) {  // also rejects NaN
    faults.add(FaultKind::kBadWeight, -1, "weight: must be in [0, 1], got " + std::to_string(options.weight));
  }
  if (options.smoothing_iterations < 0 || options.smoothing_iterations > kMaxSmoothingIterations) {
    faults.add(FaultKind::kBadOption, -1,
               "smoothing_iterations: must be in [0, " + std::to_string(kMaxSmoothingIterations) + "], got " +
                   std::to_string(options.smoothing_iterations));
  }
  if (!(options.repair_max_path_cost > 0)) {  // also rejects NaN; +∞ is allowed
    faults.add(FaultKind::kBadOption, -1,
               "repair_max_path_cost: must be > 0 (or infinite), got " + std::to_string(options.repair_max_path_cost));
  }
  if (!find_pairing_strategy(options.pairing)) {
    faults.add(FaultKind::kBadOption, -1,
               "pairing: no strategy has the value " + std::to_string(static_cast<int>(options.pairing)));
  }
  if (!(options.max_dihedral_deg >= 0 && options.max_dihedral_deg <= 180)) {  // also rejects NaN
    faults.add(FaultKind::kBadOption, -1,
               "max_dihedral_deg: must be in [0, 180], got " + std::to_string(options.max_dihedral_deg));
  }
  if (options.threads < 0 || options.threads > 256) {
    faults.add(FaultKind::kBadOption, -1, "threads: must be in [0, 256], got " + std::to_string(options.threads));
  }
  check_field_options(options.field, faults);
  if (!parse_option<Retriangulation>(option_name(options.retriangulate))) {
    faults.add(FaultKind::kBadOption, -1,
               "retriangulate: no value " + std::to_string(static_cast<int>(options.retriangulate)));
  } else if (options.retriangulate != Retriangulation::kNone && options.field.source == FieldSource::kAttached &&
             (options.retriangulate == Retriangulation::kRemesh ||
              options.field.attached.at == AttachedField::At::kTriangle)) {
    faults.add(
        FaultKind::kBadOption, -1,
        "retriangulate: an attached field per " +
            std::string(options.field.attached.at == AttachedField::At::kTriangle ? "triangle" : "vertex") +
            " cannot follow the " +
            (options.retriangulate == Retriangulation::kRemesh ? "vertices remesh places" : "triangles a flip makes") +
            (options.retriangulate == Retriangulation::kFlip ? "; attach it per vertex" : ""));
  }
}

ConvertResult convert(TriMesh mesh, const ConvertOptions& options, const RunControl& control) {
  return detail::convert_numbered(std::move(mesh), options, control, detail::Numbering::kBySize);
}

ConvertResult detail::convert_numbered(TriMesh mesh, const ConvertOptions& options, const RunControl& control,
                                       Numbering numbering) {
  try {
    if (options.retriangulate == Retriangulation::kRemesh)
      return run_remeshed(std::move(mesh), options, control, numbering);
    return run(std::move(mesh), options, control, numbering);
  } catch (const std::bad_alloc&) {
    ConvertResult result;
    result.status = {StatusCode::kResourceExhausted, "out of memory while converting"};
    return result;
  } catch (const std::exception& e) {
    ConvertResult result;
    result.status = {StatusCode::kInternal, std::string("internal error: ") + e.what()};
    return result;
  } catch (...) {
    ConvertResult result;
    result.status = {StatusCode::kInternal, "internal error"};
    return result;
  }
}

}  // namespace quadify
