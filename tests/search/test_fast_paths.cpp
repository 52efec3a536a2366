// The search's batch paths give bit-identical numbers and results to the one-at-a-time
// paths they replace: row-batched limb sums (score_row, score_block, exceeding_block), the
// exact P_limb bound, batched admission (admit_block), and whole searches with and without
// them.
#include <articulate/core/random.hpp>
#include <articulate/search/part_detectors.hpp>
#include <articulate/search/sequence_search.hpp>
#include <articulate/search/tree_search.hpp>
#include <articulate/search/upper_body_model.hpp>

#include "test_support.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>
#include <map>
#include <optional>
#include <utility>
#include <vector>

using namespace articulate;
using namespace articulate::search;

namespace {

image<float> random_image(random_engine& g, index_t w, index_t h) {
  image<float> img(h, w);
  for (index_t y = 0; y < h; ++y)
    for (index_t x = 0; x < w; ++x) img(y, x) = static_cast<float>(uniform(g, -1.0, 1.0));
  return img;
}

image<std::uint8_t> random_mask(random_engine& g, index_t w, index_t h, double p) {
  image<std::uint8_t> m(h, w);
  // Blobs (so some rectangles are mostly moving) plus sparse noise.
  for (index_t y = 0; y < h; ++y)
    for (index_t x = 0; x < w; ++x) m(y, x) = uniform01(g) < p * 0.2 ? 1 : 0;
  for (int b = 0; b < 4; ++b) {
    const auto cx = static_cast<index_t>(uniform_index(g, static_cast<std::uint64_t>(w)));
    const auto cy = static_cast<index_t>(uniform_index(g, static_cast<std::uint64_t>(h)));
    for (index_t y = std::max<index_t>(0, cy - 8); y < std::min(h, cy + 8); ++y)
      for (index_t x = std::max<index_t>(0, cx - 8); x < std::min(w, cx + 8); ++x) m(y, x) = 1;
  }
  return m;
}

bool same_bits(float a, float b) { return std::memcmp(&a, &b, sizeof a) == 0; }
bool same_bits(double a, double b) { return std::memcmp(&a, &b, sizeof a) == 0; }

// The colour costs seen through scorers with fewer batch paths: none (WithRow = false, the
// search scores one parent at a time with the very same bound detector) or score_row
// alone (WithRow = true, one offset per call, no score_block).
template <bool WithRow>
struct forwarding_costs {
  const per_edge_part_costs<rectangle_colour_cost>* costs;
  [[nodiscard]] float operator()(index_t j, const point2i& p, const point2i& q, float w) const {
    return (*costs)(j, p, q, w);
  }
  struct scorer {
    rectangle_colour_cost::bound b;
    [[nodiscard]] float operator()(const point2i& p, std::size_t l) const { return b(p, l); }
    void score_row(std::size_t l, const point2i& p0, index_t count, float* out,
                   std::ptrdiff_t stride) const
      requires WithRow
    {
      b.score_row(l, p0, count, out, stride);
    }
  };
  [[nodiscard]] scorer bind(index_t j, const std::vector<point2i>& offs, float w) const {
    return scorer{costs->bind(j, offs, w)};
  }
};
using unbatched_costs = forwarding_costs<false>;
using row_only_costs = forwarding_costs<true>;
static_assert(row_scorer<rectangle_colour_cost::bound> &&
              block_scorer<rectangle_colour_cost::bound>);
static_assert(!row_scorer<unbatched_costs::scorer>);
static_assert(row_scorer<row_only_costs::scorer> && !block_scorer<row_only_costs::scorer>);

// An admission without admit_block, forwarding to a sequence_admission.
struct unbatched_admission {
  const sequence_admission* a;
  [[nodiscard]] bool operator()(index_t j, const point2i& p, const point2i& q,
                                std::size_t l) const {
    return (*a)(j, p, q, l);
  }
};
static_assert(block_admission<sequence_admission>);
static_assert(location_admission<unbatched_admission> && !block_admission<unbatched_admission>);
static_assert(!block_admission<admit_all>);

void check_same(const tree_search_result& a, const tree_search_result& b) {
  REQUIRE(a.status == b.status);
  REQUIRE(a.candidates.size() == b.candidates.size());
  for (std::size_t k = 0; k < a.candidates.size(); ++k) {
    CHECK(a.candidates[k].joints == b.candidates[k].joints);
    CHECK(same_bits(a.candidates[k].score, b.candidates[k].score));
  }
  CHECK(a.psi_evals == b.psi_evals);
  CHECK(a.wprune_inputs == b.wprune_inputs);
  CHECK(a.partials_stored == b.partials_stored);
}

}  // namespace

