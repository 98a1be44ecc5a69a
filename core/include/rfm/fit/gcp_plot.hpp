// The picture of a GCP fit or refinement: the image frame with each GCP's
// residual vector (control, check and removed points in distinct marks, one
// scale bar in pixels), one panel per stage (before / after a refinement),
// and a bar per candidate's cross-validation score. A self-contained SVG.
#pragma once

#include <string>
#include <utility>
#include <vector>

#include "rfm/model/rfm_model.hpp"

namespace rfm {

struct PlotPoint {
  enum class Kind { Control, Check, Removed };
  std::string id;
  double col = 0.0, row = 0.0;    ///< measured position, GDAL pixels
  double dcol = 0.0, drow = 0.0;  ///< residual model - measured, px
  Kind kind = Kind::Control;
};

struct PlotPanel {
  std::string title;  ///< e.g. "after refinement"
  std::vector<PlotPoint> points;
};

struct GcpPlot {
  std::string title;
  ImageBox frame;
  std::vector<PlotPanel> panels;
  /// Candidate label and score (px); the chosen one is marked.
  std::vector<std::pair<std::string, double>> scores;
  std::string chosen;
  std::string score_title = "cross-validation RMS (px)";
};

/// The SVG document. Every point is one <line class="residual"> (with an
/// arrow head) and one mark; the panels share one vector scale.
std::string gcp_plot_svg(const GcpPlot& plot);

}  // namespace rfm
