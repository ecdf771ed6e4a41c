// The service's names for the wire library's translation of a Convert call (quadify/wire/convert.hpp).
#pragma once

#include "quadify/wire/convert.hpp"
#include "quadify/wire/faults.hpp"

namespace quadify::server {

using wire::CoreRequest;
using wire::from_proto;
using wire::to_proto;

}  // namespace quadify::server