TEST_CASE("score_row equals the one-parent scorer bit for bit (rows, columns, borders, strides)") {
  random_engine g(11);
  const index_t w = 53, h = 47;
  const auto img = random_image(g, w, h);
  const rectangle_colour_cost detector(img);
  std::vector<point2i> offs;
  for (int k = 0; k < 40; ++k)
    offs.emplace_back(static_cast<index_t>(uniform_index(g, 61)) - 30,
                      static_cast<index_t>(uniform_index(g, 61)) - 30);
  offs.emplace_back(0, 0);  // a degenerate limb
  for (const float width : {1.0f, 3.5f, 9.0f}) {
    const auto b = detector.bind(offs, width);
    for (int trial = 0; trial < 60; ++trial) {
      // Rows that start left of the image and run past its right edge, and rows above/below it.
      const point2i p0(static_cast<index_t>(uniform_index(g, 80)) - 20,
                       static_cast<index_t>(uniform_index(g, 67)) - 10);
      const auto count = static_cast<index_t>(1 + uniform_index(g, 45));
      const auto stride = static_cast<std::ptrdiff_t>(1 + uniform_index(g, 3));
      const std::size_t l = uniform_index(g, offs.size());
      std::vector<float> out(static_cast<std::size_t>(count * stride), -7.0f);
      b.score_row(l, p0, count, out.data(), stride);
      for (index_t k = 0; k < count; ++k) {
        const float ref = b(point2i(p0.x() + k, p0.y()), l);
        CHECK(same_bits(out[static_cast<std::size_t>(k * stride)], ref));
      }
    }
  }
}

TEST_CASE("the wide prefix-sum kernels equal the scalar loop bit for bit") {
  random_engine g(12);
  std::vector<double> data(4096);
  for (auto& v : data) v = uniform(g, -1e3, 1e3);
  std::vector<std::ptrdiff_t> taps;
  for (int r = 0; r < 37; ++r) {
    taps.push_back(static_cast<std::ptrdiff_t>(uniform_index(g, 2000)));
    taps.push_back(static_cast<std::ptrdiff_t>(uniform_index(g, 2000)));
  }
  constexpr index_t lanes = search::detail::row_lanes;
  // Without and with initial sums (a template derived from its base's).
  double init[lanes];
  for (auto& v : init) v = uniform(g, -1e3, 1e3);
  for (const double* from :
       {static_cast<const double*>(nullptr), static_cast<const double*>(init)}) {
    double fast[lanes], portable[lanes], tail[3][lanes], tail_sse2[3][lanes];
    search::detail::row_chunk(data.data() + 5, taps.data(), taps.size(), from, fast);
    search::detail::row_chunk_portable(data.data() + 5, taps.data(), taps.size(), from, portable);
    constexpr index_t counts[3] = {1, 11, lanes - 1};  // a lane, whole vectors and a rest, the most
    for (int c = 0; c < 3; ++c) {
      search::detail::row_tail(data.data() + 5, taps.data(), taps.size(), counts[c], from, tail[c]);
      search::detail::row_tail_body<double, 16>(data.data() + 5, taps.data(), taps.size(),
                                                counts[c], from, tail_sse2[c]);
    }
    for (index_t i = 0; i < lanes; ++i) {
      double s = from != nullptr ? from[i] : 0.0;
      for (std::size_t r = 0; r < taps.size(); r += 2)
        s += data[static_cast<std::size_t>(5 + i + taps[r])] -
             data[static_cast<std::size_t>(5 + i + taps[r + 1])];
      CHECK(same_bits(fast[i], s));
      CHECK(same_bits(portable[i], s));
      for (int c = 0; c < 3; ++c)
        if (i < counts[c]) {
          CHECK(same_bits(tail[c][i], s));
          CHECK(same_bits(tail_sse2[c][i], s));
        }
    }
  }
}

TEST_CASE("may_exceed never rejects a rectangle above the threshold, and does reject") {
  random_engine g(13);
  const index_t w = 61, h = 43;
  const auto mask = random_mask(g, w, h, 0.3);
  const limb_occupancy occ(mask);
  std::size_t rejected = 0, tried = 0;
  for (int trial = 0; trial < 200; ++trial) {
    const point2i o(static_cast<index_t>(uniform_index(g, 41)) - 20,
                    static_cast<index_t>(uniform_index(g, 41)) - 20);
    const auto t = make_limb_template(o, uniform(g, 1.0, 10.0));
    index_t n = 0;
    for (const auto& r : t.runs) n += r.dx1 - r.dx0 + 1;
    // A row of parents, inside and across the borders.
    const point2i p0(static_cast<index_t>(uniform_index(g, 90)) - 15,
                     static_cast<index_t>(uniform_index(g, 55)) - 6);
    const auto count = static_cast<index_t>(1 + uniform_index(g, 40));
    for (index_t k = 0; k < count; ++k) {
      const point2i p(p0.x() + k, p0.y());
      const double ref = occ.occupancy(t, p);
      for (const double thr : {0.0, 0.1, 0.5, 0.9}) {
        ++tried;
        if (!occ.may_exceed(t, n, p, thr)) {
          ++rejected;
          CHECK(ref <= thr);
        }
      }
    }
  }
  CHECK(rejected * 20 > tried);  // the bound does reject (else this test would prove nothing)
  CHECK(rejected < tried);
}

