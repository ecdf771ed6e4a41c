// Kept for the callers outside the core (client/): the harmonic field now lives in the field module.
#pragma once

#include "quadify/field/harmonic.hpp"
