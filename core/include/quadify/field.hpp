// The field module at a glance: the direction field and every way of building it.
#pragma once

#include "quadify/field/boundary.hpp"
#include "quadify/field/direction_field.hpp"
#include "quadify/field/grid.hpp"
#include "quadify/field/samples.hpp"
#include "quadify/field/triangle_locator.hpp"
