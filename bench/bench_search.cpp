// Benchmarks of the joint-tree candidate search (thesis ch. 4) on a synthetic 640x480
// image: a stick figure of shirt- and skin-coloured limb rectangles on textured clutter.
#include <articulate/core/random.hpp>
#include <articulate/search/part_detectors.hpp>
#include <articulate/search/sequence_search.hpp>

#include <articulate/search/tree_search.hpp>
#include <articulate/search/upper_body_model.hpp>

#include <benchmark/benchmark.h>

#include <array>
#include <cmath>
#include <vector>

using namespace articulate;
using namespace articulate::search;

namespace {

struct rgbf {
  float r, g, b;
};
constexpr rgbf skin{0.85f, 0.62f, 0.50f}, shirt{0.15f, 0.30f, 0.75f};

// Truth joint positions (model indices) of the drawn figure, shifted by (dx, dy) and with
// the left hand moved by (hx, hy) (a fast gesture).
std::vector<point2i> truth(index_t dx = 0, index_t dy = 0, index_t hx = 0, index_t hy = 0) {
  std::vector<point2i> t(10);
  auto set = [&](joint j, index_t x, index_t y) {
    t[static_cast<std::size_t>(upper_body_index(j))] = point2i(x + dx, y + dy);
  };
  set(joint::top_head, 320, 96);
  set(joint::lower_neck, 320, 156);
  set(joint::pelvis, 320, 312);
  set(joint::shoulder_l, 360, 168);
  set(joint::shoulder_r, 280, 168);
  set(joint::elbow_l, 412, 232);
  set(joint::elbow_r, 236, 244);
  set(joint::hand_l, 470 + hx, 184 + hy);
  set(joint::hand_r, 212, 324);
  t[0] = t[static_cast<std::size_t>(upper_body_index(joint::top_head))];
  return t;
}

struct scene {
  image<float> skin_cost, shirt_cost;
};

scene draw(const std::vector<point2i>& x, std::uint64_t seed) {
  const index_t w = 640, h = 480;
  std::vector<rgbf> px(static_cast<std::size_t>(w * h));
  random_engine g(seed);
  // Clutter: 16x16 blocks of random colours plus pixel noise.
  std::vector<rgbf> blocks(static_cast<std::size_t>((w / 16) * (h / 16)));
  for (auto& b : blocks)
    b = {static_cast<float>(uniform01(g)), static_cast<float>(uniform01(g)),
         static_cast<float>(uniform01(g))};
  for (index_t y = 0; y < h; ++y)
    for (index_t xx = 0; xx < w; ++xx) {
      rgbf c = blocks[static_cast<std::size_t>((y / 16) * (w / 16) + xx / 16)];
      c.r += static_cast<float>(normal(g, 0.0, 0.05));
      c.g += static_cast<float>(normal(g, 0.0, 0.05));
      c.b += static_cast<float>(normal(g, 0.0, 0.05));
      px[static_cast<std::size_t>(y * w + xx)] = c;
    }
  auto limb_fill = [&](joint a, joint b, double width, rgbf c) {
    const point2d pa = x[static_cast<std::size_t>(upper_body_index(a))].cast<double>();
    const point2d pb = x[static_cast<std::size_t>(upper_body_index(b))].cast<double>();
    for_each_limb_span(pa, pb, width, w, h, [&](index_t y, index_t x0, index_t x1) {
      for (index_t xx = x0; xx <= x1; ++xx) px[static_cast<std::size_t>(y * w + xx)] = c;
    });
  };
  limb_fill(joint::lower_neck, joint::pelvis, 80, shirt);
  limb_fill(joint::lower_neck, joint::shoulder_l, 20, shirt);
  limb_fill(joint::lower_neck, joint::shoulder_r, 20, shirt);
  limb_fill(joint::shoulder_l, joint::elbow_l, 26, shirt);
  limb_fill(joint::shoulder_r, joint::elbow_r, 26, shirt);
  limb_fill(joint::elbow_l, joint::hand_l, 20, skin);
  limb_fill(joint::elbow_r, joint::hand_r, 20, skin);
  limb_fill(joint::top_head, joint::lower_neck, 40, skin);
  scene s{image<float>(h, w), image<float>(h, w)};
  auto cost = [](const rgbf& c, const rgbf& t) {
    const float d = std::sqrt((c.r - t.r) * (c.r - t.r) + (c.g - t.g) * (c.g - t.g) +
                              (c.b - t.b) * (c.b - t.b));
    return std::clamp(d / 0.2f - 1.0f, -1.0f, 1.0f);  // -log likelihood ratio, clipped
  };
  for (index_t y = 0; y < h; ++y)
    for (index_t xx = 0; xx < w; ++xx) {
      const rgbf& c = px[static_cast<std::size_t>(y * w + xx)];
      s.skin_cost(y, xx) = cost(c, skin);
      s.shirt_cost(y, xx) = cost(c, shirt);
    }
  return s;
}

struct problem {
  scene sc;
  image<float> zero;
  rectangle_colour_cost skin_d, shirt_d, zero_d;
  per_edge_part_costs<rectangle_colour_cost> costs;
  explicit problem(scene s)
      : sc(std::move(s)),
        zero(image<float>::Zero(480, 640)),
        skin_d(sc.skin_cost),
        shirt_d(sc.shirt_cost),
        zero_d(zero) {
    costs.costs.assign(10, zero_d);
    for (joint j : {joint::lower_neck, joint::hand_l, joint::hand_r})
      costs.costs[static_cast<std::size_t>(upper_body_index(j))] = skin_d;
    for (joint j :
         {joint::pelvis, joint::shoulder_l, joint::shoulder_r, joint::elbow_l, joint::elbow_r})
      costs.costs[static_cast<std::size_t>(upper_body_index(j))] = shirt_d;
  }
};

double rank_error(const std::vector<tree_candidate>& c, const std::vector<point2i>& t,
                  std::size_t rank) {
  double best = 1e9;
  for (std::size_t k = 0; k < std::min(rank, c.size()); ++k) {
    double e = 0.0;
    for (std::size_t j = 1; j < t.size(); ++j) e += (c[k].joints[j] - t[j]).cast<double>().norm();
    best = std::min(best, e / static_cast<double>(t.size() - 1));
  }
  return best;
}

tree_model reference_model(const upper_body_options& o = {}) {
  // Root: the rough head location (as from a face detector, sec. 4.8), 8 px off the truth.
  return make_upper_body_model(root_locations::at(point2i(328, 90)), o);
}

void BM_search_single_image(benchmark::State& state) {
  const problem pb(draw(truth(), 7));
  const auto model = reference_model();
  tree_search_result r;
  for (auto _ : state) {
    r = search_tree(model, pb.costs, 640, 480, tree_search_options{});
    benchmark::DoNotOptimize(r.candidates.data());
  }
  state.counters["psi_evals"] = static_cast<double>(r.psi_evals);
  state.counters["wprune_inputs"] = static_cast<double>(r.wprune_inputs);
  state.counters["table_MB"] = static_cast<double>(r.table_bytes) / 1e6;
  state.counters["rank5_err_px"] = rank_error(r.candidates, truth(), 5);
  state.counters["rank1_err_px"] = rank_error(r.candidates, truth(), 1);
}
BENCHMARK(BM_search_single_image)
    ->Name("BM_search_single_image/640x480")
    ->Unit(benchmark::kMillisecond);

// Building the Fig. 4.3 model: rasterising every limb rectangle and planning its sums
// (limb_sum_plan.hpp), done once per model.
void BM_search_make_model(benchmark::State& state) {
  for (auto _ : state) {
    const auto model = reference_model();
    benchmark::DoNotOptimize(model.limbs.data());
  }
}
BENCHMARK(BM_search_make_model)->Unit(benchmark::kMillisecond);

// Frame-difference mask (eq. 4.10, L = 2) from the per-pixel cost images of three frames.
image<std::uint8_t> motion_mask(const scene& n, const scene& n1, const scene& n2) {
  image<std::uint8_t> m(480, 640);
  for (index_t y = 0; y < 480; ++y)
    for (index_t x = 0; x < 640; ++x) {
      auto changed = [&](const scene& a, const scene& b) {
        return std::abs(a.skin_cost(y, x) - b.skin_cost(y, x)) +
                   std::abs(a.shirt_cost(y, x) - b.shirt_cost(y, x)) >
               0.2f;
      };
      m(y, x) = changed(n, n1) && changed(n, n2) ? 1 : 0;
    }
  return m;
}

// A tracked frame: the figure moved 3 px right and 2 px down since the previous frame and the
// left hand jumped 40 px down (a fast gesture the windows alone cannot follow).
void BM_search_sequence_frame(benchmark::State& state) {
  const auto t_prev = truth(), t_now = truth(3, 2, -3, 38);
  const scene s0 = draw(truth(-3, -2), 7), s1 = draw(t_prev, 7);
  const problem prev_pb(draw(t_prev, 7)), pb(draw(t_now, 7));
  const auto model = reference_model();
  const auto previous = search_tree(model, prev_pb.costs, 640, 480, tree_search_options{});
  const auto mask = motion_mask(pb.sc, s1, s0);
  sequence_options o;  // W = 30, P_limb > 1/2 (sec. 4.8)
  using j = joint;
  o.first_stage = {0, upper_body_index(j::top_head), upper_body_index(j::lower_neck),
                   upper_body_index(j::pelvis)};
  tree_search_result r;
  for (auto _ : state) {
    r = search_sequence_frame(model, pb.costs, 640, 480, previous.candidates, mask, o);
    benchmark::DoNotOptimize(r.candidates.data());
  }
  state.counters["psi_evals"] = static_cast<double>(r.psi_evals);
  state.counters["wprune_inputs"] = static_cast<double>(r.wprune_inputs);
  state.counters["table_MB"] = static_cast<double>(r.table_bytes) / 1e6;
  state.counters["rank5_err_px"] = rank_error(r.candidates, t_now, 5);
  state.counters["rank1_err_px"] = rank_error(r.candidates, t_now, 1);
  // The same frame searched from scratch, for the equal-error comparison.
  const auto full = search_tree(model, pb.costs, 640, 480, tree_search_options{});
  state.counters["full_rank5_err_px"] = rank_error(full.candidates, t_now, 5);
  o.first_stage.clear();
  const auto windows_only =
      search_sequence_frame(model, pb.costs, 640, 480, previous.candidates, {}, o);
  state.counters["windows_only_rank5_err_px"] = rank_error(windows_only.candidates, t_now, 5);
}
BENCHMARK(BM_search_sequence_frame)
    ->Name("BM_search_sequence_frame/640x480")
    ->Unit(benchmark::kMillisecond);

// The part-cost kernel alone (eq. 4.8 over the hand rectangles): every hand offset for a
// row of 192 elbow pixels, one parent at a time (arg 0), batched per offset (arg 1), or all
// offsets of the row at once as the search does (arg 2: score_block, summed by the
// templates' plan).
void BM_search_part_cost_row(benchmark::State& state) {
  const problem pb(draw(truth(), 7));
  const auto model = reference_model();
  const auto hand = static_cast<std::size_t>(upper_body_index(joint::hand_l));
  const auto& offs = model.limbs[hand].offsets;
  const auto b = pb.skin_d.bind(offs, model.limbs[hand].width);
  std::vector<float> out(192 * offs.size());
  const bool batched = state.range(0) != 0;
  for (auto _ : state) {
    if (state.range(0) == 2) {
      b.score_block(point2i(316, 232), 192, out.data(), static_cast<std::ptrdiff_t>(offs.size()));
      benchmark::DoNotOptimize(out.data());
      continue;
    }
    for (std::size_t l = 0; l < offs.size(); ++l) {
      if (batched) {
        b.score_row(l, point2i(316, 232), 192, out.data() + l,
                    static_cast<std::ptrdiff_t>(offs.size()));
      } else {
        for (index_t k = 0; k < 192; ++k)
          out[static_cast<std::size_t>(k) * offs.size() + l] = b(point2i(316 + k, 232), l);
      }
    }
    benchmark::DoNotOptimize(out.data());
  }
  state.SetItemsProcessed(state.iterations() * static_cast<std::int64_t>(192 * offs.size()));
}
BENCHMARK(BM_search_part_cost_row)->Arg(0)->Arg(1)->Arg(2)->Unit(benchmark::kMicrosecond);

void BM_search_growth_m(benchmark::State& state) {
  const problem pb(draw(truth(), 7));
  const auto model = reference_model();
  for (auto _ : state) {
    auto r = search_tree(model, pb.costs, 640, 480, tree_search_options{state.range(0), 40.0});
    benchmark::DoNotOptimize(r.candidates.data());
  }
  state.SetComplexityN(state.range(0));
}
BENCHMARK(BM_search_growth_m)
    ->Arg(1)
    ->Arg(2)
    ->Arg(5)
    ->Arg(10)
    ->Arg(20)
    ->Complexity()
    ->Unit(benchmark::kMillisecond);

void BM_search_growth_r(benchmark::State& state) {
  // |R| of the hands and elbows scaled by the number of angles.
  const problem pb(draw(truth(), 7));
  upper_body_options o;
  o.hand_angles = state.range(0);
  o.elbow_angles = std::max<index_t>(2, state.range(0) * 20 / 32);
  const auto model = reference_model(o);
  for (auto _ : state) {
    auto r = search_tree(model, pb.costs, 640, 480, tree_search_options{});
    benchmark::DoNotOptimize(r.candidates.data());
  }
  state.SetComplexityN(state.range(0) * 6);
}
BENCHMARK(BM_search_growth_r)
    ->Arg(8)
    ->Arg(16)
    ->Arg(32)
    ->Arg(64)
    ->Complexity()
    ->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
