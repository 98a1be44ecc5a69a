// The Rational Function Model (Gong & Zhang 2003, eq. 1-3), stored the way
// RPC00B and GDAL's RPC metadata domain store it.
//
// Conventions (the ones users see are documented in docs/conventions.md):
// * Ground: longitude and latitude in degrees, height in metres above the
//   WGS84 ellipsoid, unless `ground_crs` names another CRS (later issues).
// * Image offsets (line_off, samp_off) follow RPC00B: (0,0) is the CENTRE of
//   the first pixel. Functions that return image coordinates return GDAL's
//   convention, (0,0) = top-left CORNER of the top-left pixel, i.e. RPC + 0.5,
//   exactly as GDAL's RPC transformer does.
// * Coefficients are in RPC00B term order (polynomial_terms.hpp).
#pragma once

#include <array>
#include <optional>
#include <string>

#include "rfm/model/affine_correction.hpp"
#include "rfm/model/brown_conrady_distortion.hpp"
#include "rfm/model/correction_grid.hpp"
#include "rfm/model/inverse_rfm.hpp"
#include "rfm/model/polynomial_terms.hpp"
#include "rfm/util/error.hpp"

namespace rfm {

using Coefficients = std::array<double, kTermCount>;

/// The paper's three variants: separate denominators (p2 != p4), a common one
/// (p2 = p4), none (p2 = p4 = 1, a plain polynomial).
enum class Denominator { Separate, Common, None };

const char* to_string(Denominator d);
/// Parses "separate", "common" or "none"; throws rfm::Error (usage, option
/// FitOptions.denominator) otherwise.
Denominator denominator_from_string(const std::string& s);

/// Offsets and scales that map ground and image coordinates to [-1, 1].
struct Normalization {
  double line_off = 0.0, samp_off = 0.0, lat_off = 0.0, lon_off = 0.0, height_off = 0.0;
  double line_scale = 1.0, samp_scale = 1.0, lat_scale = 1.0, lon_scale = 1.0, height_scale = 1.0;
};

/// A box on the ground (degrees, metres).
struct GroundBox {
  double min_lon = 0.0, max_lon = 0.0, min_lat = 0.0, max_lat = 0.0;
  double min_height = 0.0, max_height = 0.0;
};

/// A box in the image, GDAL pixel convention (corner based), in pixels.
struct ImageBox {
  double min_col = 0.0, max_col = 0.0, min_row = 0.0, max_row = 0.0;
};

/// GDAL's half-pixel shift: GDAL image coordinate = RPC coordinate + 0.5.
constexpr double kRpcToGdalPixelShift = 0.5;

struct RfmModel {
  Normalization norm;
  Coefficients line_num{}, line_den{}, samp_num{}, samp_den{};

  /// ERR_BIAS and ERR_RAND in metres per horizontal axis; -1 when unknown.
  double err_bias = -1.0;
  double err_rand = -1.0;

  /// An explicit validity domain when the source gives one (MIN_LONG...,
  /// DIMAP validity domains); otherwise the domain is offset +- scale.
  std::optional<GroundBox> ground_validity;
  std::optional<ImageBox> image_validity;

  /// The image-space affine correction of the affine-corrected RFM
  /// (affine_correction.hpp), JSON key "affine_correction". The plain
  /// evaluators (ground_to_image, ImageToGround) ignore it; RfmTransformer
  /// applies it. Only the JSON format can store it.
  std::optional<AffineCorrection> affine_correction;
  /// The lens distortion and the residual correction grid of the
  /// image-space-corrected RFM (image_correction.hpp: image =
  /// affine^-1(grid(distortion(RFM)))), JSON keys "distortion" and
  /// "correction_grid". Like the affine correction: ignored by the plain
  /// evaluators, applied by RfmTransformer, stored only by the JSON format.
  std::optional<BrownConradyDistortion> distortion;
  std::optional<CorrectionGrid> correction_grid;

  /// The CRS of the ground coordinates (JSON "ground_crs"), when not WGS 84
  /// lon/lat/ellipsoidal height (empty): a geographic or projected CRS,
  /// horizontal only (heights stay ellipsoidal), in its east/north order, the
  /// RFM's "lon" being x (easting). The plain evaluators take coordinates in
  /// this CRS; RfmTransformer converts from and to WGS 84. Only the JSON
  /// format can store it.
  std::string ground_crs;

  /// A fitted inverse RFM (inverse_rfm.hpp, JSON "inverse"): RfmTransformer
  /// starts the exact Newton inverse from it.
  std::optional<InverseRfm> inverse;

  /// Where the model was read from (path) and in which format ("RPB", ...).
  std::string source_path;
  std::string source_format;

  /// Highest total degree (1..3) among the non-zero coefficients.
  int order() const;
  /// The variant, from the coefficients: None when both denominators are 1,
  /// Common when they are equal, Separate otherwise.
  Denominator denominator() const;
  /// The ground domain: the explicit validity box or offset +- scale.
  GroundBox ground_domain() const;
  /// The image domain in GDAL pixel convention: the explicit validity box or
  /// offset +- scale (shifted by +0.5).
  ImageBox image_domain() const;

  /// Throws rfm::Error (invalid content at `where` and the key) unless every value is
  /// finite, every scale non-zero, and both denominators non-zero at the
  /// domain centre.
  void validate(const ErrorLocation& where) const;
};

/// Whether GDAL's RPC (RPC00B, the RPC metadata domain, .RPB and _RPC.TXT)
/// holds the model exactly: no image-space correction (affine, distortion,
/// correction grid), ground coordinates WGS 84
/// longitude, latitude and ellipsoidal height (no ground CRS). A fitted
/// inverse does not count: it is only the Newton start, and dropping it
/// changes no result. Models that are not plain need the JSON format and the
/// rfm transformer (rfm eval, rfm ortho, the GDAL plugin).
bool is_plain_rpc00b(const RfmModel& model);

}  // namespace rfm
