#include "rfm/fit/gcp_plot.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <sstream>

namespace rfm {
namespace {

std::string escaped(const std::string& s) {
  std::string out;
  for (char c : s) {
    switch (c) {
      case '&':
        out += "&amp;";
        break;
      case '<':
        out += "&lt;";
        break;
      case '>':
        out += "&gt;";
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

std::string num(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.2f", v);
  return buf;
}

// 1, 2 or 5 times a power of ten, at most v.
double nice_below(double v) {
  if (!(v > 0.0)) return 1.0;
  const double p = std::pow(10.0, std::floor(std::log10(v)));
  for (double m : {5.0, 2.0, 1.0})
    if (m * p <= v) return m * p;
  return p;
}

const char* kind_class(PlotPoint::Kind k) {
  return k == PlotPoint::Kind::Control ? "control"
         : k == PlotPoint::Kind::Check ? "check"
                                       : "removed";
}

}  // namespace

std::string gcp_plot_svg(const GcpPlot& plot) {
  const double panel_w = 420.0, margin = 30.0, top = 50.0;
  const double fw = std::max(plot.frame.max_col - plot.frame.min_col, 1.0);
  const double fh = std::max(plot.frame.max_row - plot.frame.min_row, 1.0);
  const double s = panel_w / std::max(fw, fh);  // SVG units per image pixel
  const double panel_h = fh * s;
  // One vector scale: the largest residual (95th percentile) spans a tenth
  // of the panel.
  std::vector<double> norms;
  for (const PlotPanel& p : plot.panels)
    for (const PlotPoint& q : p.points) norms.push_back(std::hypot(q.dcol, q.drow));
  std::sort(norms.begin(), norms.end());
  const double big = norms.empty() ? 1.0 : std::max(norms[norms.size() * 95 / 100], 1e-3);
  const double vs = 0.1 * panel_w / big;  // SVG units per residual pixel
  const double bar_px = nice_below(big);
  const std::size_t np = std::max<std::size_t>(plot.panels.size(), 1);
  const double chart_h =
      plot.scores.empty() ? 0.0 : 30.0 + 16.0 * static_cast<double>(plot.scores.size());
  const double width = margin + static_cast<double>(np) * (panel_w + margin);
  const double height = top + panel_h + 80.0 + chart_h;

  std::ostringstream os;
  os << "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n"
     << "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"" << num(width) << "\" height=\""
     << num(height) << "\" viewBox=\"0 0 " << num(width) << " " << num(height) << "\">\n"
     << "<style>text{font-family:sans-serif;font-size:12px}"
        ".frame{fill:#fafafa;stroke:#444}.residual{stroke-width:1.5}"
        ".control{stroke:#1f5fbf;fill:#1f5fbf}.check{stroke:#1a9641;fill:none}"
        ".removed{stroke:#d7191c;fill:#d7191c}.bar{fill:#9ab}.chosen{fill:#1f5fbf}</style>\n"
     << "<defs>";
  for (const char* k : {"control", "check", "removed"})
    os << "<marker id=\"head-" << k
       << "\" viewBox=\"0 0 10 10\" refX=\"10\" refY=\"5\" markerWidth=\"5\" markerHeight=\"5\" "
          "orient=\"auto\"><path d=\"M0,0 L10,5 L0,10 z\" class=\""
       << k << "\"/></marker>";
  os << "</defs>\n<text x=\"" << num(margin) << "\" y=\"20\" style=\"font-size:15px\">"
     << escaped(plot.title) << "</text>\n";
  for (std::size_t k = 0; k < plot.panels.size(); ++k) {
    const PlotPanel& p = plot.panels[k];
    const double x0 = margin + static_cast<double>(k) * (panel_w + margin), y0 = top;
    os << "<g class=\"panel\"><text x=\"" << num(x0) << "\" y=\"" << num(y0 - 6) << "\">"
       << escaped(p.title) << "</text>\n<rect class=\"frame\" x=\"" << num(x0) << "\" y=\""
       << num(y0) << "\" width=\"" << num(fw * s) << "\" height=\"" << num(panel_h) << "\"/>\n";
    for (const PlotPoint& q : p.points) {
      const double x = x0 + (q.col - plot.frame.min_col) * s,
                   y = y0 + (q.row - plot.frame.min_row) * s;
      const char* c = kind_class(q.kind);
      os << "<line class=\"residual " << c << "\" data-id=\"" << escaped(q.id) << "\" x1=\""
         << num(x) << "\" y1=\"" << num(y) << "\" x2=\"" << num(x + q.dcol * vs) << "\" y2=\""
         << num(y + q.drow * vs) << "\" marker-end=\"url(#head-" << c << ")\"><title>"
         << escaped(q.id) << ": " << num(std::hypot(q.dcol, q.drow)) << " px</title></line>";
      if (q.kind == PlotPoint::Kind::Removed)
        os << "<path class=\"removed\" d=\"M" << num(x - 3) << "," << num(y - 3) << " L"
           << num(x + 3) << "," << num(y + 3) << " M" << num(x - 3) << "," << num(y + 3) << " L"
           << num(x + 3) << "," << num(y - 3) << "\"/>\n";
      else if (q.kind == PlotPoint::Kind::Check)
        os << "<rect class=\"check\" x=\"" << num(x - 2.5) << "\" y=\"" << num(y - 2.5)
           << "\" width=\"5\" height=\"5\"/>\n";
      else
        os << "<circle class=\"control\" cx=\"" << num(x) << "\" cy=\"" << num(y)
           << "\" r=\"2\"/>\n";
    }
    os << "</g>\n";
  }
  // Scale bar and legend.
  const double ly = top + panel_h + 25.0;
  os << "<g class=\"scale\"><line x1=\"" << num(margin) << "\" y1=\"" << num(ly) << "\" x2=\""
     << num(margin + bar_px * vs) << "\" y2=\"" << num(ly)
     << "\" stroke=\"#000\" stroke-width=\"3\"/>"
     << "<text x=\"" << num(margin + bar_px * vs + 8) << "\" y=\"" << num(ly + 4) << "\">"
     << num(bar_px) << " px residual</text></g>\n"
     << "<g class=\"legend\"><circle class=\"control\" cx=\"" << num(margin + 4) << "\" cy=\""
     << num(ly + 22) << "\" r=\"3\"/><text x=\"" << num(margin + 12) << "\" y=\"" << num(ly + 26)
     << "\">control</text><rect class=\"check\" x=\"" << num(margin + 80) << "\" y=\""
     << num(ly + 19) << "\" width=\"6\" height=\"6\"/><text x=\"" << num(margin + 92) << "\" y=\""
     << num(ly + 26) << "\">check</text><path class=\"removed\" d=\"M" << num(margin + 150) << ","
     << num(ly + 19) << " l6,6 m-6,0 l6,-6\"/><text x=\"" << num(margin + 162) << "\" y=\""
     << num(ly + 26) << "\">removed (outlier)</text></g>\n";
  if (!plot.scores.empty()) {
    double worst = 0.0;
    for (const auto& sc : plot.scores)
      if (std::isfinite(sc.second)) worst = std::max(worst, sc.second);
    const double cy = top + panel_h + 70.0;
    os << "<g class=\"scores\"><text x=\"" << num(margin) << "\" y=\"" << num(cy) << "\">"
       << escaped(plot.score_title) << "</text>\n";
    for (std::size_t i = 0; i < plot.scores.size(); ++i) {
      const auto& [label, v] = plot.scores[i];
      const double y = cy + 8.0 + 16.0 * static_cast<double>(i);
      const double w = std::isfinite(v) && worst > 0.0 ? 250.0 * v / worst : 0.0;
      os << "<text x=\"" << num(margin) << "\" y=\"" << num(y + 11) << "\">" << escaped(label)
         << "</text><rect class=\"" << (label == plot.chosen ? "chosen" : "bar") << "\" x=\""
         << num(margin + 200) << "\" y=\"" << num(y) << "\" width=\"" << num(w)
         << "\" height=\"12\"/><text x=\"" << num(margin + 206 + w) << "\" y=\"" << num(y + 11)
         << "\">" << (std::isfinite(v) ? num(v) : std::string("-")) << "</text>\n";
    }
    os << "</g>\n";
  }
  os << "</svg>\n";
  return os.str();
}

}  // namespace rfm
