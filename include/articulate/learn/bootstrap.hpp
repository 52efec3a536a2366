#pragma once
// Detector training with bootstrapping (thesis Fig. 5.2, sec. 5.4.1, 5.5).
//
// Fig. 5.2: the candidate set xi starts with the search's candidates for a joint tree
// without detectors (the thesis: 20 per image, at least 30 px apart); the labelled set is
// built from annotations and xi (training_set.hpp); real AdaBoost learns the saliency; the
// search is run again with the learned detectors and its (mostly false) optima are added
// to xi; repeat. Two iterations were used (sec. 5.6.1).
//
// Training units (sec. 5.5): part-based training learns each limb (one joint pair)
// separately, with the feature pool restricted to that pair and the label decided by its
// two joints; branch-based training does the same per branch (each arm; head-neck-pelvis),
// so features distribute freely along the branch and the negatives are false combinations
// of joints. Either way the result is one part detector per joint pair (eq. 5.1).
//
// The search is a policy: a candidate_generator is called as
//   generate(image, unit, detectors) -> std::vector<std::vector<point2d>>
// with the unit being trained and the current detectors of that unit's pairs (empty in the
// first iteration: "a joint tree with no detectors"). It is expected to prune the tree to
// the unit (sec. 5.5.1) and to return distinct candidates (the ch. 4 search with M = 20,
// 30 px apart); the learner does not care how they are found.

#include <articulate/core/coordinates.hpp>
#include <articulate/core/error.hpp>
#include <articulate/core/execution.hpp>
#include <articulate/core/progress.hpp>
#include <articulate/learn/adaboost.hpp>
#include <articulate/learn/bin_edges.hpp>
#include <articulate/learn/feature_maps.hpp>
#include <articulate/learn/part_detector.hpp>
#include <articulate/learn/pose_feature_pool.hpp>
#include <articulate/learn/training_set.hpp>

#include <algorithm>
#include <concepts>
#include <cstddef>
#include <span>
#include <string>
#include <vector>

