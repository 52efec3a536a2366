#pragma once
// A tiny SVG writer for the examples' plots: line plots (error per frame, with gaps
// where a value is missing and marks for failed frames) and bar charts (success per
// category, error per joint). Self-contained SVG 1.1 text, viewable in any browser.

#include "common/atomic_output.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <optional>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

namespace articulate::io::svg {

/// One line of a line plot. A non-finite y leaves a gap in the line.
struct series {
  std::string name;
  std::vector<double> x, y;
  std::string colour = "#1f77b4";
  bool dashed = false;
};

/// A horizontal reference line (e.g. the success threshold).
struct reference_line {
  std::string name;
  double y = 0;
  std::string colour = "#d62728";
};

struct line_plot {
  std::string title, x_label, y_label;
  std::vector<series> lines;
  std::vector<reference_line> references;
  std::vector<double> marks;  ///< x positions marked along the top (e.g. failed frames)
  std::string marks_name = "failed";
  std::optional<double> y_max;  ///< clip the y axis here (values above are drawn at the top)
  double width = 720, height = 360;
};

struct bar_plot {
  std::string title, y_label;
  std::vector<std::string> labels;
  std::vector<double> values;   ///< non-finite: an empty slot labelled "n/a"
  std::optional<double> y_max;  ///< e.g. 1 for rates
  std::string colour = "#2ca02c";
  int decimals = 2;  ///< of the value printed above each bar
  double width = 720, height = 360;
};

namespace detail {

inline std::string escape(const std::string& text) {
  std::string out;
  for (const char c : text) {
    switch (c) {
      case '<':
        out += "&lt;";
        break;
      case '>':
        out += "&gt;";
        break;
      case '&':
        out += "&amp;";
        break;
      case '"':
        out += "&quot;";
        break;
      default:
        out += c;
    }
  }
  return out;
}

inline std::string num(double v, int decimals = 1) {
  char buffer[64];
  std::snprintf(buffer, sizeof buffer, "%.*f", decimals, v);
  return buffer;
}

/// A "nice" tick step (1, 2 or 5 times a power of ten) giving about `ticks` ticks.
inline double nice_step(double range, int ticks = 5) {
  if (!(range > 0) || !std::isfinite(range)) return 1;
  const double raw = range / ticks;
  const double magnitude = std::pow(10.0, std::floor(std::log10(raw)));
  const double r = raw / magnitude;
  return (r < 1.5 ? 1 : r < 3.5 ? 2 : r < 7.5 ? 5 : 10) * magnitude;
}

inline int decimals_for(double step) {
  return step >= 1 ? 0 : static_cast<int>(std::ceil(-std::log10(step) - 1e-9));
}

struct frame {
  double left = 64, right = 24, top = 40, bottom = 52;
};

inline void header(std::ostringstream& out, double w, double h, const std::string& title) {
  out << "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"" << num(w, 0) << "\" height=\""
      << num(h, 0) << "\" viewBox=\"0 0 " << num(w, 0) << ' ' << num(h, 0)
      << "\" font-family=\"sans-serif\" font-size=\"12\">\n"
      << "<rect width=\"100%\" height=\"100%\" fill=\"white\"/>\n"
      << "<text x=\"" << num(w / 2) << "\" y=\"22\" text-anchor=\"middle\" font-size=\"15\">"
      << escape(title) << "</text>\n";
}

}  // namespace detail

/// The SVG text of a line plot.
inline std::string render(const line_plot& p) {
  using detail::num;
  const detail::frame f;
  double x0 = 0, x1 = 1, y1 = 0;
  bool any = false;
  for (const auto& s : p.lines)
    for (std::size_t i = 0; i < s.x.size(); ++i) {
      if (!std::isfinite(s.x[i])) continue;
      x0 = any ? std::min(x0, s.x[i]) : s.x[i];
      x1 = any ? std::max(x1, s.x[i]) : s.x[i];
      any = true;
      if (i < s.y.size() && std::isfinite(s.y[i])) y1 = std::max(y1, s.y[i]);
    }
  for (const double m : p.marks) {
    x0 = any ? std::min(x0, m) : m;
    x1 = any ? std::max(x1, m) : m;
    any = true;
  }
  for (const auto& r : p.references) y1 = std::max(y1, r.y);
  if (p.y_max) y1 = *p.y_max;
  if (!(y1 > 0)) y1 = 1;
  if (!(x1 > x0)) x1 = x0 + 1;
  const double pw = p.width - f.left - f.right, ph = p.height - f.top - f.bottom;
  const auto sx = [&](double x) { return f.left + (x - x0) / (x1 - x0) * pw; };
  const auto sy = [&](double y) { return f.top + ph - std::clamp(y / y1, 0.0, 1.0) * ph; };

  std::ostringstream out;
  detail::header(out, p.width, p.height, p.title);
  // Axes, ticks and grid.
  const double ystep = detail::nice_step(y1);
  for (double y = 0; y <= y1 + 1e-9 * y1; y += ystep)
    out << "<line x1=\"" << num(f.left) << "\" x2=\"" << num(f.left + pw) << "\" y1=\""
        << num(sy(y)) << "\" y2=\"" << num(sy(y)) << "\" stroke=\"#ddd\"/>\n<text x=\""
        << num(f.left - 6) << "\" y=\"" << num(sy(y) + 4) << "\" text-anchor=\"end\">"
        << num(y, detail::decimals_for(ystep)) << "</text>\n";
  const double xstep = detail::nice_step(x1 - x0, 8);
  for (double x = std::ceil(x0 / xstep) * xstep; x <= x1 + 1e-9; x += xstep)
    out << "<text x=\"" << num(sx(x)) << "\" y=\"" << num(f.top + ph + 16)
        << "\" text-anchor=\"middle\">" << num(x, detail::decimals_for(xstep)) << "</text>\n";
  out << "<rect x=\"" << num(f.left) << "\" y=\"" << num(f.top) << "\" width=\"" << num(pw)
      << "\" height=\"" << num(ph) << "\" fill=\"none\" stroke=\"black\"/>\n";
  out << "<text x=\"" << num(f.left + pw / 2) << "\" y=\"" << num(p.height - 12)
      << "\" text-anchor=\"middle\">" << detail::escape(p.x_label) << "</text>\n";
  out << "<text transform=\"translate(16 " << num(f.top + ph / 2)
      << ") rotate(-90)\" text-anchor=\"middle\">" << detail::escape(p.y_label) << "</text>\n";
  // Reference lines, series (one polyline per run of finite values), marks.
  for (const auto& r : p.references)
    out << "<line x1=\"" << num(f.left) << "\" x2=\"" << num(f.left + pw) << "\" y1=\""
        << num(sy(r.y)) << "\" y2=\"" << num(sy(r.y)) << "\" stroke=\"" << r.colour
        << "\" stroke-dasharray=\"6 4\"><title>" << detail::escape(r.name) << "</title></line>\n";
  for (const auto& s : p.lines) {
    std::string points;
    const auto flush = [&] {
      if (!points.empty())
        out << "<polyline fill=\"none\" stroke=\"" << s.colour << "\" stroke-width=\"1.5\""
            << (s.dashed ? " stroke-dasharray=\"4 3\"" : "") << " points=\"" << points << "\"/>\n";
      points.clear();
    };
    for (std::size_t i = 0; i < s.x.size() && i < s.y.size(); ++i) {
      if (!std::isfinite(s.x[i]) || !std::isfinite(s.y[i])) {
        flush();
        continue;
      }
      points += num(sx(s.x[i])) + "," + num(sy(s.y[i])) + " ";
    }
    flush();
  }
  for (const double m : p.marks)
    out << "<path d=\"M" << num(sx(m)) << ' ' << num(f.top + 1)
        << " l-3 -7 h6 z\" fill=\"#d62728\"/>\n";
  // Legend, along the top right.
  double lx = f.left + pw;
  const auto legend = [&](const std::string& name, const std::string& colour, bool dashed) {
    lx -= 22 + 7.0 * static_cast<double>(name.size());
    out << "<line x1=\"" << num(lx) << "\" x2=\"" << num(lx + 16) << "\" y1=\"" << num(f.top - 8)
        << "\" y2=\"" << num(f.top - 8) << "\" stroke=\"" << colour << "\" stroke-width=\"2\""
        << (dashed ? " stroke-dasharray=\"4 3\"" : "") << "/><text x=\"" << num(lx + 19)
        << "\" y=\"" << num(f.top - 4) << "\">" << detail::escape(name) << "</text>\n";
  };
  if (!p.marks.empty()) legend(p.marks_name, "#d62728", false);
  for (auto it = p.references.rbegin(); it != p.references.rend(); ++it)
    legend(it->name, it->colour, true);
  for (auto it = p.lines.rbegin(); it != p.lines.rend(); ++it)
    legend(it->name, it->colour, it->dashed);
  out << "</svg>\n";
  return out.str();
}

/// The SVG text of a bar chart.
inline std::string render(const bar_plot& p) {
  using detail::num;
  const detail::frame f;
  double y1 = 0;
  for (const double v : p.values)
    if (std::isfinite(v)) y1 = std::max(y1, v);
  if (p.y_max) y1 = *p.y_max;
  if (!(y1 > 0)) y1 = 1;
  const double pw = p.width - f.left - f.right, ph = p.height - f.top - f.bottom;
  const auto sy = [&](double y) { return f.top + ph - std::clamp(y / y1, 0.0, 1.0) * ph; };
  std::ostringstream out;
  detail::header(out, p.width, p.height, p.title);
  const double ystep = detail::nice_step(y1);
  for (double y = 0; y <= y1 + 1e-9 * y1; y += ystep)
    out << "<line x1=\"" << num(f.left) << "\" x2=\"" << num(f.left + pw) << "\" y1=\""
        << num(sy(y)) << "\" y2=\"" << num(sy(y)) << "\" stroke=\"#ddd\"/>\n<text x=\""
        << num(f.left - 6) << "\" y=\"" << num(sy(y) + 4) << "\" text-anchor=\"end\">"
        << num(y, detail::decimals_for(ystep)) << "</text>\n";
  const std::size_t n = p.labels.size();
  const double slot = n ? pw / static_cast<double>(n) : pw;
  for (std::size_t i = 0; i < n; ++i) {
    const double cx = f.left + slot * (static_cast<double>(i) + 0.5);
    const double v = i < p.values.size() ? p.values[i] : std::nan("");
    if (std::isfinite(v)) {
      out << "<rect x=\"" << num(cx - slot * 0.35) << "\" y=\"" << num(sy(v)) << "\" width=\""
          << num(slot * 0.7) << "\" height=\"" << num(f.top + ph - sy(v)) << "\" fill=\""
          << p.colour << "\"/>\n<text x=\"" << num(cx) << "\" y=\"" << num(sy(v) - 4)
          << "\" text-anchor=\"middle\">" << num(v, p.decimals) << "</text>\n";
    } else {
      out << "<text x=\"" << num(cx) << "\" y=\"" << num(f.top + ph - 4)
          << "\" text-anchor=\"middle\" fill=\"#888\">n/a</text>\n";
    }
    out << "<text x=\"" << num(cx) << "\" y=\"" << num(f.top + ph + 16)
        << "\" text-anchor=\"middle\">" << detail::escape(p.labels[i]) << "</text>\n";
  }
  out << "<rect x=\"" << num(f.left) << "\" y=\"" << num(f.top) << "\" width=\"" << num(pw)
      << "\" height=\"" << num(ph) << "\" fill=\"none\" stroke=\"black\"/>\n";
  out << "<text transform=\"translate(16 " << num(f.top + ph / 2)
      << ") rotate(-90)\" text-anchor=\"middle\">" << detail::escape(p.y_label) << "</text>\n";
  out << "</svg>\n";
  return out.str();
}

/// Writes `text` to `path` whole or not at all (common/atomic_output.hpp); throws
/// std::runtime_error naming the file on failure.
inline void write_text(const std::string& path, const std::string& text) {
  atomic_output out(path);
  out.stream() << text;
  out.commit();
}

}  // namespace articulate::io::svg
