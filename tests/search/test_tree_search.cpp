// Bottom-up top-M search (sec. 4.5) against exhaustive enumeration on tiny trees.
#include <articulate/core/random.hpp>
#include <articulate/search/detail/tree_search_tables.hpp>
#include <articulate/search/tree_search.hpp>

#include "test_support.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <functional>
#include <limits>
#include <map>
#include <vector>

using namespace articulate;
using namespace articulate::search;

namespace {

// A deterministic pseudo-random part cost: a hash of (child, parent, child position).
struct hashed_cost {
  std::uint64_t seed = 1;
  std::uint64_t levels = 1000;  // distinct values, 0 to 9.99
  float operator()(index_t j, const point2i& p, const point2i& q, float w) const {
    std::uint64_t h = seed ^ (static_cast<std::uint64_t>(j) * 0x9E3779B97F4A7C15ull);
    for (index_t v : {p.x(), p.y(), q.x(), q.y()}) {
      h ^= static_cast<std::uint64_t>(v + 1000) + 0x9E3779B97F4A7C15ull + (h << 6) + (h >> 2);
      h *= 0xBF58476D1CE4E5B9ull;
    }
    return static_cast<float>((h >> 40) % levels) * (10.0f / static_cast<float>(levels)) + 0.0f * w;
  }
};

struct tiny_problem {
  tree_model model;
  index_t width = 10, height = 9;
};

// A random tree of `joints` joints with |R| in 4..9 offsets within +-reach, in a width x
// height image, the root anywhere in `roots`.
// chain: joint j's parent is j - 1 (deep trees: large tables under single partials).
tiny_problem make_tree(std::uint64_t seed, index_t joints, index_t width, index_t height,
                       rect roots, index_t reach, bool chain = false) {
  random_engine g(seed);
  std::vector<std::string> names;
  std::vector<index_t> parents;
  for (index_t j = 0; j < joints; ++j) {
    std::string name = "j";  // not "j" + to_string(j): GCC 12 -Wrestrict false positive (PR 105329)
    name += std::to_string(j);
    names.push_back(name);
    parents.push_back(j == 0 ? no_parent
                      : chain
                          ? j - 1
                          : static_cast<index_t>(uniform_index(g, static_cast<std::uint64_t>(j))));
  }
  std::vector<limb> limbs(static_cast<std::size_t>(joints));
  for (index_t j = 1; j < joints; ++j) {
    const auto r = 4 + static_cast<index_t>(uniform_index(g, 6));  // |R| in 4..9
    std::vector<point2i> offs;
    while (static_cast<index_t>(offs.size()) < r) {
      const auto side = static_cast<std::uint64_t>(2 * reach + 1);
      point2i o(static_cast<index_t>(uniform_index(g, side)) - reach,
                static_cast<index_t>(uniform_index(g, side)) - reach);
      if (std::find(offs.begin(), offs.end(), o) == offs.end()) offs.push_back(o);
    }
    limbs[static_cast<std::size_t>(j)] = limb{offs, 3.0f};
  }
  tiny_problem t;
  t.model = make_tree_model(joint_tree(names, parents), limbs, root_locations::in_rectangle(roots));
  t.width = width;
  t.height = height;
  return t;
}

tiny_problem make_tiny(std::uint64_t seed, index_t joints) {
  return make_tree(seed, joints, 10, 9, rect{2, 2, 3, 3}, 4);
}

// Every configuration reachable from the root set, with its Psi.
void enumerate(const tiny_problem& t, const std::function<void(const std::vector<point2i>&)>& f) {
  const auto& tree = t.model.tree;
  std::vector<point2i> pos(static_cast<std::size_t>(tree.size()));
  const auto& order = tree.pre_order();
  std::function<void(std::size_t)> rec = [&](std::size_t k) {
    if (k == order.size()) {
      f(pos);
      return;
    }
    const index_t j = order[k];
    for (const auto& o : t.model.limbs[static_cast<std::size_t>(j)].offsets) {
      pos[static_cast<std::size_t>(j)] = pos[static_cast<std::size_t>(tree.parent(j))] + o;
      rec(k + 1);
    }
  };
  for (const auto& r : root_pixels(t.model.root, t.width, t.height)) {
    pos[static_cast<std::size_t>(tree.root())] = r;
    rec(1);
  }
}

}  // namespace

