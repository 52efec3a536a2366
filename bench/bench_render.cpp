// Range likelihood evaluations (sec. 7.3.1) of the cylinder body (sec. 7.2):
//   BM_render_score_full/WxH         full render + score of a pose from scratch
//   BM_render_score_incremental/WxH  single-limb move proposals on the committed pose
//                                    (dirty-region re-render + re-score)
//   BM_render_propose/{hand,elbow,neck}  one rejected proposal moving that joint by ~3 cm
//                                    (176x144 only)
//   BM_render_project/{hand,elbow,neck}  the projection alone of those proposals
//                                    (cylinder_renderer::project_changes: the changed
//                                    parts' screen primitives and shading numbers)
//   BM_render_coverage/{forearm,upper_arm,torso}  the exact coverage alone of one part
//                                    as proposals move it, as runs (for_each_span)
//   BM_range_likelihood_change/blocks_per_row:N  the likelihood pass alone over ~4,000
//                                    pixels in rows of N 8-pixel blocks
// at 176x144 (the SR3000 of ch. 7, 47.5 deg horizontal field of view) and 320x240
// (57 deg, Kinect-like). The body stands at ~2 m; the observed frame is a slightly
// different pose rendered with 1 cm depth noise, 2% holes and a wall at 3.5 m.
// Counters: evals_per_s (rate), and for the incremental case ratio_vs_full, the
// incremental rate over the full rate measured in the same run on the same moves;
// pixels, the mean number of pixels an evaluation renders and scores (the body's hull for
// a full one, the dirty region of a single-limb proposal), measured outside the timing.
#include <articulate/body/upper_body.hpp>
#include <articulate/core/random.hpp>
#include <articulate/render/cylinder_renderer.hpp>
#include <articulate/render/incremental_evaluator.hpp>
#include <articulate/render/range_likelihood.hpp>
#include <articulate/render/row_spans.hpp>

#include <benchmark/benchmark.h>

#include <algorithm>
#include <array>
#include <chrono>
#include <cstdint>
#include <string>
#include <vector>

using namespace articulate;