namespace articulate {

/// What is trained at once: the joint pairs of one limb (part-based, sec. 5.5.1) or of one
/// branch (branch-based, sec. 5.5.2).
struct training_unit {
  std::vector<joint_pair> pairs;
  /// The joints of the unit's pairs (the ones that decide a sample's label), ascending.
  [[nodiscard]] std::vector<index_t> joints() const {
    std::vector<index_t> j;
    for (const auto& p : pairs) {
      j.push_back(p.parent);
      j.push_back(p.child);
    }
    std::sort(j.begin(), j.end());
    j.erase(std::unique(j.begin(), j.end()), j.end());
    return j;
  }
};

/// Part-based training: one unit per joint pair (sec. 5.5.1).
[[nodiscard]] inline std::vector<training_unit> part_units(std::span<const joint_pair> pairs) {
  std::vector<training_unit> out;
  for (const auto& p : pairs) out.push_back(training_unit{{p}});
  return out;
}

/// The search as the bootstrapping sees it (see the file comment).
template <class G>
concept candidate_generator = requires(const G& g, std::size_t image, const training_unit& unit,
                                       std::span<const part_detector> detectors) {
  { g(image, unit, detectors) } -> std::convertible_to<std::vector<std::vector<point2d>>>;
};

struct bootstrap_options {
  /// Training iterations of Fig. 5.2: default 2 (the thesis' two, sec. 5.6.1), range
  /// [1, inf).
  std::size_t iterations = 2;
  boost_options boost{};           ///< per unit; 40 rounds = "at most 40 features" (sec. 5.6.1)
  training_set_options samples{};  ///< labelling and jitter of sec. 5.4.1
};

/// Diagnostics of one unit in one iteration.
struct bootstrap_round {
  std::size_t iteration = 0;
  std::size_t unit = 0;
  std::size_t candidates = 0;  ///< size of xi for the unit after this iteration's search
  std::size_t samples = 0;     ///< labelled samples trained on
  std::size_t positives = 0;
  boost_status status = boost_status::completed;
  double training_error = 0.0;
};

struct bootstrap_result {
  std::vector<part_detector> detectors;  ///< one per pair of every unit, in unit order
  std::vector<bootstrap_round> rounds;
};

/// Trains detectors for `units` by Fig. 5.2. `truths[k]` annotates image k whose maps are
/// `images[k]`; `pool` is the feature pool (features off the unit's pairs are ignored for
/// it). Throws naming "images" (count differs from truths), "units" (empty, or a unit
/// without pairs), "options" (0 iterations), plus whatever build_training_set,
/// pose_feature_pool and train_adaboost throw. Progress: stage "bootstrap", one step per
/// unit per iteration.
template <candidate_generator Generator, class Engine, bin_edge_policy Bins = quantile_bins,
          execution_policy Execution = sequential_execution>
[[nodiscard]] bootstrap_result bootstrap_train(
    std::span<const std::vector<point2d>> truths, std::span<const feature_maps> images,
    std::span<const training_unit> units, std::span<const pair_feature> pool,
    const Generator& generate, const bootstrap_options& options, Engine& engine,
    const progress_callback& progress = {}, const Bins& bins = {},
    const Execution& execution = {}) {
  constexpr std::string_view where = "articulate::bootstrap_train";
  require(
      images.size() == truths.size(), where, "images",
      "must hold one feature-map set per annotated image (" + std::to_string(truths.size()) + ")",
      images.size());
  require(!units.empty(), where, "units", "must hold at least one training unit", units.size());
  for (const auto& u : units)
    require(!u.pairs.empty(), where, "units", "must each have at least one joint pair",
            u.pairs.size());
  require(options.iterations >= 1, where, "options", "iterations must be >= 1", options.iterations);

  // Each unit's slice of the pool (sec. 5.5.1: features between the unit's pairs only).
  std::vector<std::vector<pair_feature>> unit_features(units.size());
  for (std::size_t u = 0; u < units.size(); ++u) {
    for (const auto& f : pool)
      if (std::find(units[u].pairs.begin(), units[u].pairs.end(), f.pair) != units[u].pairs.end())
        unit_features[u].push_back(f);
    require(!unit_features[u].empty(), where, "pool", "must have features on every unit's pairs",
            u);
  }

  bootstrap_result result;
  std::vector<std::vector<pose_sample>> xi(units.size());
  std::vector<std::vector<part_detector>> current(units.size());
  const std::size_t steps = options.iterations * units.size();
  for (std::size_t it = 0; it < options.iterations; ++it) {
    for (std::size_t u = 0; u < units.size(); ++u) {
      const training_unit& unit = units[u];
      // Search with the current detectors; accumulate the candidates in xi (sec. 5.4.1).
      for (std::size_t k = 0; k < truths.size(); ++k) {
        const std::vector<std::vector<point2d>> found =
            generate(k, unit, std::span<const part_detector>(current[u]));
        for (const auto& c : found) xi[u].push_back(pose_sample{k, c});
      }
      const std::vector<index_t> joints = unit.joints();
      const labelled_samples set = build_training_set(truths, std::span<const pose_sample>(xi[u]),
                                                      joints, options.samples, engine);
      const std::vector<pair_feature>& features = unit_features[u];
      bootstrap_round diag{
          it, u, xi[u].size(), set.samples.size(), set.positives(), boost_status::completed, 0.0};
      std::vector<part_detector> trained;
      if (diag.positives == 0 || diag.positives == diag.samples) {
        // Nothing to separate yet (e.g. every candidate coincides with the truth):
        // keep the previous detectors, report it in the diagnostics.
        trained = current[u];
        if (trained.empty())
          for (const auto& p : unit.pairs) trained.push_back(part_detector{p, {}, {}});
        diag.status = boost_status::converged;
      } else {
        const pose_feature_pool fp(features, set.samples, images);
        const boost_result r = train_adaboost(fp, set.labels, options.boost, bins, execution);
        diag.status = r.status;
        diag.training_error = r.training_error.empty() ? 0.0 : r.training_error.back();
        trained = split_by_pair(r.model, features, unit.pairs);
      }
      current[u] = std::move(trained);
      result.rounds.push_back(diag);
      report(progress, "bootstrap", it * units.size() + u + 1, steps);
    }
  }
  for (auto& d : current)
    for (auto& p : d) result.detectors.push_back(std::move(p));
  return result;
}

}  // namespace articulate