TEST_CASE("search_tree with M = 1 returns the exhaustive optimum of Psi") {
  for (std::uint64_t seed = 1; seed <= 12; ++seed) {
    const auto t = make_tiny(seed, 3 + static_cast<index_t>(seed % 3));
    const hashed_cost cost{seed};
    double best = std::numeric_limits<double>::infinity();
    enumerate(t, [&](const std::vector<point2i>& x) {
      best = std::min(best, fitness(t.model, cost, x, t.width, t.height));
    });
    const auto r = search_tree(t.model, cost, t.width, t.height, tree_search_options{1, 40.0});
    REQUIRE(r.status == tree_search_status::ok);
    REQUIRE(r.candidates.size() == 1);
    CHECK(r.candidates[0].score == doctest::Approx(best).epsilon(1e-5));
    CHECK(fitness(t.model, cost, r.candidates[0].joints, t.width, t.height) ==
          doctest::Approx(best).epsilon(1e-5));
    CHECK(r.psi_evals > 0);
  }
}

TEST_CASE("search_tree top-M: sorted, pairwise distinct by sigma, scores equal Psi") {
  for (std::uint64_t seed = 20; seed < 30; ++seed) {
    const auto t = make_tiny(seed, 3 + static_cast<index_t>(seed % 3));
    const hashed_cost cost{seed};
    const double sigma = 2.5;
    const auto r = search_tree(t.model, cost, t.width, t.height, tree_search_options{5, sigma});
    REQUIRE(r.status == tree_search_status::ok);
    CHECK(r.candidates.size() <= 5);
    CHECK(r.candidates.size() >= 2);
    for (std::size_t a = 0; a < r.candidates.size(); ++a) {
      CHECK(fitness(t.model, cost, r.candidates[a].joints, t.width, t.height) ==
            doctest::Approx(r.candidates[a].score).epsilon(1e-5));
      if (a > 0) CHECK(r.candidates[a - 1].score <= r.candidates[a].score);
      for (std::size_t b = 0; b < a; ++b)
        CHECK(max_joint_distance(r.candidates[a].joints, r.candidates[b].joints) >= sigma);
    }
    // The best candidate is still the global optimum (wprune always keeps the best first).
    double best = std::numeric_limits<double>::infinity();
    enumerate(t, [&](const std::vector<point2i>& x) {
      best = std::min(best, fitness(t.model, cost, x, t.width, t.height));
    });
    CHECK(r.candidates[0].score == doctest::Approx(best).epsilon(1e-5));
  }
}

TEST_CASE("search_tree: sigma = 0 and huge M returns the exhaustive ranking of the best ones") {
  // With sigma = 0 nothing is pruned as a near-duplicate except exact duplicates (diff 0 <
  // 0 is false), so each sub-tree list is the true M best: the top-M equals enumeration.
  const auto t = make_tiny(7, 4);
  const hashed_cost cost{7};
  std::vector<double> all;
  enumerate(t, [&](const std::vector<point2i>& x) {
    const double f = fitness(t.model, cost, x, t.width, t.height);
    if (std::isfinite(f)) all.push_back(f);
  });
  std::sort(all.begin(), all.end());
  const auto r = search_tree(t.model, cost, t.width, t.height, tree_search_options{8, 0.0});
  REQUIRE(r.candidates.size() == 8);
  for (std::size_t k = 0; k < 8; ++k)
    CHECK(r.candidates[k].score == doctest::Approx(all[k]).epsilon(1e-5));
}

TEST_CASE("search_tree: masks and empty root sets") {
  auto t = make_tiny(3, 3);
  const hashed_cost cost{3};
  // Forbid joint 1 everywhere except column 5: every returned candidate obeys it.
  t.model.masks.assign(3, std::nullopt);
  image<std::uint8_t> m = image<std::uint8_t>::Zero(t.height, t.width);
  m.col(5).setOnes();
  t.model.masks[1] = m;
  const auto r = search_tree(t.model, cost, t.width, t.height, tree_search_options{3, 1.0});
  for (const auto& c : r.candidates) CHECK(c.joints[1].x() == 5);
  t.model.root = root_locations::in_rectangle(rect{100, 100, 3, 3});
  const auto e = search_tree(t.model, cost, t.width, t.height);
  CHECK(e.status == tree_search_status::no_candidate);
  CHECK(e.candidates.empty());
}

