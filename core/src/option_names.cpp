#include "quadify/option_names.hpp"

#include <array>

namespace quadify {
namespace {

constexpr std::array<OptionName<SmoothingMethod>, 2> kSmoothing{{
    {"guarded", SmoothingMethod::kGuarded},
    {"laplacian", SmoothingMethod::kLaplacian},
}};

constexpr std::array<OptionName<Averaging>, 2> kAveraging{{
    {"cross", Averaging::kCross},
    {"paper", Averaging::kPaper},
}};

constexpr std::array<OptionName<FieldSource>, 7> kFieldSource{{
    {"boundary", FieldSource::kBoundary},
    {"samples", FieldSource::kSamples},
    {"grid", FieldSource::kGrid},
    {"boundary-idw", FieldSource::kBoundaryIdw},
    {"boundary-laplace", FieldSource::kBoundaryLaplace},
    {"attached", FieldSource::kAttached},
    {"direction", FieldSource::kDirection},
}};

constexpr std::array<OptionName<numerical::LinearSolver>, 4> kLinearSolver{{
    {"multigrid", numerical::LinearSolver::kMultigrid},
    {"cholesky", numerical::LinearSolver::kCholesky},
    {"cg", numerical::LinearSolver::kConjugateGradient},
    {"cg-diagonal", numerical::LinearSolver::kConjugateGradientDiagonal},
}};

constexpr std::array<OptionName<AttachedField::At>, 2> kAttachedAt{{
    {"vertex", AttachedField::At::kVertex},
    {"triangle", AttachedField::At::kTriangle},
}};

constexpr std::array<OptionName<AttachedField::Kind>, 2> kAttachedKind{{
    {"vector", AttachedField::Kind::kVector},
    {"tensor", AttachedField::Kind::kTensor},
}};

constexpr std::array<OptionName<Retriangulation>, 3> kRetriangulation{{
    {"none", Retriangulation::kNone},
    {"flip", Retriangulation::kFlip},
    {"remesh", Retriangulation::kRemesh},
}};

}  // namespace

// option_names<PairingStrategy>() is defined in pairing_strategy.cpp, beside the strategy table it reads.
template <>
std::string_view option_title<PairingStrategy>() {
  return "pairing";
}

template <>
std::span<const OptionName<SmoothingMethod>> option_names() {
  return kSmoothing;
}
template <>
std::string_view option_title<SmoothingMethod>() {
  return "smoothing";
}

template <>
std::span<const OptionName<Retriangulation>> option_names() {
  return kRetriangulation;
}
template <>
std::string_view option_title<Retriangulation>() {
  return "retriangulate";
}

template <>
std::span<const OptionName<Averaging>> option_names() {
  return kAveraging;
}
template <>
std::string_view option_title<Averaging>() {
  return "averaging";
}

template <>
std::span<const OptionName<FieldSource>> option_names() {
  return kFieldSource;
}
template <>
std::string_view option_title<FieldSource>() {
  return "field source";
}

template <>
std::span<const OptionName<numerical::LinearSolver>> option_names() {
  return kLinearSolver;
}
template <>
std::string_view option_title<numerical::LinearSolver>() {
  return "solver";
}

template <>
std::span<const OptionName<AttachedField::At>> option_names() {
  return kAttachedAt;
}
template <>
std::string_view option_title<AttachedField::At>() {
  return "attached field location";
}

template <>
std::span<const OptionName<AttachedField::Kind>> option_names() {
  return kAttachedKind;
}
template <>
std::string_view option_title<AttachedField::Kind>() {
  return "attached field kind";
}

}  // namespace quadify