TEST_CASE(
    "exceeding_block sets exactly the (parent, limb) pairs whose occupancy exceeds the threshold") {
  random_engine g(18);
  const index_t w = 61, h = 43;
  const auto mask = random_mask(g, w, h, 0.3);
  const limb_occupancy occ(mask);
  std::vector<point2i> offs;
  for (int k = 0; k < 37;
       ++k)  // neighbours share sums through the plan; a repeat and a zero offset
    offs.emplace_back(static_cast<index_t>(uniform_index(g, 41)) - 20,
                      static_cast<index_t>(uniform_index(g, 41)) - 20);
  offs.push_back(offs[3]);
  offs.emplace_back(0, 0);
  const auto set = limb_templates_for({}, offs, 4.5);
  const auto c = occ.compile(*set);
  const auto L = static_cast<std::ptrdiff_t>(offs.size());
  limb_occupancy::block_scratch scratch;
  std::size_t exceeded = 0, tried = 0;
  for (const double thr :
       {-0.5, 0.0, 0.1, 0.3, 0.5, 0.9, 1.0, std::numeric_limits<double>::quiet_NaN()}) {
    std::vector<std::int64_t> enough;
    for (const auto& t : set->templates) {
      index_t n = 0;
      for (const auto& r : t.runs) n += r.dx1 - r.dx0 + 1;
      enough.push_back(n > 0 ? limb_occupancy::least_exceeding(n, thr) : 0);
    }
    for (int trial = 0; trial < 12; ++trial) {
      // Rows inside, across the borders and outside the image.
      const point2i p0(static_cast<index_t>(uniform_index(g, 90)) - 25,
                       static_cast<index_t>(uniform_index(g, 65)) - 11);
      const auto count = static_cast<index_t>(1 + uniform_index(g, 70));
      std::vector<std::uint8_t> out(static_cast<std::size_t>(count * L));
      for (auto& v : out) v = uniform01(g) < 0.1 ? 1 : 0;  // set entries stay set
      const std::vector<std::uint8_t> before = out;
      occ.exceeding_block(*set, c, enough.data(), thr, p0, count, out.data(), L, scratch);
      for (index_t k = 0; k < count; ++k)
        for (std::ptrdiff_t l = 0; l < L; ++l) {
          const auto i = static_cast<std::size_t>(k * L + l);
          const bool above = occ.occupancy(set->templates[static_cast<std::size_t>(l)],
                                           point2i(p0.x() + k, p0.y())) > thr;
          CHECK(out[i] == ((before[i] != 0 || above) ? 1 : 0));
          ++tried;
          exceeded += above ? 1 : 0;
        }
    }
  }
  CHECK(exceeded * 20 > tried);  // both answers occur often
  CHECK(exceeded * 20 < 19 * tried);
  // Bad arguments name themselves.
  std::vector<std::int64_t> enough(offs.size(), 1);
  std::vector<std::uint8_t> out(static_cast<std::size_t>(10 * L));
  const auto other = occ.compile(*limb_templates_for({}, {point2i(3, 1)}, 2.0));
  CHECK_THROWS_NAMING(occ.exceeding_block(*set, other, enough.data(), 0.5, point2i(5, 5), 10,
                                          out.data(), L, scratch),
                      "c");
  CHECK_THROWS_NAMING(
      occ.exceeding_block(*set, c, enough.data(), 0.5, point2i(5, 5), -2, out.data(), L, scratch),
      "count");
  CHECK_THROWS_NAMING(occ.exceeding_block(*set, c, enough.data(), 0.5, point2i(5, 5), 10,
                                          out.data(), L - 1, scratch),
                      "stride");
  CHECK_THROWS_NAMING(
      occ.exceeding_block(*set, c, nullptr, 0.5, point2i(5, 5), 10, out.data(), L, scratch),
      "enough");
}

TEST_CASE("limb_occupancy::least_exceeding: a count exceeds the threshold exactly from it on") {
  // Brute force over counts 0..3n: c / n > threshold (as doubles) iff c >= least_exceeding.
  for (const index_t n : {1, 2, 3, 7, 10, 97, 1421}) {
    std::vector<double> thresholds{-0.5, 0.0, 0.1, 0.5, 0.9, 1.0, 1.7};
    for (index_t c = 0; c <= n; c += std::max<index_t>(1, n / 13))
      thresholds.push_back(static_cast<double>(c) / static_cast<double>(n));  // exact boundaries
    for (const double thr : thresholds) {
      const std::int64_t least = limb_occupancy::least_exceeding(n, thr);
      for (std::int64_t c = 0; c <= 3 * n; ++c)
        CHECK((static_cast<double>(c) / static_cast<double>(n) > thr) == (c >= least));
    }
  }
  CHECK(limb_occupancy::least_exceeding(5, 1e300) == std::numeric_limits<std::int64_t>::max());
  CHECK(limb_occupancy::least_exceeding(5, std::numeric_limits<double>::quiet_NaN()) ==
        std::numeric_limits<std::int64_t>::max());
  CHECK(limb_occupancy::least_exceeding(5, -0.5) == 0);
  // n < 1 has no answer (a negative n would make the search run forever): it throws.
  CHECK_THROWS_NAMING(limb_occupancy::least_exceeding(0, 0.5), "n");
  CHECK_THROWS_NAMING(limb_occupancy::least_exceeding(-4, 0.5), "n");
}

