#pragma once
// Deprecated: include <articulate/search/location_admission.hpp> (the admission policies);
// the top-down pass is internal (detail/reach.hpp).

#include <articulate/search/detail/reach.hpp>
#include <articulate/search/location_admission.hpp>
