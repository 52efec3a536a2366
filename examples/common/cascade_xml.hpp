#pragma once
// Reading OpenCV's XML Haar cascades into the library's plain haar_cascade, for the
// examples (the library never reads files). Both layouts Debian's opencv-data ships:
//
//  - the current one (traincascade; e.g. haarcascade_frontalface_default.xml,
//    haarcascade_frontalface_alt2.xml, haarcascade_profileface.xml): a top-level element
//    with <stageType>BOOST, <featureType>HAAR, <width>, <height>, <stages> of
//    <stageThreshold> and <weakClassifiers> (each <internalNodes> "left right feature
//    threshold" per node and <leafValues>), and a shared <features> table of <rects>
//    ("x y w h weight" each) with an optional <tilted>;
//  - the older one (type_id "opencv-haar-classifier"; e.g. the Russian licence-plate
//    cascade): <size> "w h" and <stages> of <trees> whose nodes carry their own <feature>,
//    <threshold> and <left_val>/<left_node>, <right_val>/<right_node>, with
//    <stage_threshold>; stages must form a chain (parent = previous stage), as the ones
//    shipped do. Leaves are numbered in node order, left before right, as OpenCV's
//    conversion to the current layout numbers them.
//
// Uses pugixml (Debian's libpugixml-dev; examples link pugixml::pugixml). Every failure
// (missing file, XML syntax, a missing or malformed element, a number that does not parse,
// LBP or HOG features, a cascade that validate_cascade rejects) raises std::runtime_error
// whose message starts with "cascade file '<path>': " and names the element.

#include <articulate/detect/haar_cascade.hpp>

#include <pugixml.hpp>

#include <cerrno>
#include <cstdlib>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