TEST_CASE("search_tree: bad input names the problem") {
  auto t = make_tiny(5, 4);
  const hashed_cost cost{5};
  CHECK_THROWS_NAMING(search_tree(t.model, cost, t.width, t.height, tree_search_options{0, 40.0}),
                      "m");
  CHECK_THROWS_NAMING(search_tree(t.model, cost, t.width, t.height, tree_search_options{5, -1.0}),
                      "sigma");
  CHECK_THROWS_NAMING(search_tree(t.model, cost, 0, t.height), "width");
  auto empty_r = t.model;
  empty_r.limbs[1].offsets.clear();
  CHECK_THROWS_NAMING(search_tree(empty_r, cost, t.width, t.height), "offsets");
  auto bad_w = t.model;
  bad_w.limbs[2].width = 0.0f;
  CHECK_THROWS_NAMING(search_tree(bad_w, cost, t.width, t.height), "width");
  bad_w.limbs[2].width = -3.0f;
  CHECK_THROWS_NAMING(search_tree(bad_w, cost, t.width, t.height), "width");
  auto bad_mask = t.model;
  bad_mask.masks.assign(4, std::nullopt);
  bad_mask.masks[2] = image<std::uint8_t>::Ones(t.height + 1, t.width);
  CHECK_THROWS_NAMING(search_tree(bad_mask, cost, t.width, t.height), "masks");
  auto bad_root = t.model;
  bad_root.root = root_locations::in_mask(image<std::uint8_t>::Ones(3, 3));
  CHECK_THROWS_NAMING(search_tree(bad_root, cost, t.width, t.height), "root");
  auto bad_limbs = t.model;
  bad_limbs.limbs.pop_back();
  CHECK_THROWS_NAMING(search_tree(bad_limbs, cost, t.width, t.height), "limbs");
}

TEST_CASE("joint_tree: validation names the problem") {
  CHECK_THROWS_NAMING(joint_tree({"a", "b", "c"}, {no_parent, 2, 1}), "parents");  // cycle b<->c
  CHECK_THROWS_NAMING(joint_tree({"a", "b"}, {no_parent, no_parent}), "parents");  // two roots
  CHECK_THROWS_NAMING(joint_tree({"a", "b"}, {1, 0}), "parents");                  // no root
  CHECK_THROWS_NAMING(joint_tree({"a", "b"}, {no_parent, 5}), "parents");          // out of range
  CHECK_THROWS_NAMING(joint_tree({"a", "b"}, {no_parent, 1}), "parents");          // self loop
  CHECK_THROWS_NAMING(joint_tree({"a", "a"}, {no_parent, 0}), "names");
  CHECK_THROWS_NAMING(joint_tree({"a"}, {no_parent, 0}), "parents");
  CHECK_THROWS_NAMING(joint_tree({}, {}), "names");
  try {
    (void)joint_tree({"a", "b", "c"}, {no_parent, 2, 1});
  } catch (const invalid_argument& e) {
    CHECK(std::string(e.what()).find("cycle") != std::string::npos);
  }
  const joint_tree t({"r", "a", "b", "c"}, {no_parent, 0, 0, 1});
  CHECK(t.root() == 0);
  CHECK(t.children(0) == std::vector<index_t>{1, 2});
  CHECK(t.post_order().back() == 0);
  CHECK(t.find("c") == 3);
  // Children before parents in post order.
  std::vector<index_t> at(4);
  for (std::size_t k = 0; k < 4; ++k)
    at[static_cast<std::size_t>(t.post_order()[k])] = static_cast<index_t>(k);
  for (index_t j = 1; j < 4; ++j)
    CHECK(at[static_cast<std::size_t>(j)] < at[static_cast<std::size_t>(t.parent(j))]);
}

