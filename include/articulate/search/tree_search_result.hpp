#pragma once
// The options and results of the bottom-up top-M search (search_tree, tree_search.hpp;
// thesis sec. 4.5-4.6).

#include <articulate/core/coordinates.hpp>

#include <cstddef>
#include <vector>

namespace articulate::search {

struct tree_search_options {
  index_t m = 10;       ///< M, candidates kept per sub-tree and pixel and returned (sec. 4.6)
  double sigma = 40.0;  ///< minimum diff between kept candidates, pixels (sec. 4.6)
};

/// One full configuration: a position per joint (indexed by joint) and its Psi.
struct tree_candidate {
  std::vector<point2i> joints;
  double score = 0.0;
};

enum class tree_search_status {
  ok,           ///< at least one candidate returned
  no_candidate  ///< no admissible configuration (empty root set, everything masked or outside)
};

struct tree_search_result {
  std::vector<tree_candidate> candidates;  ///< best first, pairwise diff >= sigma, <= M
  tree_search_status status = tree_search_status::no_candidate;
  std::size_t psi_evals =
      0;  ///< part costs used (the F(N) / beta terms; batches also score unused pixels)
  std::size_t wprune_inputs = 0;    ///< candidates generated for wprune, summed over calls
  std::size_t partials_stored = 0;  ///< partial configurations kept in the tables
  std::size_t table_bytes = 0;      ///< peak bytes of the partial tables and index maps
};

}  // namespace articulate::search