TEST_CASE(
    "sequence_admission::admit_block equals its one-pair answers (windows, motion, locks, "
    "unbound)") {
  random_engine g(14);
  const index_t w = 90, h = 70;
  auto model = make_upper_body_model(root_locations::at(point2i(45, 12)), upper_body_options{0.25});
  const index_t n = model.tree.size();
  const auto mask = random_mask(g, w, h, 0.4);
  const limb_occupancy occ(mask);
  std::vector<tree_candidate> previous(3);
  for (auto& c : previous) {
    c.joints.resize(static_cast<std::size_t>(n));
    for (auto& p : c.joints)
      p = point2i(static_cast<index_t>(uniform_index(g, 90)),
                  static_cast<index_t>(uniform_index(g, 70)));
  }
  enum { plain, with_locks, unbound };  // unbound: windows only, bind() not called
  for (const int mode : {plain, with_locks, unbound}) {
    sequence_admission a;
    a.windows = search::detail::windows_about(previous, n, mode == unbound ? 21 : 9);
    a.motion = mode == unbound ? nullptr : &occ;
    a.threshold = 0.3;
    if (mode == with_locks) {
      a.locked.assign(static_cast<std::size_t>(n), {});
      a.locked[1] = {previous[0].joints[1], previous[2].joints[1]};
    }
    if (mode != unbound) a.bind(model);
    std::size_t admitted = 0, tried = 0;
    for (index_t j = 1; j < n; ++j) {
      const auto& offs = model.limbs[static_cast<std::size_t>(j)].offsets;
      for (int trial = 0; trial < 20; ++trial) {
        const point2i p0(static_cast<index_t>(uniform_index(g, 100)) - 10,
                         static_cast<index_t>(uniform_index(g, 70)));
        const auto count = static_cast<index_t>(1 + uniform_index(g, 60));
        std::vector<std::uint8_t> out(static_cast<std::size_t>(count) * offs.size(), 9);
        a.admit_block(j, p0, offs, count, out.data());
        for (index_t k = 0; k < count; ++k)
          for (std::size_t l = 0; l < offs.size(); ++l) {
            const point2i p(p0.x() + k, p0.y()), q = p + offs[l];
            // Where the block path falls back to pair answers (a locked joint, no bind()),
            // the oracle is the rule itself: the lock list, or the windows alone.
            const auto& locks =
                a.locked.empty() ? std::vector<point2i>{} : a.locked[static_cast<std::size_t>(j)];
            bool in_window = false;
            for (const rect& r : a.windows[static_cast<std::size_t>(j)])
              in_window = in_window || r.contains(q.x(), q.y());
            const bool yes = !locks.empty()
                                 ? std::find(locks.begin(), locks.end(), q) != locks.end()
                             : mode == unbound ? in_window
                                               : a(j, p, q, l);
            CHECK(out[static_cast<std::size_t>(k) * offs.size() + l] == (yes ? 1 : 0));
            admitted += yes ? 1 : 0;
            ++tried;
          }
      }
    }
    CHECK(admitted * 50 > tried);  // some pairs are admitted, most are not
    CHECK(admitted * 2 < tried);
  }
  // P_limb needs the rasterised limbs bind() makes: without them it throws, never reads them.
  sequence_admission a;
  a.windows = search::detail::windows_about(previous, n, 9);
  a.motion = &occ;
  const auto& offs = model.limbs[3].offsets;
  std::vector<std::uint8_t> out(4 * offs.size());
  CHECK_THROWS_NAMING(a.admit_block(3, point2i(200, 200), offs, 4, out.data()), "motion");
  CHECK_THROWS_NAMING((void)a(3, point2i(200, 200), point2i(200, 200) + offs[0], 0), "motion");
  // Bound first, the mask set afterwards: the limbs were never made, and it still throws.
  sequence_admission late;
  late.windows = search::detail::windows_about(previous, n, 9);
  late.bind(model);
  late.motion = &occ;
  CHECK_THROWS_NAMING(late.admit_block(3, point2i(200, 200), offs, 4, out.data()), "motion");
  CHECK_THROWS_NAMING((void)late(3, point2i(200, 200), point2i(200, 200) + offs[0], 0), "motion");
  // Bad arguments name themselves, before anything is written.
  sequence_admission bound;
  bound.windows = search::detail::windows_about(previous, n, 9);
  bound.motion = &occ;
  bound.bind(model);
  CHECK_THROWS_NAMING(bound.admit_block(3, point2i(20, 20), offs, -1, out.data()), "count");
  CHECK_THROWS_NAMING(bound.admit_block(-1, point2i(20, 20), offs, 4, out.data()), "j");
  CHECK_THROWS_NAMING(bound.admit_block(n, point2i(20, 20), offs, 4, out.data()), "j");
  const std::vector<point2i> fewer(offs.begin(), offs.begin() + 2);
  CHECK_THROWS_NAMING(bound.admit_block(3, point2i(20, 20), fewer, 4, out.data()), "offsets");
  CHECK_THROWS_NAMING((void)bound(3, point2i(20, 20), point2i(20, 20), offs.size()), "l");
  bound.admit_block(3, point2i(20, 20), offs, 4, out.data());  // and the good call works
}

