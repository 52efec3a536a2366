#pragma once
// Deprecated: include <articulate/search/row_prefix_sums.hpp> (the prefix sums and limb
// rectangle sums this header held; the names are unchanged).

#include <articulate/search/row_prefix_sums.hpp>
