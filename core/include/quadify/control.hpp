// Cancellation and progress, injected by the caller and polled in every long loop of the core.
#pragma once

#include <cstddef>
#include <functional>
#include <string_view>

namespace quadify {

enum class Stage {
  kValidate,   // includes building the adjacency, which validation needs
  kAdjacency,  // the adjacency alone, where it is built apart from validation (reported as 0 by convert)
  kField,
  kRetriangulate,  // issue 13's flip or remesh (retriangulate.hpp); 0 when not asked for
  kScoring,
  kSorting,
  kPairing,
  kAssembly,
  kSplit,
  kSmoothing,
  kMetrics,
};
constexpr size_t kStageCount = 11;
std::string_view stage_name(Stage stage);

struct RunControl {
  std::function<bool()> cancelled;                       // true: stop soon; may be called from several threads
  std::function<void(Stage, double fraction)> progress;  // fraction of the stage done, in [0, 1]; caller's thread

  // Called every kPollInterval iterations by long loops; returns false once the caller asked to stop.
  static constexpr size_t kPollInterval = 1u << 14;
  bool keep_going(Stage stage, size_t done, size_t total) const {
    if (progress && total > 0) progress(stage, static_cast<double>(done) / static_cast<double>(total));
    return !(cancelled && cancelled());
  }
};

}  // namespace quadify
