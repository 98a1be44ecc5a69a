// A digital elevation model from any GDAL raster, sampled at WGS84 lon/lat and
// returning heights above the WGS84 ellipsoid, the height reference of the RFM.
//
// * Horizontal: lon/lat (EPSG:4326, lon first) go through PROJ to the DEM's
//   CRS, then through the inverse geotransform to pixel coordinates.
// * Vertical: when the DEM's CRS has a vertical component (a compound CRS such
//   as "WGS 84 + EGM96 height", or one given by DemOptions::vertical_crs), the
//   height is converted to ellipsoidal with PROJ. If PROJ lacks the grid for
//   that conversion, the constructor throws rfm::Error naming the grid and how
//   to get it, rather than silently using a "ballpark" (zero) geoid. A DEM whose
//   CRS is purely horizontal is taken as ellipsoidal, as GDAL's RPC_DEM does;
//   many SRTM/Copernicus GeoTIFFs are in fact geoid heights without saying so:
//   declare them with vertical_crs ("EPSG:5773" for EGM96, "EPSG:3855" for
//   EGM2008).
//
// * Geographic DEMs: a longitude outside the DEM's span is tried again 360
//   degrees west or east: lon 180.02 on a DEM from -180 to 180 reads at
//   -179.98, as GDAL's RPC_DEM does; -179.98 on a DEM from 0 to 360 reads at
//   180.02 (GDAL 3.6 fails there).
//
// Memory: a DEM of up to 128 MB (heights as float when the band's type fits in
// one exactly, else double) is read whole once and shared by clones and by
// every Dem of the same unchanged file alive at the same time; a larger
// one is read in 256 x 256 tiles through a cache of 32 MB per Dem (clone), so
// a continent-sized VRT works in bounded memory. Its height bounds then come
// from the band's statistics or GDAL's approximate minimum and maximum,
// widened by a quarter of the range on each side.
//
// Speed: when the DEM's horizontal CRS is WGS84 lon/lat (EPSG:4326), lon/lat
// map to DEM pixels through the inverse geotransform alone, without PROJ; the
// batch sample() transforms points with proj_trans_generic otherwise.
//
// Thread safety: every const method may be called from several threads at
// once. A whole-read lon/lat DEM without vertical conversion is read without
// any lock; PROJ calls and the tile cache are guarded by a mutex of the Dem,
// so for throughput give each thread its own clone(), which shares the whole-
// read heights and has its own PROJ objects, tile cache and GDAL dataset.
#pragma once

#include <cstddef>
#include <cstdint>
#include <memory>
#include <optional>
#include <string>

namespace rfm {

enum class DemInterpolation { Bilinear, Cubic };

struct DemOptions {
  int band = 1;
  /// Cubic = Keys cubic convolution (a = -0.5) on 4x4 cells; where one of them
  /// has no data it falls back to bilinear.
  DemInterpolation interpolation = DemInterpolation::Bilinear;
  /// Height (metres above the ellipsoid) returned where the DEM has no data or
  /// does not cover the point; without it those points fail.
  std::optional<double> fallback_height;
  /// The user asserts the heights are above the WGS84 ellipsoid, whatever the
  /// DEM's CRS says (no vertical conversion).
  bool assume_ellipsoidal = false;
  /// A vertical CRS for a DEM whose CRS lacks one, e.g. "EPSG:5773" (EGM96
  /// height); any string PROJ accepts. Empty: use the DEM's CRS as it is.
  std::string vertical_crs;
  /// Overrides the band's nodata value.
  std::optional<double> nodata;
};

enum class DemStatus : std::uint8_t {
  Ok = 0,
  Fallback,  ///< no data or outside, DemOptions::fallback_height returned
  NoData,    ///< the DEM has no data there
  Outside,   ///< the point is outside the DEM
};
const char* to_string(DemStatus status);

struct DemSample {
  double height = 0.0;  ///< metres above the WGS84 ellipsoid
  DemStatus status = DemStatus::Outside;
  bool ok() const { return status == DemStatus::Ok || status == DemStatus::Fallback; }
};

class Dem {
 public:
  /// Opens `path` with GDAL and reads the band (or its georeferencing only,
  /// for a tiled DEM). Throws rfm::Error (naming the
  /// path) when GDAL cannot open it, it has no CRS or geotransform, or the
  /// vertical conversion cannot be built.
  explicit Dem(const std::string& path, DemOptions options = {});
  ~Dem();
  Dem(const Dem&) = delete;
  Dem& operator=(const Dem&) = delete;

  /// An independent copy for another thread: shares the heights, has its own
  /// PROJ objects.
  std::unique_ptr<Dem> clone() const;

  /// Ellipsoidal height at WGS84 lon/lat (degrees).
  DemSample sample(double lon, double lat) const;
  /// The same at DEM pixel coordinates (GDAL convention, from to_pixel()):
  /// sample(lon, lat) == sample_pixel(to_pixel(lon, lat)). Lets a caller that
  /// interpolates pixel positions along a row skip the PROJ call.
  DemSample sample_pixel(double x, double y) const;
  /// n points; `status` may be nullptr. Failed points get NaN.
  void sample(std::size_t n, const double* lon, const double* lat, double* height,
              DemStatus* status) const;
  /// n points at DEM pixel coordinates; `status` may be nullptr. Failed points
  /// get NaN (unless there is a fallback height).
  void sample_pixels(std::size_t n, const double* x, const double* y, double* height,
                     DemStatus* status) const;

  /// DEM pixel coordinates (GDAL convention, corner based) of a lon/lat; false
  /// when the transformation fails.
  bool to_pixel(double lon, double lat, double& x, double& y) const;

  /// Bounds of the ellipsoidal heights the DEM can return (valid data, the
  /// vertical conversion and the fallback height included); metres.
  double min_height() const { return min_height_; }
  double max_height() const { return max_height_; }

  int width() const;
  int height() const;
  const std::string& path() const { return path_; }
  /// True when heights are converted by PROJ from a vertical datum.
  bool converts_vertical() const { return converts_vertical_; }
  const DemOptions& options() const { return options_; }

  // Implementation (dem.cpp): the shared georeferencing and heights, and the
  // per-Dem PROJ objects and tile cache.
  struct Raster;
  struct State;

 private:
  Dem(const Dem& from, int /*clone tag*/);
  // The unguarded steps; callers hold the State's mutex when locks_ says so.
  bool map_to_pixel(double mx, double my, double& x, double& y) const;
  bool to_pixel_unlocked(double lon, double lat, double& x, double& y) const;
  DemSample sample_pixel_unlocked(double x, double y) const;
  DemSample sample_raw(double x, double y) const;
  bool batch_bilinear(std::size_t n, const double* x, const double* y, double* height,
                      const DemStatus* status) const;

  std::string path_;
  DemOptions options_;
  std::shared_ptr<const Raster> raster_;
  std::unique_ptr<State> state_;
  bool converts_vertical_ = false;
  bool geographic_ = false;  ///< the DEM's horizontal CRS is geographic (longitude wrap)
  bool projects_ = false;    ///< lon/lat -> DEM CRS needs PROJ
  bool locks_ = false;       ///< PROJ calls or the tile cache: take the State's mutex
  double min_height_ = 0.0, max_height_ = 0.0;
};

}  // namespace rfm
