// The chapter-4 sequence estimator on a drawn stick figure that moves an arm: anchored on
// the first frame, tracked after it, Rank 10 no worse than Rank 1, recovery after a
// blanked frame, and bad input.
#include <articulate/estimators/tree_sequence_estimator.hpp>
#include <articulate/search/limb_template.hpp>

#include "test_support.hpp"

#include <cmath>
#include <vector>

using namespace articulate;

namespace {

constexpr rgb8 skin_c{200, 140, 110}, shirt_c{40, 70, 160}, wall_c{90, 100, 95};

struct figure {
  point2d head{320, 96}, neck{320, 156}, pelvis{320, 312}, sl{360, 168}, sr{280, 168}, el{412, 232},
      er{236, 244}, hl{470, 184}, hr{212, 324};
};

image<rgb8> draw(const figure& g) {
  image<rgb8> img(480, 640);
  for (index_t k = 0; k < img.size(); ++k) img.data()[k] = wall_c;
  const auto seg = [&](point2d a, point2d b, double w, rgb8 c) {
    search::for_each_limb_span(a, b, w, 640, 480, [&](index_t y, index_t x0, index_t x1) {
      for (index_t x = x0; x <= x1; ++x) img(y, x) = c;
    });
  };
  seg(g.neck, g.pelvis, 80, shirt_c);
  seg(g.neck, g.sl, 20, shirt_c);
  seg(g.neck, g.sr, 20, shirt_c);
  seg(g.sl, g.el, 26, shirt_c);
  seg(g.sr, g.er, 26, shirt_c);
  seg(g.el, g.hl, 20, skin_c);
  seg(g.er, g.hr, 20, skin_c);
  seg(g.head, g.neck, 40, skin_c);
  return img;
}

double rank_error(const tree_sequence_result& r, const figure& g, std::size_t n) {
  double best = 1e300;
  const point2d truth[4] = {g.el, g.er, g.hl, g.hr};
  const joint js[4] = {joint::elbow_l, joint::elbow_r, joint::hand_l, joint::hand_r};
  for (std::size_t k = 0; k < std::min(n, r.candidates.size()); ++k) {
    const auto j = r.joints(k);
    double e = 0;
    for (int i = 0; i < 4; ++i) e += (j[index_of(js[i])] - truth[i]).norm() / 4;
    best = std::min(best, e);
  }
  return best;
}

}  // namespace

TEST_CASE("tree sequence estimator: anchored, then tracked with Rank 10 <= Rank 1") {
  tree_sequence_estimator<tree_sequence_policies<given_head>> est;
  est.policies().head.box = rect{306, 90, 28, 61};
  figure g;
  auto r = est.track(draw(g));
  REQUIRE(r.status == tree_sequence_status::anchored);
  REQUIRE(!r.candidates.empty());
  for (int f = 1; f < 4; ++f) {
    g.hl += point2d(4, -6);
    g.el += point2d(2, -2);
    r = est.track(draw(g));
    REQUIRE(r.status == tree_sequence_status::tracked);
    REQUIRE(!r.candidates.empty());
    CHECK(rank_error(r, g, 10) <= rank_error(r, g, 1));
    CHECK(rank_error(r, g, 10) < 25);
  }
}

TEST_CASE("tree sequence estimator: no head means no pose; bad input throws naming it") {
  tree_sequence_estimator<tree_sequence_policies<given_head>> est;
  const auto r = est.track(draw(figure{}));
  CHECK(r.status == tree_sequence_status::no_head);
  CHECK(std::isnan(r.joints(0)[0].x()));
  CHECK_THROWS_NAMING(est.track(image<rgb8>()), "frame");
  CHECK_THROWS_NAMING(est.track(image<rgb8>(10, 10)), "frame");
  tree_sequence_estimator_options o;
  o.lag = 0;
  CHECK_THROWS_NAMING(tree_sequence_estimator<>(o), "lag");
  o = {};
  o.sequence.window = 0;
  CHECK_THROWS_NAMING(tree_sequence_estimator<>(o), "window");
}

TEST_CASE("tree sequence estimator: recovers from a blanked frame within 5 frames") {
  // Frame 2 is the bare wall (no figure, no skin); the figure returns at frame 3 and keeps
  // moving. Within 5 frames of the blank the best of the 10 candidates is back on the arms
  // (the same bound as the unblanked sequence above) and stays there.
  tree_sequence_estimator<tree_sequence_policies<given_head>> est;
  est.policies().head.box = rect{306, 90, 28, 61};
  image<rgb8> blank(480, 640);
  for (index_t k = 0; k < blank.size(); ++k) blank.data()[k] = wall_c;
  figure g;
  int recovered = -1;
  for (int f = 0; f < 8; ++f) {
    if (f > 0) {
      g.hl += point2d(3, -4);
      g.el += point2d(1, -1);
    }
    const auto r = est.track(f == 2 ? blank : draw(g));
    const double e = r.candidates.empty() ? 1e300 : rank_error(r, g, 10);
    if (f < 2) CHECK(e < 25);
    if (f == 2) CHECK(e > 25);  // the blank does take the candidates off the arms
    if (f <= 2) continue;
    if (recovered < 0 && e < 25) recovered = f;
    if (recovered >= 0) CHECK(e < 25);
  }
  CHECK(recovered >= 3);
  CHECK(recovered <= 2 + 5);
}

TEST_CASE("tree sequence estimator: the default head source anchors at the head, not a poster") {
  // A skin-coloured poster on the wall, larger than the head: 130 x 110 px from (30, 30).
  image<rgb8> img = draw(figure{});
  for (index_t y = 30; y < 140; ++y)
    for (index_t x = 30; x < 160; ++x) img(y, x) = skin_c;
  const auto contains = [](const rect& b, index_t x, index_t y) {
    return b.x <= x && x < b.right() && b.y <= y && y < b.bottom();
  };
  tree_sequence_estimator<> est;  // isolated_skin_head
  const auto r = est.track(img);
  REQUIRE(r.status == tree_sequence_status::anchored);
  REQUIRE(r.head);
  CHECK(contains(*r.head, 320, 120));
  CHECK(rank_error(r, figure{}, 10) < 25);
  // skin_blob_head takes the poster: more skin in a head-sized box than the head has.
  tree_sequence_estimator<tree_sequence_policies<skin_blob_head>> blob;
  const auto b = blob.track(img);
  REQUIRE(b.head);
  CHECK(contains(rect{30, 30, 130, 110}, b.head->x + b.head->width / 2,
                 b.head->y + b.head->height / 2));
}
