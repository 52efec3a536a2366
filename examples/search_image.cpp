// Draws the top candidates of the joint-tree search (thesis ch. 4) over an image.
//   search_image [--input image.ppm] [--output search.ppm] [--top 3] [--anchor-x X --anchor-y Y]
// Without --input a synthetic 640x480 scene is made: a stick figure of shirt- and
// skin-coloured limb rectangles on textured clutter. Part costs: colour distance to a skin
// and a shirt colour (eq. 4.8). Candidate 1 is drawn red, 2 green, 3 blue, ...
#include <articulate/core/random.hpp>
#include <articulate/search/part_detectors.hpp>
#include <articulate/search/tree_search.hpp>
#include <articulate/search/upper_body_model.hpp>

#include "common/cli.hpp"
#include "common/pnm.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <iostream>

using namespace articulate;
using namespace articulate::search;

namespace {

constexpr std::array<float, 3> skin{0.85f, 0.62f, 0.50f}, shirt{0.15f, 0.30f, 0.75f};

io::rgb8 to_rgb8(const std::array<float, 3>& c) {
  auto u = [](float v) {
    return static_cast<std::uint8_t>(std::clamp(v, 0.0f, 1.0f) * 255.0f + 0.5f);
  };
  return {u(c[0]), u(c[1]), u(c[2])};
}

image<io::rgb8> synthetic_scene() {
  const index_t w = 640, h = 480;
  image<io::rgb8> img(h, w);
  random_engine g(7);
  std::vector<std::array<float, 3>> blocks(static_cast<std::size_t>((w / 16) * (h / 16)));
  for (auto& b : blocks)
    b = {static_cast<float>(uniform01(g)), static_cast<float>(uniform01(g)),
         static_cast<float>(uniform01(g))};
  for (index_t y = 0; y < h; ++y)
    for (index_t x = 0; x < w; ++x) {
      auto c = blocks[static_cast<std::size_t>((y / 16) * (w / 16) + x / 16)];
      for (auto& v : c) v += static_cast<float>(normal(g, 0.0, 0.05));
      img(y, x) = to_rgb8(c);
    }
  struct limb_draw {
    point2d a, b;
    double w;
    std::array<float, 3> c;
  };
  const point2d head(320, 96), neck(320, 156), pelvis(320, 312), sl(360, 168), sr(280, 168),
      el(412, 232), er(236, 244), hl(470, 184), hr(212, 324);
  for (const auto& l :
       {limb_draw{neck, pelvis, 80, shirt}, limb_draw{neck, sl, 20, shirt},
        limb_draw{neck, sr, 20, shirt}, limb_draw{sl, el, 26, shirt}, limb_draw{sr, er, 26, shirt},
        limb_draw{el, hl, 20, skin}, limb_draw{er, hr, 20, skin}, limb_draw{head, neck, 40, skin}})
    for_each_limb_span(l.a, l.b, l.w, w, h, [&](index_t y, index_t x0, index_t x1) {
      for (index_t x = x0; x <= x1; ++x) img(y, x) = to_rgb8(l.c);
    });
  return img;
}

image<float> colour_cost(const image<io::rgb8>& img, const std::array<float, 3>& target) {
  image<float> c(img.rows(), img.cols());
  for (index_t y = 0; y < img.rows(); ++y)
    for (index_t x = 0; x < img.cols(); ++x) {
      const auto& p = img(y, x);
      const float dr = static_cast<float>(p.r) / 255.0f - target[0],
                  dg = static_cast<float>(p.g) / 255.0f - target[1],
                  db = static_cast<float>(p.b) / 255.0f - target[2];
      c(y, x) = std::clamp(std::sqrt(dr * dr + dg * dg + db * db) / 0.2f - 1.0f, -1.0f, 1.0f);
    }
  return c;
}

void draw_line(image<io::rgb8>& img, point2i a, point2i b, io::rgb8 colour) {
  const index_t n = std::max({std::abs(b.x() - a.x()), std::abs(b.y() - a.y()), index_t{1}});
  for (index_t k = 0; k <= n; ++k) {
    const double t = static_cast<double>(k) / static_cast<double>(n);
    const auto x = static_cast<index_t>(
        std::lround(static_cast<double>(a.x()) + t * static_cast<double>(b.x() - a.x())));
    const auto y = static_cast<index_t>(
        std::lround(static_cast<double>(a.y()) + t * static_cast<double>(b.y() - a.y())));
    for (index_t dy = -1; dy <= 1; ++dy)
      for (index_t dx = -1; dx <= 1; ++dx)
        if (x + dx >= 0 && y + dy >= 0 && x + dx < img.cols() && y + dy < img.rows())
          img(y + dy, x + dx) = colour;
  }
}

}  // namespace

