// Sparse user samples (§4.4, eq. 9; DirectionField::from_samples averages them on a grid).
#pragma once

#include "quadify/field/direction_field.hpp"
#include "quadify/status.hpp"

namespace quadify {

// Faults of a sample set (kBadOption, kNonFiniteSamplePoint, kNonFiniteFieldVector, kZeroFieldVector), added to
// `faults`.
void check_samples(const FieldSamples& samples, FaultList& faults);

}  // namespace quadify
