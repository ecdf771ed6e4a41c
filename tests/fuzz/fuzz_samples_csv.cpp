// libFuzzer target: the samples CSV of `--field samples:FILE.csv` (lines x,y,dx,dy, or x,y,z,dx,dy,dz on surfaces).
#include <cmath>

#include "field_spec.hpp"
#include "fuzz_support.hpp"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using quadify::fuzz::require;
  quadify::FieldSamples samples;
  std::string error;
  if (!quadify::client::parse_samples_csv(quadify::fuzz::as_text(data, size), "fuzz.csv", samples, error)) {
    require(error.rfind("fuzz.csv", 0) == 0, "the error does not name the file: " + error);
    return 0;
  }
  require(!samples.points.empty() && samples.points.size() == samples.directions.size(), "samples without pairs");
  for (size_t i = 0; i < samples.points.size(); ++i) {
    require(samples.point3(i).allFinite() && samples.direction3(i).allFinite(), "a non-finite sample");
    // In space a direction may lie along z alone: (0, 0, 1) is a direction, (0, 0, 0) is not.
    require(samples.direction3(i) != quadify::Point3::Zero(), "a zero direction");
  }
  return 0;
}