TEST_CASE("the admission bit helpers against byte-by-byte loops") {
  random_engine g(19);
  for (int trial = 0; trial < 300; ++trial) {
    std::vector<std::uint8_t> bytes(static_cast<std::size_t>(1 + uniform_index(g, 40)) + 8);
    for (auto& b : bytes)
      b = uniform01(g) < 0.3 ? static_cast<std::uint8_t>(1 + uniform_index(g, 255)) : 0;
    for (std::size_t k = 0; k <= 8; ++k) {
      unsigned ref = 0;
      for (std::size_t i = 0; i < k; ++i) ref |= (bytes[i] != 0 ? 1u : 0u) << i;
      CHECK(search::detail::pack_bytes(bytes.data(), k) == ref);  // bytes past k ignored
    }
    // or_bits at every alignment, including across a word boundary and at the array's end.
    const std::size_t b = uniform_index(g, 3 * 64 - 8);
    const auto got = static_cast<unsigned>(uniform_index(g, 256));
    std::vector<std::uint64_t> words(3), ref_words(3);
    for (std::size_t w = 0; w < 3; ++w) words[w] = ref_words[w] = g();
    search::detail::or_bits(words.data(), b, got);
    for (std::size_t i = 0; i < 8; ++i)
      if ((got >> i) & 1u) ref_words[(b + i) / 64] |= std::uint64_t{1} << ((b + i) % 64);
    CHECK(words == ref_words);
  }
  // The last word's top bits: a set bit in it never touches the word after.
  std::vector<std::uint64_t> one(1, 0);
  search::detail::or_bits(one.data(), 60, 0x0fu);
  CHECK(one[0] == std::uint64_t{0xf} << 60);
}

namespace {
// Colour-likelihood costs of the reference model on random cost images: skin (arms,
// hands, head) and shirt (torso and upper arms, the children 2-7).
per_edge_part_costs<rectangle_colour_cost> random_colour_costs(random_engine& g, index_t w,
                                                               index_t h) {
  const auto skin = random_image(g, w, h), shirt = random_image(g, w, h);
  const rectangle_colour_cost sd(skin), hd(shirt);  // own their prefix sums
  per_edge_part_costs<rectangle_colour_cost> costs;
  costs.costs.assign(10, sd);
  for (index_t j : {2, 3, 4, 5, 6, 7}) costs.costs[static_cast<std::size_t>(j)] = hd;
  return costs;
}
}  // namespace

TEST_CASE("search_tree: batched part costs give the same result as one parent at a time") {
  random_engine g(15);
  const index_t w = 120, h = 96;
  const per_edge_part_costs<rectangle_colour_cost> costs = random_colour_costs(g, w, h);
  const unbatched_costs slow{&costs};
  const row_only_costs by_offset{&costs};
  for (const double scale : {0.2, 0.3}) {
    // Anchored root near the top (hands reach the borders), and a root rectangle.
    for (const auto& root :
         {root_locations::at(point2i(60, 8)), root_locations::in_rectangle(rect{50, 10, 9, 7})}) {
      const auto model = make_upper_body_model(root, upper_body_options{scale});
      for (const auto& o : {tree_search_options{10, 40.0 * scale}, tree_search_options{3, 0.0}}) {
        const auto fast = search_tree(model, costs, w, h, o);
        const auto ref = search_tree(model, slow, w, h, o);
        REQUIRE(fast.status == tree_search_status::ok);
        check_same(fast, ref);
        check_same(search_tree(model, by_offset, w, h, o), ref);
      }
    }
  }
}

TEST_CASE(
    "sequence frame: batched admission and costs give the same result as the pair-wise paths") {
  random_engine g(16);
  const index_t w = 120, h = 96;
  const per_edge_part_costs<rectangle_colour_cost> costs = random_colour_costs(g, w, h);
  auto model = make_upper_body_model(root_locations::at(point2i(60, 10)), upper_body_options{0.3});
  const auto previous = search_tree(model, costs, w, h, tree_search_options{10, 12.0});
  REQUIRE(previous.status == tree_search_status::ok);
  const auto mask = random_mask(g, w, h, 0.5);
  const limb_occupancy occ(mask);
  const index_t n = model.tree.size();
  // Without masks, and with masks M^i (eq. 4.2) that keep the hands and the left elbow out
  // of parts of the image (the block admission's bits then also hold children outside the
  // masks, which must get no slot and so no evaluation).
  for (const bool masked : {false, true}) {
    if (masked) {
      model.masks.assign(static_cast<std::size_t>(n), std::nullopt);
      for (index_t j : {5, 8, 9}) {
        image<std::uint8_t> m(h, w);
        for (index_t y = 0; y < h; ++y)
          for (index_t x = 0; x < w; ++x) m(y, x) = (x + 2 * y + 7 * j) % 23 < 17 ? 1 : 0;
        model.masks[static_cast<std::size_t>(j)] = m;
      }
    }
    sequence_admission a;
    a.windows = search::detail::windows_about(previous.candidates, n, 9);
    a.motion = &occ;
    a.threshold = 0.5;
    a.bind(model);
    const unbatched_admission slow_admit{&a};
    const unbatched_costs slow{&costs};
    tree_model m = model;
    m.root = root_locations::in_rectangle(rect{55, 5, 11, 11});
    const tree_search_options o{10, 12.0};
    const auto fast = search_tree(m, costs, w, h, o, a);
    const auto ref = search_tree(m, slow, w, h, o, slow_admit);
    REQUIRE(fast.status == tree_search_status::ok);
    check_same(fast, ref);
    check_same(search_tree(m, row_only_costs{&costs}, w, h, o, a), ref);
  }
}