namespace articulate::io {

namespace detail {

[[noreturn]] inline void cascade_fail(const std::string& path, const std::string& what) {
  throw std::runtime_error("cascade file '" + path + "': " + what);
}

/// The whitespace-separated numbers of an element's text.
inline std::vector<double> cascade_numbers(const std::string& path, const pugi::xml_node& node,
                                           const std::string& what) {
  if (!node) cascade_fail(path, "missing <" + what + ">");
  std::vector<double> out;
  const std::string text = node.child_value();
  const char* p = text.c_str();
  while (true) {
    while (*p == ' ' || *p == '\n' || *p == '\t' || *p == '\r') ++p;
    if (*p == '\0') break;
    char* end = nullptr;
    errno = 0;
    const double v = std::strtod(p, &end);
    if (end == p || errno == ERANGE)
      cascade_fail(path,
                   "<" + what + "> holds '" + std::string(p).substr(0, 20) + "', not a number");
    out.push_back(v);
    p = end;
  }
  return out;
}

inline double cascade_number(const std::string& path, const pugi::xml_node& parent,
                             const char* name, const std::string& where) {
  const std::vector<double> v = cascade_numbers(path, parent.child(name), where + "." + name);
  if (v.size() != 1) cascade_fail(path, "<" + where + "." + name + "> must hold one number");
  return v[0];
}

inline int cascade_int(const std::string& path, double v, const std::string& what) {
  if (!(v >= -1e9 && v <= 1e9) || v != static_cast<double>(static_cast<long long>(v)))
    cascade_fail(path, "<" + what + "> must be an integer (got " + std::to_string(v) + ")");
  return static_cast<int>(v);
}

inline haar_feature cascade_feature(const std::string& path, const pugi::xml_node& node,
                                    const std::string& where) {
  haar_feature f;
  const pugi::xml_node rects = node.child("rects");
  if (!rects) cascade_fail(path, "missing <" + where + ".rects>");
  int k = 0;
  for (const pugi::xml_node& r : rects.children("_")) {
    const std::string rw = where + ".rects[" + std::to_string(k) + "]";
    if (k >= 3) cascade_fail(path, "<" + where + ".rects> holds more than 3 rectangles");
    const std::vector<double> v = cascade_numbers(path, r, rw);
    if (v.size() != 5) cascade_fail(path, "<" + rw + "> must hold 'x y width height weight'");
    haar_rect& hr = f.rects[static_cast<std::size_t>(k)];
    hr.x = cascade_int(path, v[0], rw);
    hr.y = cascade_int(path, v[1], rw);
    hr.width = cascade_int(path, v[2], rw);
    hr.height = cascade_int(path, v[3], rw);
    hr.weight = static_cast<float>(v[4]);
    ++k;
  }
  if (k == 0) cascade_fail(path, "<" + where + ".rects> holds no rectangle");
  f.count = k;
  if (const pugi::xml_node t = node.child("tilted"))
    f.tilted = cascade_int(path, cascade_number(path, node, "tilted", where), where) != 0;
  return f;
}

inline haar_cascade cascade_current(const std::string& path, const pugi::xml_node& root) {
  haar_cascade c;
  const std::string stage_type = root.child("stageType").child_value();
  const std::string feature_type = root.child("featureType").child_value();
  if (stage_type != "BOOST")
    cascade_fail(path, "<stageType> is '" + stage_type + "', only BOOST is supported");
  if (feature_type != "HAAR")
    cascade_fail(path, "<featureType> is '" + feature_type + "', only HAAR is supported");
  c.window_width = cascade_int(path, cascade_number(path, root, "width", "cascade"), "width");
  c.window_height = cascade_int(path, cascade_number(path, root, "height", "cascade"), "height");
  if (const pugi::xml_node fp = root.child("featureParams"); fp && fp.child("maxCatCount"))
    if (cascade_number(path, fp, "maxCatCount", "featureParams") != 0)
      cascade_fail(path, "<featureParams.maxCatCount> is not 0 (categorical features)");
  const pugi::xml_node stages = root.child("stages");
  if (!stages) cascade_fail(path, "missing <stages>");
  int si = 0;
  for (const pugi::xml_node& s : stages.children("_")) {
    const std::string sw = "stages[" + std::to_string(si) + "]";
    haar_stage stage;
    stage.threshold = static_cast<float>(cascade_number(path, s, "stageThreshold", sw));
    const pugi::xml_node weak = s.child("weakClassifiers");
    if (!weak) cascade_fail(path, "missing <" + sw + ".weakClassifiers>");
    int ti = 0;
    for (const pugi::xml_node& w : weak.children("_")) {
      const std::string tw = sw + ".weakClassifiers[" + std::to_string(ti) + "]";
      const std::vector<double> nodes =
          cascade_numbers(path, w.child("internalNodes"), tw + ".internalNodes");
      const std::vector<double> leaves =
          cascade_numbers(path, w.child("leafValues"), tw + ".leafValues");
      if (nodes.empty() || nodes.size() % 4 != 0)
        cascade_fail(path, "<" + tw + ".internalNodes> must hold 4 numbers per node");
      haar_tree tree;
      for (std::size_t i = 0; i < nodes.size(); i += 4) {
        haar_node n;
        n.left = cascade_int(path, nodes[i], tw + ".internalNodes");
        n.right = cascade_int(path, nodes[i + 1], tw + ".internalNodes");
        n.feature = cascade_int(path, nodes[i + 2], tw + ".internalNodes");
        n.threshold = static_cast<float>(nodes[i + 3]);
        tree.nodes.push_back(n);
      }
      for (const double v : leaves) tree.leaves.push_back(static_cast<float>(v));
      stage.trees.push_back(std::move(tree));
      ++ti;
    }
    c.stages.push_back(std::move(stage));
    ++si;
  }
  const pugi::xml_node features = root.child("features");
  if (!features) cascade_fail(path, "missing <features>");
  int fi = 0;
  for (const pugi::xml_node& f : features.children("_"))
    c.features.push_back(cascade_feature(path, f, "features[" + std::to_string(fi++) + "]"));
  return c;
}

inline haar_cascade cascade_old(const std::string& path, const pugi::xml_node& root) {
  haar_cascade c;
  const std::vector<double> size = cascade_numbers(path, root.child("size"), "size");
  if (size.size() != 2) cascade_fail(path, "<size> must hold 'width height'");
  c.window_width = cascade_int(path, size[0], "size");
  c.window_height = cascade_int(path, size[1], "size");
  const pugi::xml_node stages = root.child("stages");
  if (!stages) cascade_fail(path, "missing <stages>");
  int si = 0;
  for (const pugi::xml_node& s : stages.children("_")) {
    const std::string sw = "stages[" + std::to_string(si) + "]";
    haar_stage stage;
    stage.threshold = static_cast<float>(cascade_number(path, s, "stage_threshold", sw));
    if (s.child("parent")) {
      const int parent = cascade_int(path, cascade_number(path, s, "parent", sw), sw + ".parent");
      if (parent != si - 1)
        cascade_fail(path, "<" + sw + ".parent> is " + std::to_string(parent) +
                               ": only a chain of stages is supported");
    }
    const pugi::xml_node trees = s.child("trees");
    if (!trees) cascade_fail(path, "missing <" + sw + ".trees>");
    int ti = 0;
    for (const pugi::xml_node& t : trees.children("_")) {
      const std::string tw = sw + ".trees[" + std::to_string(ti) + "]";
      haar_tree tree;
      int ni = 0;
      for (const pugi::xml_node& n : t.children("_")) {
        const std::string nw = tw + "[" + std::to_string(ni) + "]";
        const pugi::xml_node feature = n.child("feature");
        if (!feature) cascade_fail(path, "missing <" + nw + ".feature>");
        c.features.push_back(cascade_feature(path, feature, nw + ".feature"));
        haar_node node;
        node.feature = static_cast<int>(c.features.size() - 1);
        node.threshold = static_cast<float>(cascade_number(path, n, "threshold", nw));
        for (const auto& [side, child] :
             {std::pair{"left", &node.left}, std::pair{"right", &node.right}}) {
          const std::string val = std::string(side) + "_val", sub = std::string(side) + "_node";
          if (n.child(sub.c_str())) {
            *child = cascade_int(path, cascade_number(path, n, sub.c_str(), nw), nw + "." + sub);
          } else if (n.child(val.c_str())) {
            *child = -static_cast<int>(tree.leaves.size());
            tree.leaves.push_back(static_cast<float>(cascade_number(path, n, val.c_str(), nw)));
          } else {
            cascade_fail(path, "<" + nw + "> has neither <" + val + "> nor <" + sub + ">");
          }
        }
        tree.nodes.push_back(node);
        ++ni;
      }
      stage.trees.push_back(std::move(tree));
      ++ti;
    }
    c.stages.push_back(std::move(stage));
    ++si;
  }
  return c;
}

}  // namespace detail

/// Reads an OpenCV Haar cascade (either layout) and validates it (validate_cascade).
[[nodiscard]] inline haar_cascade read_cascade_xml(const std::string& path) {
  pugi::xml_document doc;
  const pugi::xml_parse_result parsed = doc.load_file(path.c_str());
  if (parsed.status == pugi::status_file_not_found || parsed.status == pugi::status_io_error)
    detail::cascade_fail(path, "cannot be opened for reading");
  if (!parsed)
    detail::cascade_fail(path, std::string("is not valid XML (") + parsed.description() +
                                   " at byte " + std::to_string(parsed.offset) + ")");
  const pugi::xml_node storage = doc.child("opencv_storage");
  if (!storage) detail::cascade_fail(path, "has no <opencv_storage> element");
  const pugi::xml_node root = storage.first_child();
  if (!root) detail::cascade_fail(path, "<opencv_storage> is empty");
  const std::string type = root.attribute("type_id").value();
  haar_cascade c = type == "opencv-haar-classifier" || (root.child("size") && !root.child("width"))
                       ? detail::cascade_old(path, root)
                       : detail::cascade_current(path, root);
  try {
    validate_cascade(c);
  } catch (const std::invalid_argument& e) {
    detail::cascade_fail(path, e.what());
  }
  return c;
}

}  // namespace articulate::io
