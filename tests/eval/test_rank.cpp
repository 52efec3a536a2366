// Rank-N error (sec. 4.6) on hand-made candidate lists.
#include <articulate/eval/rank.hpp>

#include "eval_fixtures.hpp"
#include "test_support.hpp"

#include <vector>

using namespace eval_test;

TEST_CASE("rank_n_error: the smallest error among the first N candidates") {
  const frame_joints t = truth_pose();
  // Mean image errors of the candidates: 10, 5 (incomplete -> never chosen), 7, 2, 2.
  std::vector<frame_joints> c = {moved(t, 6, 8), moved(t, 3, 4), moved(t, 0, 7), moved(t, 2, 0),
                                 moved(t, 0, 2)};
  c[1][0].u = qnan;
  const std::span<const frame_joints> list(c);
  auto r = rank_n_error(list, t, 1);
  CHECK(r.found());
  CHECK(r.error == doctest::Approx(10.0));
  CHECK(r.best == 0);
  CHECK(rank_n_error(list, t, 2).error ==
        doctest::Approx(10.0));  // the incomplete one does not count
  CHECK(rank_n_error(list, t, 3).error == doctest::Approx(7.0));
  r = rank_n_error(list, t, 5);
  CHECK(r.error == doctest::Approx(2.0));
  CHECK(r.best == 3);  // ties go to the better-ranked candidate
  CHECK(rank_n_error(list, t, 100).error == doctest::Approx(2.0));  // N beyond the list
  // Monotone: more candidates never increase the error (brute force over all N).
  double previous = std::numeric_limits<double>::infinity();
  for (std::size_t n = 1; n <= c.size(); ++n) {
    const double e = rank_n_error(list, t, n).error;
    CHECK(e <= previous);
    previous = e;
  }
}

TEST_CASE("rank_n_error: no usable candidate is a status, not a number") {
  const frame_joints t = truth_pose();
  const auto empty = rank_n_error(std::span<const frame_joints>(), t, 3);
  CHECK_FALSE(empty.found());
  CHECK(empty.status == rank_status::no_candidate);
  const std::vector<frame_joints> none = {frame_joints{}};
  CHECK_FALSE(rank_n_error(std::span<const frame_joints>(none), t, 1).found());
  CHECK_THROWS_NAMING(rank_n_error(std::span<const frame_joints>(none), t, 0), "n");
}

TEST_CASE("rank_n_error with the 3-D metric (sec. 6.5) can pick another candidate") {
  const frame_joints t = truth_pose();
  const pinhole_camera camera{100, 100, 0, 0, 176, 144};
  // Candidate 0: 1 px off in the image but 0.5 m too deep; candidate 1: 4 px off, exact depth.
  const std::vector<frame_joints> c = {moved(t, 1, 0, 0.5), moved(t, 4, 0)};
  const std::span<const frame_joints> list(c);
  CHECK(rank_n_error(list, t, 2).best == 0);
  const auto r = rank_n_error(list, t, 2, mean_world_error{camera});
  CHECK(r.best == 1);
  // 4 px at depth z with f = 100 is 0.04 z metres; mean over joints of z = 2.4 m.
  CHECK(r.error == doctest::Approx(0.04 * 2.4));
}

TEST_CASE("rank_curve: per-rank means over frames, frames without candidates counted") {
  pose_sequence truth;
  candidate_sequence cands;
  truth[0] = truth_pose();
  truth[1] = truth_pose(5);
  truth[2] = truth_pose(9);
  cands[0] = {moved(truth[0], 0, 6), moved(truth[0], 0, 2)};  // rank1 6, rank2 2
  cands[1] = {moved(truth[1], 4, 0)};                         // rank1 4, rank2 4
  // frame 2: no candidates at all -> a failure at every rank
  const auto r = rank_curve(cands, truth, 3);
  REQUIRE(r.by_rank.size() == 3);
  CHECK(r.frames == 3);
  CHECK(*r.by_rank[0].mean() == doctest::Approx(5.0));
  CHECK(*r.by_rank[1].mean() == doctest::Approx(3.0));
  CHECK(*r.by_rank[2].mean() == doctest::Approx(3.0));
  CHECK(r.failures == std::vector<std::size_t>{1, 1, 1});
  // Oracle: rank_curve agrees with rank_n_error frame by frame.
  const double r2 = (rank_n_error(std::span<const frame_joints>(cands[0]), truth[0], 2).error +
                     rank_n_error(std::span<const frame_joints>(cands[1]), truth[1], 2).error) /
                    2;
  CHECK(*r.by_rank[1].mean() == doctest::Approx(r2));
  CHECK_THROWS_NAMING(rank_curve(cands, truth, 0), "max_rank");
  CHECK_THROWS_NAMING(rank_curve(cands, pose_sequence{}, 2), "truth");
}