TEST_CASE(
    "the model's shared limb templates: same results as making them per search; edits are safe") {
  random_engine g(17);
  const index_t w = 120, h = 96;
  const per_edge_part_costs<rectangle_colour_cost> costs = random_colour_costs(g, w, h);
  const auto model =
      make_upper_body_model(root_locations::at(point2i(60, 10)), upper_body_options{0.3});
  for (index_t j = 1; j < model.tree.size(); ++j) {
    const limb& lb = model.limbs[static_cast<std::size_t>(j)];
    REQUIRE(lb.cached_templates() != nullptr);  // made by make_tree_model
    REQUIRE(lb.cached_templates()->templates.size() == lb.offsets.size());
  }
  tree_model bare = model;  // no shared templates: every search makes its own
  for (auto& lb : bare.limbs) lb.templates.reset();
  const tree_search_options o{10, 12.0};
  const auto shared = search_tree(model, costs, w, h, o), own = search_tree(bare, costs, w, h, o);
  REQUIRE(shared.status == tree_search_status::ok);
  check_same(shared, own);
  const auto mask = random_mask(g, w, h, 0.5);
  const auto next = search_sequence_frame(model, costs, w, h, shared.candidates, mask);
  check_same(next, search_sequence_frame(bare, costs, w, h, shared.candidates, mask));
  // Editing a limb after make_tree_model leaves stale templates that must not be used.
  tree_model edited = model;
  const auto hand = static_cast<std::size_t>(upper_body_index(joint::hand_l));
  for (auto& o2 : edited.limbs[hand].offsets) o2 = point2i(o2.x() / 2, o2.y() / 2);
  edited.limbs[hand].width *= 1.5f;
  CHECK(edited.limbs[hand].cached_templates() == nullptr);
  tree_model rebuilt = edited;
  rebuilt.limbs[hand].templates.reset();
  check_same(search_tree(edited, costs, w, h, o), search_tree(rebuilt, costs, w, h, o));
}

TEST_CASE("sigma_threshold: integer squared distances take wprune's decisions exactly") {
  for (const double sigma :
       {0.0, 0.5, 1.0, 2.5, 3.0, 7.0710678118654755, 40.0, 40.000000001, 123.456}) {
    const auto t = search::detail::sigma_threshold(sigma);
    std::int64_t wrong = 0;
    for (std::int64_t d2 = 0; d2 < 20000; ++d2)
      wrong += (d2 < t) == (std::sqrt(static_cast<double>(d2)) < sigma) ? 0 : 1;
    CHECK(wrong == 0);
  }
  CHECK(search::detail::sigma_threshold(1e12) == std::numeric_limits<std::int64_t>::max());
}

namespace {
// The pixels of a template, or of runs along rows / columns, counted with a sign.
void add_pixels(std::map<std::pair<index_t, index_t>, int>& count, bool by_columns,
                const std::vector<limb_span>& runs, int sign) {
  for (const auto& r : runs)
    for (index_t v = r.dx0; v <= r.dx1; ++v)
      count[by_columns ? std::pair(r.dy, v) : std::pair(v, r.dy)] += sign;
}
std::vector<point2i> clustered_offsets(random_engine& g, int n) {
  std::vector<point2i> offs;
  for (int k = 0; k < n; ++k)
    offs.emplace_back(static_cast<index_t>(uniform_index(g, 41)) - 20,
                      static_cast<index_t>(uniform_index(g, 41)) - 20);
  return offs;
}
}  // namespace

TEST_CASE("plan_limb_sums: every template is its base plus its plus runs minus its minus runs") {
  random_engine g(17);
  const polar_grid hand{45.0, 95.0, 6, 0.0, 2.0 * 3.14159265358979, 32};
  for (const auto& [offs, width] :
       {std::pair(offsets(hand), 20.0), std::pair(clustered_offsets(g, 60), 5.5),
        std::pair(clustered_offsets(g, 30), 1.0)}) {
    const limb_template_set set(offs, width);
    const auto& plan = set.plan;
    REQUIRE(plan.order.size() == offs.size());
    std::vector<int> seen(offs.size(), 0);
    std::size_t derived = 0, runs = 0, planned = 0;
    for (const auto l : plan.order) {
      REQUIRE(l < offs.size());
      ++seen[l];
      const std::int32_t b = plan.base[l];
      runs += set.templates[l].runs.size();
      if (b < 0) {
        planned += set.templates[l].runs.size();
        continue;
      }
      ++derived;
      CHECK(seen[static_cast<std::size_t>(b)] == 1);  // the base is summed first
      const auto& d = plan.diff[l];
      planned += d.plus.size() + d.minus.size() + 1;
      std::map<std::pair<index_t, index_t>, int> count;
      add_pixels(count, set.templates[static_cast<std::size_t>(b)].by_columns,
                 set.templates[static_cast<std::size_t>(b)].runs, 1);
      add_pixels(count, d.by_columns, d.plus, 1);
      add_pixels(count, d.by_columns, d.minus, -1);
      std::map<std::pair<index_t, index_t>, int> want;
      add_pixels(want, set.templates[l].by_columns, set.templates[l].runs, 1);
      std::erase_if(count, [](const auto& kv) { return kv.second == 0; });
      CHECK(count == want);
      std::map<std::pair<index_t, index_t>, int> base;
      add_pixels(base, set.templates[static_cast<std::size_t>(b)].by_columns,
                 set.templates[static_cast<std::size_t>(b)].runs, 1);
      for (const auto* pixels : {&want, &base})  // the box covers both templates
        for (const auto& [p, c] : *pixels) {
          CHECK(p.first >= d.lo_x);
          CHECK(p.first <= d.hi_x);
          CHECK(p.second >= d.lo_y);
          CHECK(p.second <= d.hi_y);
        }
    }
    for (const int s : seen) CHECK(s == 1);
    CHECK(derived > 0);
    CHECK(planned < runs);
  }
  // The hands of the Fig. 4.3 model: 44 runs per rectangle, about 27 with the plan (the
  // figure the README's search section quotes).
  const limb_template_set set(offsets(hand), 20.0);
  std::size_t runs = 0, planned = 0;
  for (std::size_t l = 0; l < set.templates.size(); ++l) {
    runs += set.templates[l].runs.size();
    planned += set.plan.base[l] < 0
                   ? set.templates[l].runs.size()
                   : set.plan.diff[l].plus.size() + set.plan.diff[l].minus.size() + 1;
  }
  CHECK(static_cast<double>(runs) / 192.0 == doctest::Approx(44.4).epsilon(0.01));
  CHECK(static_cast<double>(planned) / 192.0 < 28.0);
}

