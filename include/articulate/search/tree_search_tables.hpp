#pragma once
// Deprecated: internal to search_tree; include <articulate/search/tree_search.hpp>.

#include <articulate/search/detail/tree_search_tables.hpp>
