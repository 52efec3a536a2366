#pragma once
// Training-sample construction (thesis sec. 5.4.1, eq. 5.10-5.11, Fig. 5.2).
//
// Samples are image-pose pairs. Positives are the annotations; the candidates the search
// returned (the set xi) are split by distance to the truth: a candidate is positive if
// every joint that matters is within 10 px of its annotated position, negative otherwise.
// Every sample then gets jittered copies X' = X + dX with each joint displaced uniformly
// in [-10, 10]^2 (eq. 5.10-5.11), compensating the discretised relative positions of the
// search; since negatives far outnumber positives, further jittered positives are added
// until the two sets are about equal in size. "Joints that matter" are all joints for
// full-tree training, those of one limb or branch for part/branch training (sec. 5.5).

#include <articulate/core/coordinates.hpp>
#include <articulate/core/error.hpp>
#include <articulate/core/random.hpp>
#include <articulate/learn/pose_feature_pool.hpp>

#include <cmath>
#include <cstddef>
#include <span>
#include <string>
#include <vector>

namespace articulate {

/// Numbers of sec. 5.4.1.
struct training_set_options {
  /// A sample is positive if every joint is this close to the truth: pixels, default 10
  /// (sec. 5.4.1), range [0, inf).
  double positive_tolerance = 10.0;
  /// Displacements uniform in [-jitter, jitter]^2 (eq. 5.11): pixels, default 10, range
  /// [0, inf).
  double jitter = 10.0;
  /// Jittered copies of every sample (eq. 5.10): count, default 1, range [0, inf). Not
  /// given in the thesis.
  std::size_t jitter_copies = 1;
  /// Add jittered positives until #pos ~ #neg (sec. 5.4.1): default true.
  bool balance = true;
};

/// A labelled set for train_adaboost via pose_feature_pool.
struct labelled_samples {
  std::vector<pose_sample> samples;
  std::vector<int> labels;  ///< +1 / -1
  [[nodiscard]] std::size_t positives() const {
    std::size_t n = 0;
    for (int l : labels) n += l > 0 ? 1u : 0u;
    return n;
  }
};

/// True when every joint in `joints` (all joints if empty) of `candidate` lies within
/// `tolerance` pixels of `truth` (sec. 5.4.1). Assumes both hold those joints.
[[nodiscard]] inline bool is_positive(std::span<const point2d> candidate,
                                      std::span<const point2d> truth,
                                      std::span<const index_t> joints, double tolerance) {
  const auto close = [&](std::size_t j) { return (candidate[j] - truth[j]).norm() <= tolerance; };
  if (joints.empty()) {
    for (std::size_t j = 0; j < candidate.size(); ++j)
      if (!close(j)) return false;
    return true;
  }
  for (index_t j : joints)
    if (!close(static_cast<std::size_t>(j))) return false;
  return true;
}

/// X + dX with every joint displaced uniformly in [-amplitude, amplitude]^2 (eq. 5.11).
template <class Engine>
[[nodiscard]] std::vector<point2d> jitter_pose(std::span<const point2d> pose, double amplitude,
                                               Engine& engine) {
  std::vector<point2d> out(pose.begin(), pose.end());
  for (auto& p : out) {
    const double dx = uniform(engine, -amplitude, amplitude);
    const double dy = uniform(engine, -amplitude, amplitude);
    p += point2d(dx, dy);
  }
  return out;
}

/// Builds the labelled set of sec. 5.4.1 from the annotations `truths` (one pose per
/// image; truths[k] belongs to image k) and the candidate set `xi` (samples whose
/// `image` indexes `truths`). `joints` selects the joints that decide the label (empty =
/// all). Order: truths, candidates, jittered copies, balancing positives; deterministic
/// for a given engine state. Throws naming "truths" (empty, NaN), "xi" (bad image index,
/// joint count differs from its truth) or "options" (negative or non-finite numbers).
template <class Engine>
[[nodiscard]] labelled_samples build_training_set(std::span<const std::vector<point2d>> truths,
                                                  std::span<const pose_sample> xi,
                                                  std::span<const index_t> joints,
                                                  const training_set_options& options,
                                                  Engine& engine) {
  constexpr std::string_view where = "articulate::build_training_set";
  require(!truths.empty(), where, "truths", "must hold at least one annotated image",
          truths.size());
  require(std::isfinite(options.positive_tolerance) && options.positive_tolerance >= 0, where,
          "options", "positive_tolerance must be finite and >= 0", options.positive_tolerance);
  require(std::isfinite(options.jitter) && options.jitter >= 0, where, "options",
          "jitter must be finite and >= 0", options.jitter);
  for (const auto& t : truths)
    for (const auto& p : t)
      require(std::isfinite(p.x()) && std::isfinite(p.y()), where, "truths",
              "must have finite joint positions", p.x());
  for (const auto& s : xi) {
    require(s.image < truths.size(), where, "xi", "must refer to an annotated image", s.image);
    require(s.joints.size() == truths[s.image].size(), where, "xi",
            "must have as many joints as the truth of its image", s.joints.size());
  }
  for (index_t j : joints)
    for (const auto& t : truths)
      require(j >= 0 && static_cast<std::size_t>(j) < t.size(), where, "joints",
              "must index joints of the poses", j);

  labelled_samples out;
  for (std::size_t k = 0; k < truths.size(); ++k) {
    out.samples.push_back(pose_sample{k, truths[k]});
    out.labels.push_back(1);
  }
  for (const auto& s : xi) {
    out.samples.push_back(s);
    out.labels.push_back(
        is_positive(s.joints, truths[s.image], joints, options.positive_tolerance) ? 1 : -1);
  }
  // Jittered copies (eq. 5.10). A jittered copy keeps its parent's label: the jitter is
  // what the search's discretisation could have produced for the same configuration.
  const std::size_t base = out.samples.size();
  for (std::size_t c = 0; c < options.jitter_copies; ++c)
    for (std::size_t i = 0; i < base; ++i) {
      out.samples.push_back(pose_sample{
          out.samples[i].image,
          jitter_pose(std::span<const point2d>(out.samples[i].joints), options.jitter, engine)});
      out.labels.push_back(out.labels[i]);
    }
  if (options.balance) {
    std::vector<std::size_t> positive_index;
    for (std::size_t i = 0; i < base; ++i)
      if (out.labels[i] > 0) positive_index.push_back(i);
    std::size_t pos = out.positives();
    const std::size_t neg = out.samples.size() - pos;
    for (std::size_t k = 0; pos < neg && !positive_index.empty(); ++k, ++pos) {
      const std::size_t i = positive_index[k % positive_index.size()];
      out.samples.push_back(pose_sample{
          out.samples[i].image,
          jitter_pose(std::span<const point2d>(out.samples[i].joints), options.jitter, engine)});
      out.labels.push_back(1);
    }
  }
  return out;
}

}  // namespace articulate
