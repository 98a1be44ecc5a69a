// What `rfm info` tells about a model: the variant, normalization, validity
// domain, footprint, error estimates, source, and warnings (a denominator
// that changes sign inside the domain makes the model blow up there).
#pragma once

#include <array>
#include <optional>
#include <string>
#include <vector>

#include "rfm/model/footprint.hpp"
#include "rfm/model/points.hpp"
#include "rfm/model/rfm_model.hpp"

namespace rfm {

struct ModelDescription {
  int order = 3;
  Denominator denominator = Denominator::Separate;
  Normalization norm;
  GroundBox ground_domain;
  ImageBox image_domain;
  /// Where the footprint's image box comes from: the image itself (its size
  /// from the dataset), the model's image validity box, or (neither known)
  /// the normalization box, offset +- scale.
  enum class FootprintImage { Image, Validity, Normalization };
  FootprintImage footprint_from = FootprintImage::Normalization;
  ImageBox footprint_image;
  /// The corners of footprint_image (top-left, top-right, bottom-right,
  /// bottom-left) on the ground at the lowest and the highest domain height
  /// (footprint.hpp); the same as footprints[0] and footprints[1].
  std::vector<Footprint> footprints;
  std::array<GroundPoint, 4> footprint_low{}, footprint_high{};
  std::array<bool, 4> footprint_low_ok{}, footprint_high_ok{};
  /// The source's validity box (MIN/MAX_LAT/LONG) encloses no area (often
  /// all zero): ignored, ground_domain is the normalization box.
  bool degenerate_validity_box = false;
  double err_bias = -1.0, err_rand = -1.0;
  std::string source_path, source_format;
  /// What GDAL's RPC cannot hold (JSON models only): shown, and the
  /// footprint is computed with the plain RFM (a note says so).
  std::optional<AffineCorrection> affine_correction;
  std::string ground_crs;
  bool has_inverse = false;
  /// Smallest |denominator| relative to its value at the centre, over a
  /// dense grid of the domain; negative when a denominator changes sign.
  double line_den_min_ratio = 1.0, samp_den_min_ratio = 1.0;
  std::vector<std::string> warnings;
};

/// `image`: the image's box (0, width, 0, height) when the model comes with
/// its image (a GDAL dataset); else the footprint is that of the model's
/// image validity box or, without one, of its normalization box.
ModelDescription describe_model(const RfmModel& model,
                                const std::optional<ImageBox>& image = std::nullopt);
const char* to_string(ModelDescription::FootprintImage from);

/// Human-readable text, like gdalinfo.
std::string description_to_text(const ModelDescription& d);
/// Machine-readable JSON (documented in docs/cli.md).
std::string description_to_json(const ModelDescription& d);

}  // namespace rfm