TEST_CASE(
    "score_block equals the one-parent scorer bit for bit (planned sums, borders, strides, value "
    "ranges)") {
  random_engine g(19);
  const index_t w = 71, h = 52;
  const polar_grid hand{9.0, 19.0, 3, 0.0, 2.0 * 3.14159265358979, 12};
  for (const double magnitude :
       {1.0, 1e-30, 1e35}) {  // quantum 2^-14, 2^-24 (k = 24) and above 2^96
    auto img = random_image(g, w, h);
    for (index_t y = 0; y < h; ++y)
      for (index_t x = 0; x < w; ++x) img(y, x) = static_cast<float>(img(y, x) * magnitude);
    const rectangle_colour_cost detector(img);
    for (const auto& offs : {offsets(hand), clustered_offsets(g, 45)}) {
      for (const float width : {1.0f, 4.0f}) {
        const auto b = detector.bind(offs, width);
        const std::size_t L = offs.size();
        for (const bool avx2 : {false, true}) {
          allow_avx2(avx2);
          for (int trial = 0; trial < 12; ++trial) {
            const point2i p0(static_cast<index_t>(uniform_index(g, 100)) - 30,
                             static_cast<index_t>(uniform_index(g, 72)) - 10);
            const auto count = static_cast<index_t>(1 + uniform_index(g, 90));
            const auto stride = static_cast<std::ptrdiff_t>(L + uniform_index(g, 3));
            std::vector<float> out(static_cast<std::size_t>(count * stride), -7.0f);
            // Every offset, or a random half of them (bases left out on the way).
            std::vector<std::uint8_t> wanted(L, 1);
            const bool some = trial % 2 == 1;
            if (some)
              for (auto& f : wanted) f = uniform01(g) < 0.5 ? 1 : 0;
            b.score_block(p0, count, out.data(), stride, some ? wanted.data() : nullptr);
            for (index_t k = 0; k < count; ++k)
              for (std::size_t l = 0; l < static_cast<std::size_t>(stride); ++l) {
                const float got = out[static_cast<std::size_t>(k * stride) + l];
                if (l >= L)
                  CHECK(got == -7.0f);  // the stride's padding is left alone
                else if (wanted[l] != 0)
                  CHECK(same_bits(got, b(point2i(p0.x() + k, p0.y()), l)));
              }
          }
        }
        allow_avx2(true);
      }
    }
  }
}

TEST_CASE(
    "compiled(set): compile(set) made once per set and layout; a copy of a set starts afresh") {
  // (limb_template_set::derived, which also keeps the search's wprune tables per sigma)
  image<float> a(12, 20), b(12, 31);
  a.setConstant(0.25f);
  b.setConstant(0.25f);
  const fixed_row_prefix_sums sa{image_view<const float>(a)}, sb{image_view<const float>(b)};
  const row_prefix_sums exact{image_view<const float>(a)};  // same layout, other storage
  const limb_template_set set({point2i(3, 1), point2i(1, 3), point2i(-4, 2)}, 2.0);
  const auto same_taps = [](const compiled_limb_set& x, const compiled_limb_set& y) {
    const auto eq = [](const std::vector<compiled_limb>& u, const std::vector<compiled_limb>& v) {
      if (u.size() != v.size()) return false;
      for (std::size_t i = 0; i < u.size(); ++i)
        if (u[i].taps != v[i].taps || u[i].by_columns != v[i].by_columns ||
            u[i].lo_x != v[i].lo_x || u[i].hi_y != v[i].hi_y)
          return false;
      return true;
    };
    return eq(x.templates, y.templates) && eq(x.differences, y.differences);
  };
  const auto ca = sa.compiled(set);
  CHECK(sa.compiled(set) == ca);     // the same compilation, not a new one
  CHECK(exact.compiled(set) == ca);  // the layout decides, not the storage
  CHECK(same_taps(*ca, sa.compile(set)));
  const auto cb = sb.compiled(set);  // another width: other indices
  CHECK(cb != ca);
  CHECK(same_taps(*cb, sb.compile(set)));
  CHECK(!same_taps(*cb, *ca));
  limb_template_set copy = set;
  const auto nothing = [] { return compiled_limb_set{}; };
  CHECK(
      copy.derived<compiled_limb_set>({21, 20}, nothing)->templates.empty());  // nothing remembered
  CHECK(set.derived<compiled_limb_set>({21, 20}, nothing) == ca);  // the original still does
  // Another type under the same key is another entry.
  CHECK(*set.derived<int>({21, 20}, [] { return 7; }) == 7);
  CHECK(*set.derived<int>({21, 20}, [] { return 8; }) == 7);
  copy = limb_template_set({point2i(1, 1)}, 3.0);
  CHECK(sa.compiled(copy)->templates.size() == 1);
}