TEST_CASE("location sets: grids and root sets") {
  const auto r = offsets(rect_grid{-4, -2, 9, 5, 4});
  CHECK(r.size() == 3 * 2);
  CHECK(r.front() == point2i(-4, -2));
  const auto p = offsets(polar_grid{10.0, 60.0, 6, 0.0, 2.0 * std::numbers::pi, 32});
  CHECK(p.size() == 6 * 32);
  const auto e = offsets(polar_grid{10.0, 60.0, 6, 0.0, std::numbers::pi / 2.0, 20});
  for (const auto& o : e) {
    CHECK(o.x() >= 0);
    CHECK(o.y() >= 0);
  }
  CHECK_THROWS_NAMING(offsets(rect_grid{0, 0, 4, 4, 0}), "step");
  CHECK_THROWS_NAMING(offsets(rect_grid{0, 0, 0, 4, 1}), "width");
  CHECK_THROWS_NAMING(offsets(polar_grid{10.0, 5.0, 6, 0.0, 1.0, 3}), "max_length");
  CHECK_THROWS_NAMING(offsets(polar_grid{10.0, 20.0, 0, 0.0, 1.0, 3}), "lengths");
  CHECK(root_pixels(root_locations::at(point2i(3, 4)), 10, 10).size() == 1);
  CHECK(root_pixels(root_locations::at(point2i(30, 4)), 10, 10).empty());
  CHECK(root_pixels(root_locations::in_rectangle(rect{-2, -2, 4, 4}), 10, 10).size() == 4);
  image<std::uint8_t> m = image<std::uint8_t>::Zero(10, 10);
  m(2, 3) = 1;
  const auto mp = root_pixels(root_locations::in_mask(m), 10, 10);
  REQUIRE(mp.size() == 1);
  CHECK(mp[0] == point2i(3, 2));
}

static_assert(part_cost_set<hashed_cost>);
static_assert(part_cost_set<same_part_cost<zero_part_cost>>);
static_assert(!part_cost_set<zero_part_cost>);
static_assert(part_cost<zero_part_cost>);
static_assert(!part_cost<hashed_cost>);
static_assert(location_admission<admit_all>);
static_assert(!location_admission<int>);

