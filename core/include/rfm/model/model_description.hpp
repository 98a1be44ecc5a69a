// What `rfm info` tells about a model: the variant, normalization, validity
// domain, footprint, error estimates, source, and warnings (a denominator
// that changes sign inside the domain makes the model blow up there).
#pragma once

#include <array>
#include <optional>
#include <string>
#include <vector>

#include "rfm/model/points.hpp"
#include "rfm/model/rfm_model.hpp"

namespace rfm {

struct ModelDescription {
  int order = 3;
  Denominator denominator = Denominator::Separate;
  Normalization norm;
  GroundBox ground_domain;
  ImageBox image_domain;
  /// Image corners (top-left, top-right, bottom-right, bottom-left of the
  /// image domain) on the ground at the lowest and the highest domain height.
  std::array<GroundPoint, 4> footprint_low{}, footprint_high{};
  std::array<bool, 4> footprint_low_ok{}, footprint_high_ok{};
  double err_bias = -1.0, err_rand = -1.0;
  std::string source_path, source_format;
  /// What GDAL's RPC cannot hold (JSON models only): shown, and the
  /// footprint is computed with the plain RFM (a note says so).
  std::optional<AffineCorrection> affine_correction;
  /// The lens distortion and the correction grid (image_correction.hpp),
  /// with the largest displacement each makes over the image domain (px).
  std::optional<BrownConradyDistortion> distortion;
  double distortion_max_px = 0.0;
  std::optional<CorrectionGrid> correction_grid;
  double correction_grid_max_px = 0.0;
  std::string ground_crs;
  bool has_inverse = false;
  /// Smallest |denominator| relative to its value at the centre, over a
  /// dense grid of the domain; negative when a denominator changes sign.
  double line_den_min_ratio = 1.0, samp_den_min_ratio = 1.0;
  std::vector<std::string> warnings;
};

ModelDescription describe_model(const RfmModel& model);

/// Human-readable text, like gdalinfo.
std::string description_to_text(const ModelDescription& d);
/// Machine-readable JSON (documented in docs/cli.md).
std::string description_to_json(const ModelDescription& d);

}  // namespace rfm