TEST_CASE("template_block names its bad arguments") {
  image<float> img(10, 10);
  img.setConstant(0.5f);
  const fixed_row_prefix_sums sums{image_view<const float>(img)};
  const limb_template_set set({point2i(3, 1), point2i(1, 3)}, 2.0);
  const auto c = sums.compile(set);
  std::vector<std::uint32_t> scratch(fixed_row_prefix_sums::block_scratch(set, 40));
  std::vector<float> out(80);
  CHECK_THROWS_NAMING(sums.template_block(set, c, point2i(0, 0), -1, out.data(), 2, scratch.data()),
                      "count");
  // The scorer's entry point passes it on (and allocates no scratch for it).
  const rectangle_colour_cost detector{image_view<const float>(img)};
  CHECK_THROWS_NAMING(
      detector.bind(set.offsets, 2.0f).score_block(point2i(0, 0), -3, out.data(), 2), "count");
  const limb_template_set other({point2i(3, 1)}, 2.0);
  CHECK_THROWS_NAMING(sums.template_block(set, sums.compile(other), point2i(0, 0), 40, out.data(),
                                          2, scratch.data()),
                      "c");
  // template_block_sums, its first half, checks the same arguments under its own name.
  CHECK_THROWS_NAMING(sums.template_block_sums(set, c, point2i(0, 0), -1, scratch.data()), "count");
  CHECK_THROWS_NAMING(
      sums.template_block_sums(set, sums.compile(other), point2i(0, 0), 40, scratch.data()), "c");
  sums.template_block(set, c, point2i(0, 0), 40, out.data(), 2, scratch.data());
  CHECK(out[0] == static_cast<float>(sums.template_sum(set.templates[0], point2i(0, 0))));
  CHECK(out[1] == static_cast<float>(sums.template_sum(set.templates[1], point2i(0, 0))));
  CHECK(out[0] > 0.0f);
}

TEST_CASE("for_each_set_bit visits exactly the set bits of a range, in order") {
  random_engine g(23);
  std::vector<std::uint64_t> words(7);
  for (int trial = 0; trial < 300; ++trial) {
    for (auto& w : words)
      w = (static_cast<std::uint64_t>(uniform_index(g, 1u << 31)) << 33) ^
          uniform_index(g, 1u << 31);
    const std::size_t a = uniform_index(g, 7 * 64 + 1), b = uniform_index(g, 7 * 64 + 1);
    const std::size_t begin = std::min(a, b), end = std::max(a, b);
    std::vector<std::size_t> got, want;
    search::detail::for_each_set_bit(words.data(), begin, end,
                                     [&](std::size_t bit) { got.push_back(bit); });
    for (std::size_t bit = begin; bit < end; ++bit)
      if ((words[bit >> 6] >> (bit & 63)) & 1u) want.push_back(bit);
    CHECK(got == want);
  }
}

TEST_CASE(
    "plan_limb_sums and score_block on degenerate sets: none, empty rectangles, repeated offsets") {
  CHECK(plan_limb_sums({}).order.empty());
  random_engine g(29);
  const auto img = random_image(g, 30, 20);
  const rectangle_colour_cost detector(img);
  // Width 0.05 leaves some rectangles without a pixel centre; repeated offsets have equal
  // rectangles (a difference of no runs).
  const std::vector<point2i> offs{point2i(0, 0), point2i(0, 0),   point2i(4, 1), point2i(4, 1),
                                  point2i(0, 5), point2i(-3, -3), point2i(1, 0), point2i(2, 7)};
  for (const float width : {0.05f, 1.0f, 3.0f}) {
    const limb_template_set set(offs, width);
    REQUIRE(set.plan.order.size() == offs.size());
    const auto b = detector.bind(offs, width);
    std::vector<float> out(40 * offs.size());
    b.score_block(point2i(-5, 7), 40, out.data(), static_cast<std::ptrdiff_t>(offs.size()));
    for (index_t k = 0; k < 40; ++k)
      for (std::size_t l = 0; l < offs.size(); ++l)
        CHECK(
            same_bits(out[static_cast<std::size_t>(k) * offs.size() + l], b(point2i(k - 5, 7), l)));
  }
}