namespace {
constexpr double pi = 3.14159265358979323846;

struct scene {
  pinhole_camera camera;
  range_likelihood likelihood;
  upper_body base;
  std::vector<upper_body> moves;  // single-limb moves of base
};

scene make_scene(index_t w, index_t h) {
  scene s;
  s.camera = pinhole_camera::from_horizontal_fov(w, h, (w == 176 ? 47.5 : 57.0) * pi / 180);
  random_engine g(42);
  upper_body truth;
  truth.pose = neutral_pose(truth.shape, 2.0);
  truth.pose.hand_l = truth.pose.elbow_l + Eigen::Vector3d(0.1, -0.2, -0.15);  // a raised forearm
  image<float> observed(h, w);
  render_depth(cylinder_renderer{}, truth, s.camera, view(observed));
  for (index_t i = 0; i < observed.size(); ++i) {
    if (!has_depth(observed(i))) observed(i) = 3.5f;
    observed(i) += static_cast<float>(normal(g, 0.0, 0.01));
    if (uniform01(g) < 0.02) observed(i) = 0.0f;
  }
  s.likelihood.set_frame(view(observed), s.camera);
  // The hypothesis: a few centimetres off the truth.
  s.base = truth;
  upper_body_parameters v = to_parameters(truth.pose);
  for (Eigen::Index i = 0; i < v.size(); ++i) v[i] += normal(g, 0.0, 0.02);
  s.base.pose = from_parameters(v);
  // Single-limb moves: one arm joint (elbow or hand, either side) moved by ~3 cm.
  const Eigen::Index joints[4] = {13, 16, 19, 22};
  for (int k = 0; k < 256; ++k) {
    upper_body_parameters m = to_parameters(s.base.pose);
    const Eigen::Index j = joints[uniform_index(g, 4)];
    for (Eigen::Index i = j; i < j + 3; ++i) m[i] += normal(g, 0.0, 0.03);
    upper_body b = s.base;
    b.pose = from_parameters(m);
    s.moves.push_back(b);
  }
  return s;
}

void full(benchmark::State& state, index_t w, index_t h) {
  scene s = make_scene(w, h);
  incremental_evaluator<> ev(s.camera, s.likelihood);
  std::size_t i = 0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(ev.evaluate(s.moves[i]).energy);
    i = (i + 1) % s.moves.size();
  }
  state.counters["evals_per_s"] =
      benchmark::Counter(static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
  double pixels = 0;
  for (const auto& m : s.moves) pixels += static_cast<double>(ev.evaluate(m).pixels);
  state.counters["pixels"] = pixels / static_cast<double>(s.moves.size());
}

// One MH-like step: propose a single-limb move, usually reject; every 4th is accepted
// and then undone by a (single-limb) move back to the base pose, also accepted.
template <class Evaluator>
std::size_t incremental_step(Evaluator& ev, const scene& s, std::size_t i) {
  benchmark::DoNotOptimize(ev.propose(s.moves[i % s.moves.size()]));
  if (i % 4 == 0) {
    ev.accept();
    benchmark::DoNotOptimize(ev.propose(s.base));
    ev.accept();
    return 2;
  }
  ev.reject();
  return 1;
}

void incremental(benchmark::State& state, index_t w, index_t h) {
  scene s = make_scene(w, h);
  incremental_evaluator<> ev(s.camera, s.likelihood);
  ev.reset(s.base);
  double pixels = 0;
  for (const auto& m : s.moves) {
    pixels += static_cast<double>(ev.propose_result(m).pixels);
    ev.reject();
  }
  state.counters["pixels"] = pixels / static_cast<double>(s.moves.size());
  // Full-rate reference on the same moves, in the same run.
  using clock = std::chrono::steady_clock;
  const std::size_t n_full = 2000;
  auto t0 = clock::now();
  for (std::size_t k = 0; k < n_full; ++k)
    benchmark::DoNotOptimize(ev.evaluate(s.moves[k % s.moves.size()]).energy);
  const double full_rate =
      static_cast<double>(n_full) / std::chrono::duration<double>(clock::now() - t0).count();
  std::size_t evals = 0, i = 0;
  t0 = clock::now();
  for (auto _ : state) evals += incremental_step(ev, s, i++);
  const double inc_rate =
      static_cast<double>(evals) / std::chrono::duration<double>(clock::now() - t0).count();
  state.counters["evals_per_s"] =
      benchmark::Counter(static_cast<double>(evals), benchmark::Counter::kIsRate);
  state.counters["ratio_vs_full"] = inc_rate / full_rate;
}

// The cost of one rejected proposal by what it moves, at 176x144: a hand (its forearm and
// hand square change), an elbow (upper arm, forearm) or the lower neck (head, torso, both
// upper arms: the dirty region is most of the body). The `pixels` counter is the dirty
// region's area, so time against pixels separates the per-proposal and per-pixel costs.
// 256 moves of the hand (what = 0), the elbow (1) or the lower neck (2) of the left arm
// by about 3 cm.
std::vector<upper_body> joint_moves(const scene& s, int what) {
  random_engine g(7);
  std::vector<upper_body> moves;
  for (int k = 0; k < 256; ++k) {
    upper_body b = s.base;
    Eigen::Vector3d& joint = what == 0   ? b.pose.hand_l
                             : what == 1 ? b.pose.elbow_l
                                         : b.pose.lower_neck;
    const double dx = normal(g, 0.0, 0.03), dy = normal(g, 0.0, 0.03), dz = normal(g, 0.0, 0.03);
    joint += Eigen::Vector3d(dx, dy, dz);
    moves.push_back(b);
  }
  return moves;
}

void propose_moving(benchmark::State& state, int what) {
  scene s = make_scene(176, 144);
  incremental_evaluator<> ev(s.camera, s.likelihood);
  ev.reset(s.base);
  const std::vector<upper_body> moves = joint_moves(s, what);
  double pixels = 0;
  for (const auto& m : moves) {
    pixels += static_cast<double>(ev.propose_result(m).pixels);
    ev.reject();
  }
  std::size_t i = 0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(ev.propose(moves[i++ % moves.size()]));
    ev.reject();
  }
  state.counters["pixels"] = pixels / static_cast<double>(moves.size());
}

// The projection step of those proposals alone, as the evaluator runs it: the parts whose
// inputs changed projected anew against the committed ones. Counter `changed_parts`.
void project_moving(benchmark::State& state, int what) {
  scene s = make_scene(176, 144);
  const cylinder_renderer renderer;
  const cylinder_renderer::parts_type committed = renderer.project(s.base, s.camera);
  cylinder_renderer::parts_type out = committed;
  std::array<unsigned char, body_part_count> changed{};
  const std::vector<upper_body> moves = joint_moves(s, what);
  double parts = 0;
  for (const auto& m : moves)
    parts +=
        static_cast<double>(renderer.project_changes(m, s.camera, committed, out, changed.data()));
  std::size_t i = 0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(renderer.project_changes(moves[i++ % moves.size()], s.camera,
                                                      committed, out, changed.data()));
    benchmark::ClobberMemory();
  }
  state.counters["changed_parts"] = parts / static_cast<double>(moves.size());
}