namespace {

// Sec. 4.5 written out plainly, as the oracle of the fast search: for every joint and
// pixel, the partial list starts as {the pixel, score 0}; each child in turn is fused by
// forming every (partial, child offset, child rank) candidate with score partial + (part
// cost + child score), ordering them by (score, offset, rank, partial) and keeping, best
// first, those >= sigma (over the joints fused so far) from every kept one, M at most. The
// root's lists are then pruned together in (score, pixel, rank) order. The same float
// additions in the same order as search_tree, so results must agree bit for bit.
struct partial {
  float score;
  std::vector<point2i> pos;
};

std::vector<tree_candidate> plain_search(const tiny_problem& t, const hashed_cost& cost,
                                         std::size_t m, double sigma) {
  const auto& tree = t.model.tree;
  const auto n = static_cast<std::size_t>(tree.size());
  const std::int64_t too_close = search::detail::sigma_threshold(sigma);
  const rect img{0, 0, t.width, t.height};
  std::map<std::pair<index_t, std::pair<index_t, index_t>>, std::vector<partial>> memo;
  auto diff_small = [&](const partial& a, const partial& b, const std::vector<index_t>& joints) {
    std::int64_t d2 = 0;
    for (index_t j : joints) {
      const point2i d = a.pos[static_cast<std::size_t>(j)] - b.pos[static_cast<std::size_t>(j)];
      d2 = std::max<std::int64_t>(d2, d.x() * d.x() + d.y() * d.y());
    }
    return d2 < too_close;
  };
  std::function<const std::vector<partial>&(index_t, const point2i&)> list =
      [&](index_t j, const point2i& q) -> const std::vector<partial>& {
    const auto key = std::make_pair(j, std::make_pair(q.x(), q.y()));
    if (auto it = memo.find(key); it != memo.end()) return it->second;
    std::vector<partial> cur{partial{0.0f, std::vector<point2i>(n, q)}};
    std::vector<index_t> fused{j};
    for (index_t c : tree.children(j)) {
      struct cand {
        float score;
        std::size_t l, r, a;
      };
      std::vector<cand> all;
      const auto& offs = t.model.limbs[static_cast<std::size_t>(c)].offsets;
      const float w = t.model.limbs[static_cast<std::size_t>(c)].width;
      for (std::size_t l = 0; l < offs.size(); ++l) {
        const point2i qc = q + offs[l];
        if (!img.contains(qc.x(), qc.y())) continue;
        const float pc = cost(c, q, qc, w);
        if (!(pc < std::numeric_limits<float>::infinity())) continue;
        const auto& child = list(c, qc);
        for (std::size_t r = 0; r < child.size(); ++r)
          for (std::size_t a = 0; a < cur.size(); ++a)
            all.push_back({cur[a].score + (pc + child[r].score), l, r, a});
      }
      std::vector<index_t> sub;
      std::function<void(index_t)> collect = [&](index_t u) {
        sub.push_back(u);
        for (index_t v : tree.children(u)) collect(v);
      };
      collect(c);
      fused.insert(fused.end(), sub.begin(), sub.end());
      std::sort(all.begin(), all.end(), [](const cand& a, const cand& b) {
        if (a.score != b.score) return a.score < b.score;
        if (a.l != b.l) return a.l < b.l;
        if (a.r != b.r) return a.r < b.r;
        return a.a < b.a;
      });
      std::vector<partial> next;
      for (const auto& x : all) {
        if (next.size() >= m) break;
        // Positions: the partial's, with the child's sub-tree from the child's entry.
        partial px{x.score, cur[x.a].pos};
        const auto& child = list(c, q + offs[x.l]);
        for (index_t u : sub)
          px.pos[static_cast<std::size_t>(u)] = child[x.r].pos[static_cast<std::size_t>(u)];
        bool near = false;
        for (const auto& k : next) near = near || diff_small(px, k, fused);
        if (!near) next.push_back(px);
      }
      cur = std::move(next);
      if (cur.empty()) break;
    }
    return memo.emplace(key, std::move(cur)).first->second;
  };
  std::vector<partial> roots;
  for (const auto& q : root_pixels(t.model.root, t.width, t.height))
    for (const auto& x : list(tree.root(), q)) roots.push_back(x);
  std::stable_sort(roots.begin(), roots.end(),
                   [](const partial& a, const partial& b) { return a.score < b.score; });
  std::vector<index_t> every(n);
  for (std::size_t u = 0; u < n; ++u) every[u] = static_cast<index_t>(u);
  std::vector<tree_candidate> out;
  std::vector<partial> kept;
  for (const auto& x : roots) {
    if (out.size() >= m) break;
    bool near = false;
    for (const auto& k : kept) near = near || diff_small(x, k, every);
    if (near) continue;
    kept.push_back(x);
    out.push_back(tree_candidate{x.pos, static_cast<double>(x.score)});
  }
  return out;
}

}  // namespace

// search_tree against plain_search on one problem: the same candidates, bit for bit.
// Returns how many candidates were compared.
static std::size_t check_against_plain(const tiny_problem& t, const hashed_cost& cost,
                                       std::size_t m, double sigma) {
  const auto expect = plain_search(t, cost, m, sigma);
  const auto got = search_tree(t.model, cost, t.width, t.height,
                               tree_search_options{static_cast<index_t>(m), sigma});
  REQUIRE(got.candidates.size() == expect.size());
  for (std::size_t k = 0; k < expect.size(); ++k) {
    CHECK(got.candidates[k].score == expect[k].score);
    CHECK(got.candidates[k].joints == expect[k].joints);
  }
  return expect.size();
}