int main(int argc, char** argv) {
  try {
    const io::command_line cli(
        argc, argv, {{"input"}, {"output"}, {"top"}, {"anchor-x"}, {"anchor-y"}, io::flag("help")});
    if (cli.has("help")) {
      std::cout << "usage: search_image [--input image.ppm] [--output search.ppm] [--top 3]"
                   " [--anchor-x X --anchor-y Y]\n";
      return 0;
    }
    image<io::rgb8> img = cli.has("input") ? io::read_ppm(cli.get("input")) : synthetic_scene();
    const std::string output = cli.get("output", "search.ppm");
    const auto top = static_cast<std::size_t>(cli.get_int("top", 3));
    const point2i anchor(cli.get_int("anchor-x", 328), cli.get_int("anchor-y", 90));

    const image<float> skin_c = colour_cost(img, skin), shirt_c = colour_cost(img, shirt);
    const image<float> zero = image<float>::Zero(img.rows(), img.cols());
    const rectangle_colour_cost skin_d(skin_c), shirt_d(shirt_c), zero_d(zero);
    per_edge_part_costs<rectangle_colour_cost> costs{
        std::vector<rectangle_colour_cost>(10, zero_d)};
    for (joint j : {joint::lower_neck, joint::hand_l, joint::hand_r})
      costs.costs[static_cast<std::size_t>(upper_body_index(j))] = skin_d;
    for (joint j :
         {joint::pelvis, joint::shoulder_l, joint::shoulder_r, joint::elbow_l, joint::elbow_r})
      costs.costs[static_cast<std::size_t>(upper_body_index(j))] = shirt_d;
    const auto model = make_upper_body_model(root_locations::at(anchor));
    const auto r = search_tree(model, costs, img.cols(), img.rows());  // M = 10, sigma = 40 px
    if (r.status != tree_search_status::ok) {
      std::cerr << "no configuration found\n";
      return 1;
    }
    const std::array<io::rgb8, 5> colours{io::rgb8{255, 0, 0}, io::rgb8{0, 220, 0},
                                          io::rgb8{0, 80, 255}, io::rgb8{255, 220, 0},
                                          io::rgb8{255, 0, 255}};
    const std::size_t shown = std::min(top, r.candidates.size());
    for (std::size_t k = shown; k-- > 0;) {  // best drawn last, on top
      const auto& c = r.candidates[k];
      for (index_t j = 1; j < model.tree.size(); ++j)
        if (model.tree.parent(j) != model.tree.root())
          draw_line(img, c.joints[static_cast<std::size_t>(model.tree.parent(j))],
                    c.joints[static_cast<std::size_t>(j)], colours[k % colours.size()]);
      std::cout << "candidate " << k + 1 << ": Psi = " << c.score << "\n";
    }
    io::write_ppm(output, img);
    std::cout << r.candidates.size() << " candidates, " << r.psi_evals << " part-cost evaluations, "
              << r.wprune_inputs << " wprune inputs, " << static_cast<double>(r.table_bytes) / 1e6
              << " MB of tables; wrote " << output << "\n";
  } catch (const std::exception& e) {
    std::cerr << "search_image: " << e.what() << "\n";
    return 1;
  }
  return 0;
}