// The exact coverage (quad and cap ellipses, one run per row) of one part, collected as
// runs the way the evaluator keeps them, for the part as 256 proposals move it (the moves of
// BM_render_project: hand for the forearm, elbow for the upper arm, lower neck for the
// torso), one after another as a chain's proposals come. Counters: `rows`, the runs a part
// gives, and `pixels`, the pixels they hold (means over the moves).
void coverage_of(benchmark::State& state, body_part which) {
  scene s = make_scene(176, 144);
  const int what = which == body_part::forearm_l ? 0 : which == body_part::upper_arm_l ? 1 : 2;
  std::vector<depth_part> parts;
  for (const upper_body& m : joint_moves(s, what))
    parts.push_back(cylinder_renderer{}.project(m, s.camera)[static_cast<std::size_t>(which)]);
  struct run {
    index_t y, x0, x1;
  };
  std::vector<run> runs;
  runs.reserve(512);
  double rows = 0, pixels = 0;
  for (const depth_part& part : parts)
    cylinder_renderer::for_each_span(part, part.bounds, [&](index_t, index_t x0, index_t x1) {
      rows += 1;
      pixels += static_cast<double>(x1 - x0);
    });
  std::size_t i = 0;
  for (auto _ : state) {
    const depth_part& part = parts[i++ % parts.size()];
    runs.clear();
    cylinder_renderer::for_each_span(part, part.bounds, [&](index_t y, index_t x0, index_t x1) {
      runs.push_back(run{y, x0, x1});
    });
    benchmark::DoNotOptimize(runs.data());
    benchmark::ClobberMemory();
  }
  state.counters["rows"] = rows / static_cast<double>(parts.size());
  state.counters["pixels"] = pixels / static_cast<double>(parts.size());
}

// The likelihood pass alone (score_change against stored terms, as a proposal runs it)
// over about 4,000 pixels in rows of 1, 3 or 20 whole 8-pixel blocks: the per-pixel floor
// of the kernel (long rows) and what short rows add. items_per_second counts pixels.
void likelihood_change_rows(benchmark::State& state, index_t blocks) {
  scene s = make_scene(176, 144);
  image<float> rendered(144, 176);
  render_depth(cylinder_renderer{}, s.base, s.camera, view(rendered));
  range_likelihood::pixel_terms stored = s.likelihood.make_pixel_terms();
  (void)s.likelihood.store_terms(view(rendered), rect{0, 0, 176, 144}, stored);
  image<float> moved(144, 176);
  render_depth(cylinder_renderer{}, s.moves[0], s.camera, view(moved));
  row_spans region;
  region.reset(rect{0, 0, 176, 144});
  const index_t rows = std::min<index_t>(144, 4000 / (8 * blocks));
  for (index_t y = 0; y < rows; ++y) region.add(y, 8 * (y % 4), 8 * (y % 4 + blocks));
  for (auto _ : state)
    benchmark::DoNotOptimize(s.likelihood.score_change(stored, view(moved), region));
  state.SetItemsProcessed(state.iterations() * static_cast<std::int64_t>(region.area()));
}

const int registered = [] {
  benchmark::RegisterBenchmark("BM_render_score_full/176x144", full, 176, 144);
  benchmark::RegisterBenchmark("BM_render_score_full/320x240", full, 320, 240);
  benchmark::RegisterBenchmark("BM_render_score_incremental/176x144", incremental, 176, 144);
  benchmark::RegisterBenchmark("BM_render_score_incremental/320x240", incremental, 320, 240);
  benchmark::RegisterBenchmark("BM_render_propose/hand", propose_moving, 0);
  benchmark::RegisterBenchmark("BM_render_propose/elbow", propose_moving, 1);
  benchmark::RegisterBenchmark("BM_render_propose/neck", propose_moving, 2);
  benchmark::RegisterBenchmark("BM_render_project/hand", project_moving, 0);
  benchmark::RegisterBenchmark("BM_render_project/elbow", project_moving, 1);
  benchmark::RegisterBenchmark("BM_render_project/neck", project_moving, 2);
  benchmark::RegisterBenchmark("BM_render_coverage/forearm", coverage_of, body_part::forearm_l);
  benchmark::RegisterBenchmark("BM_render_coverage/upper_arm", coverage_of, body_part::upper_arm_l);
  benchmark::RegisterBenchmark("BM_render_coverage/torso", coverage_of, body_part::torso);
  for (const index_t blocks : {1, 3, 20})
    benchmark::RegisterBenchmark(
        ("BM_range_likelihood_change/blocks_per_row:" + std::to_string(blocks)).c_str(),
        likelihood_change_rows, blocks);
  return 0;
}();
}  // namespace

BENCHMARK_MAIN();