TEST_CASE(
    "search_tree equals a plain transcription of sec. 4.5 bit for bit (every fusion path, ties)") {
  // Trees of 3-7 joints (leaf and non-leaf children, one or several partials per fusion),
  // costs with 1000 or (every other seed) 4 distinct values (many ties), several M and sigma.
  int compared = 0;
  for (std::uint64_t seed = 1; seed <= 40; ++seed) {
    const auto t = make_tiny(100 + seed, 3 + static_cast<index_t>(seed % 5));
    const hashed_cost cost{seed, seed % 2 == 0 ? 4u : 1000u};
    const std::size_t m = 1 + seed % 6;
    const double sigma = std::array{0.0, 1.0, 2.0, 2.5, 4.0}[seed % 5];
    compared += static_cast<int>(check_against_plain(t, cost, m, sigma));
  }
  CHECK(compared > 100);
  // Larger tables (child lists of thousands of entries: the cached-position path) with M = 10,
  // among them chains from one root pixel (where every list reaches the result).
  for (std::uint64_t seed = 1; seed <= 10; ++seed) {
    const bool chain = seed > 6;
    const auto t = chain ? make_tree(200 + seed, 6, 44, 40, rect{22, 20, 1, 1}, 6, true)
                         : make_tree(200 + seed, 4 + static_cast<index_t>(seed % 3), 44, 40,
                                     rect{14, 12, 14, 14}, 6);
    const hashed_cost cost{seed, seed % 2 == 0 ? 6u : 1000u};
    const double sigma =
        chain ? std::array{6.0, 12.0}[seed % 2] : std::array{2.0, 5.0, 9.0}[seed % 3];
    check_against_plain(t, cost, 10, sigma);
  }
  // Sigma about the tables' extent: a fusion stops as soon as a kept candidate is closer
  // than sigma to every pixel its sub-tree's joints can take (the slot-box test), as with
  // sequence windows smaller than sigma; the result must not change.
  std::size_t returned = 0, several = 0;  // so the comparison is not of empty or single lists only
  for (std::uint64_t seed = 1; seed <= 24; ++seed) {
    const auto t =
        make_tree(300 + seed, 3 + static_cast<index_t>(seed % 4), 24, 24, rect{10, 10, 4, 4}, 3);
    const hashed_cost cost{seed, seed % 2 == 0 ? 6u : 1000u};
    const std::size_t k = check_against_plain(t, cost, 6 + seed % 5,
                                              std::array{3.0, 4.0, 5.0, 6.0, 8.0, 10.0}[seed % 6]);
    returned += k;
    several += k > 1 ? 1 : 0;
  }
  CHECK(returned > 24);
  CHECK(several > 4);
}

TEST_CASE("search_tree: a fusion goes on while a candidate exactly sigma away can still come") {
  // r -> a -> b, a fixed on r, b at 0 or at exactly sigma = 5 from it (along an axis or a
  // 3-4-5 diagonal): the root's fusion of a keeps both, since diff = sigma is not closer
  // than sigma, although b's pixels all lie within sigma of the first kept one's.
  for (const point2i& far : {point2i(5, 0), point2i(3, 4), point2i(-4, -3)}) {
    std::vector<limb> limbs(3);
    limbs[1] = limb{{point2i(0, 0)}, 3.0f};
    limbs[2] = limb{{point2i(0, 0), far}, 3.0f};
    tiny_problem t;
    t.model = make_tree_model(joint_tree({"r", "a", "b"}, {no_parent, 0, 1}), limbs,
                              root_locations::in_rectangle(rect{10, 10, 1, 1}));
    t.width = 24;
    t.height = 24;
    CHECK(check_against_plain(t, hashed_cost{3, 1000}, 4, 5.0) == 2);
    CHECK(check_against_plain(t, hashed_cost{3, 1000}, 4, 5.01) == 1);
  }
}

TEST_CASE(
    "search_tree: a leaf with more offsets than offset_wprune serves takes the merge path, same "
    "result") {
  // Root -> a -> leaf b, b on a 35 x 35 grid (1225 offsets > wprune_max_offsets).
  std::vector<point2i> big;
  for (index_t y = -17; y <= 17; ++y)
    for (index_t x = -17; x <= 17; ++x) big.emplace_back(x, y);
  REQUIRE(big.size() > search::detail::wprune_max_offsets);
  std::vector<limb> limbs(3);
  limbs[1] = limb{{point2i(-2, 0), point2i(2, 0), point2i(0, 2), point2i(0, -2)}, 3.0f};
  limbs[2] = limb{big, 3.0f};
  tiny_problem t;
  t.model = make_tree_model(joint_tree({"r", "a", "b"}, {no_parent, 0, 1}), limbs,
                            root_locations::in_rectangle(rect{18, 18, 4, 4}));
  t.width = 40;
  t.height = 40;
  for (const double sigma : {3.0, 9.0}) {
    CHECK(check_against_plain(t, hashed_cost{5, 8}, 6, sigma) > 0);
  }
}
