// The native part of the Python module `rfm` (package rfm, module rfm._rfm):
// a thin layer over the public core API. Numbers go in and out as 1-D
// contiguous float64 numpy arrays (the pure-Python layer broadcasts and
// reshapes), heavy calls release the GIL, and rfm::Error becomes the Python
// exception of its kind (rfm/errors.py).
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>
#include <sys/mman.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <memory>
#include <mutex>
#include <new>
#include <optional>
#include <string>
#include <vector>

#include "rfm/fit/fit_job_json.hpp"
#include "rfm/fit/gcp_fit_job.hpp"
#include "rfm/fit/refine_job.hpp"
#include "rfm/fit/sensor_fit.hpp"
#include "rfm/formats/model_image.hpp"
#include "rfm/formats/model_io.hpp"
#include "rfm/formats/rpc_metadata.hpp"
#include "rfm/gdal/ortho_report.hpp"
#include "rfm/gdal/orthorectify.hpp"
#include "rfm/model/footprint.hpp"
#include "rfm/model/footprint_geojson.hpp"
#include "rfm/model/ground_to_image.hpp"
#include "rfm/model/image_to_ground.hpp"
#include "rfm/model/model_description.hpp"
#include "rfm/terrain/dem.hpp"
#include "rfm/terrain/dem_intersection.hpp"
#include "rfm/transform/rfm_transformer.hpp"
#include "rfm/util/error.hpp"
#include "rfm/version.hpp"

namespace py = pybind11;

namespace {

using Array = py::array_t<double, py::array::c_style | py::array::forcecast>;

/// Status code of a point that a transformer for a model GDAL's RPC cannot
/// hold failed to compute: it gives no finer reason.
constexpr std::uint8_t kFailedStatus = 255;

/// A model and the solvers built from it on first use (under the GIL, so
/// that concurrent calls see them built once; solving is const and
/// thread-safe).
class Model {
 public:
  explicit Model(rfm::RfmModel m, std::optional<rfm::ImageBox> image = std::nullopt)
      : model_(std::move(m)), image_(image) {}

  const rfm::RfmModel& model() const { return model_; }
  /// The image the model was read with (a GDAL raster), as `rfm info` uses it.
  const std::optional<rfm::ImageBox>& image() const { return image_; }
  rfm::ModelDescription describe() const { return rfm::describe_model(model_, image_); }
  bool plain() const { return rfm::is_plain_rpc00b(model_); }

  const rfm::ImageToGround& inverse() {
    if (!inverse_) inverse_ = std::make_shared<rfm::ImageToGround>(model_);
    return *inverse_;
  }
  /// Models GDAL's RPC cannot hold (affine correction, ground CRS) are
  /// evaluated as `rfm eval` evaluates them: through RfmTransformer.
  const rfm::RfmTransformer& transformer() {
    if (!transformer_)
      transformer_ = std::make_shared<rfm::RfmTransformer>(model_, rfm::RfmTransformerOptions{});
    return *transformer_;
  }

 private:
  rfm::RfmModel model_;
  std::optional<rfm::ImageBox> image_;
  std::shared_ptr<rfm::ImageToGround> inverse_;
  std::shared_ptr<rfm::RfmTransformer> transformer_;
};

std::size_t common_size(std::initializer_list<const Array*> arrays) {
  const std::size_t n = static_cast<std::size_t>((*arrays.begin())->size());
  for (const Array* a : arrays)
    if (a->ndim() != 1 || static_cast<std::size_t>(a->size()) != n)
      throw rfm::Error(rfm::ErrorKind::Usage, rfm::ErrorLocation(),
                       "expected 1-D arrays of one length (rfm's Python layer broadcasts them)");
  return n;
}

/// Buffers of freed output arrays, kept for the next call: a 1e6-point call
/// would otherwise spend as long faulting in and zeroing fresh pages (glibc
/// hands arrays this big back to the system on free) as computing. Buffers
/// of 1 MiB and more, sizes rounded up to 2 MiB (huge pages where the system
/// allows them), at most kCachedBytes kept; thread-safe, and never
/// destroyed, so that arrays outliving the module can still return theirs.
class OutputCache {
 public:
  static OutputCache& instance() {
    static OutputCache* cache = new OutputCache;
    return *cache;
  }

  /// A new array of n doubles.
  Array array(std::size_t n) {
    const std::size_t bytes = n * sizeof(double);
    if (bytes < kMinBytes) return Array(static_cast<py::ssize_t>(n));
    const std::size_t size = (bytes + kHugePage - 1) / kHugePage * kHugePage;
    void* p = take(size);
    if (!p) {
      if (posix_memalign(&p, kHugePage, size) != 0) throw std::bad_alloc();
      madvise(p, size, MADV_HUGEPAGE);
    }
    auto* block = new Block{p, size};
    py::capsule owner(block, [](void* b) {
      auto* blk = static_cast<Block*>(b);
      OutputCache::instance().give(blk->data, blk->size);
      delete blk;
    });
    return Array(static_cast<py::ssize_t>(n), static_cast<double*>(p), owner);
  }

 private:
  struct Block {
    void* data;
    std::size_t size;
  };
  static constexpr std::size_t kMinBytes = std::size_t{1} << 20;
  static constexpr std::size_t kHugePage = std::size_t{2} << 20;
  static constexpr std::size_t kCachedBytes = std::size_t{128} << 20;

  void* take(std::size_t size) {
    const std::lock_guard<std::mutex> lock(mutex_);
    for (auto it = free_.begin(); it != free_.end(); ++it)
      if (it->size == size) {
        void* p = it->data;
        cached_ -= size;
        free_.erase(it);
        return p;
      }
    return nullptr;
  }
  void give(void* p, std::size_t size) {
    {
      const std::lock_guard<std::mutex> lock(mutex_);
      // The newest buffers are kept: the next call most likely wants their size.
      while (!free_.empty() && cached_ + size > kCachedBytes) {
        std::free(free_.front().data);
        cached_ -= free_.front().size;
        free_.erase(free_.begin());
      }
      if (cached_ + size <= kCachedBytes) {
        free_.push_back({p, size});
        cached_ += size;
        return;
      }
    }
    std::free(p);
  }

  std::mutex mutex_;
  std::vector<Block> free_;
  std::size_t cached_ = 0;
};

Array new_array(std::size_t n) {
  return OutputCache::instance().array(n);
}

/// Points per batch call: the failure pass then reads what the kernel has
/// just written while it is still in cache.
constexpr std::size_t kChunk = 4096;

/// Whether any of the n values in c or r is not finite, without a branch per
/// point (the common case has none): adding one to the exponent field of a
/// double carries into the sign bit only when the field is all ones (inf,
/// NaN). Two lanes at a time (vector extensions; SSE2 on every x86-64).
bool any_non_finite(std::size_t n, const double* c, const double* r) {
  typedef std::uint64_t Lanes __attribute__((vector_size(16)));
  constexpr std::uint64_t kExponent = 0x7ff0000000000000ULL, kOne = 0x0010000000000000ULL;
  Lanes acc = {0, 0};
  std::size_t i = 0;
  for (; i + 2 <= n; i += 2) {
    Lanes a, b;
    std::memcpy(&a, c + i, sizeof a);
    std::memcpy(&b, r + i, sizeof b);
    acc |= ((a & kExponent) + kOne) | ((b & kExponent) + kOne);
  }
  std::uint64_t tail = acc[0] | acc[1];
  for (; i < n; ++i) {
    std::uint64_t a, b;
    std::memcpy(&a, c + i, sizeof a);
    std::memcpy(&b, r + i, sizeof b);
    tail |= ((a & kExponent) + kOne) | ((b & kExponent) + kOne);
  }
  return (tail >> 63) != 0;
}

/// The output array of n doubles: `out` when given (1-D, contiguous,
/// writable float64 of n elements; the Python layer checks the shape), else
/// a new one.
Array output(const py::object& out, std::size_t n, const char* name) {
  if (out.is_none()) return new_array(n);
  auto a = py::reinterpret_borrow<py::array>(out);
  if (!py::isinstance<py::array_t<double>>(out) || a.ndim() != 1 ||
      static_cast<std::size_t>(a.size()) != n || !a.writeable() ||
      !(a.flags() & py::array::c_style))
    throw rfm::Error(
        rfm::ErrorKind::Usage, rfm::ErrorLocation().with_option(name),
        "expected a writable C-contiguous float64 array of " + std::to_string(n) + " elements");
  return py::reinterpret_borrow<Array>(out);
}

/// (col, row, status): status 0 where the point was computed, 1 where a
/// denominator is zero or the transformer failed (NaN there); status is None
/// unless asked for. col and row are written into out_col / out_row when
/// given.
py::tuple project(Model& self, const Array& lon, const Array& lat, const Array& h, bool want_status,
                  const py::object& out_col, const py::object& out_row) {
  const std::size_t n = common_size({&lon, &lat, &h});
  Array col = output(out_col, n, "out"), row = output(out_row, n, "out");
  py::array_t<std::uint8_t> status(static_cast<py::ssize_t>(want_status ? n : 0));
  const double *x = lon.data(), *y = lat.data(), *z = h.data();
  double *c = col.mutable_data(), *r = row.mutable_data();
  std::uint8_t* s = want_status ? status.mutable_data() : nullptr;
  if (self.plain()) {
    const rfm::RfmModel& m = self.model();
    py::gil_scoped_release release;
    for (std::size_t i0 = 0; i0 < n; i0 += kChunk) {
      const std::size_t len = std::min(kChunk, n - i0);
      double *cc = c + i0, *rr = r + i0;
      rfm::ground_to_image(m, len, x + i0, y + i0, z + i0, cc, rr);
      if (!any_non_finite(len, cc, rr)) {
        if (s) std::fill(s + i0, s + i0 + len, std::uint8_t{0});
        continue;
      }
      for (std::size_t i = 0; i < len; ++i) {
        const bool ok = std::isfinite(cc[i]) && std::isfinite(rr[i]);
        if (s) s[i0 + i] = ok ? 0 : 1;
        if (!ok) cc[i] = rr[i] = NAN;
      }
    }
  } else {
    const rfm::RfmTransformer& t = self.transformer();
    py::gil_scoped_release release;
    for (std::size_t i = 0; i < n; ++i) {
      const bool ok = t.ground_to_image_at(x[i], y[i], z[i], c[i], r[i]);
      if (s) s[i] = ok ? 0 : 1;
      if (!ok) c[i] = r[i] = NAN;
    }
  }
  return py::make_tuple(col, row, want_status ? py::object(status) : py::none());
}

/// (lon, lat, h, status) at given heights: status is rfm::InverseStatus (0 =
/// converged), or kFailedStatus for models that are not plain RPC00B.
py::tuple localize(Model& self, const Array& col, const Array& row, const Array& h) {
  const std::size_t n = common_size({&col, &row, &h});
  Array lon = new_array(n), lat = new_array(n), height = new_array(n);
  py::array_t<std::uint8_t> status(static_cast<py::ssize_t>(n));
  const double *c = col.data(), *r = row.data(), *z = h.data();
  double *x = lon.mutable_data(), *y = lat.mutable_data(), *hz = height.mutable_data();
  std::uint8_t* s = status.mutable_data();
  if (self.plain()) {
    const rfm::ImageToGround& inv = self.inverse();
    py::gil_scoped_release release;
    static_assert(sizeof(rfm::InverseStatus) == sizeof(std::uint8_t));
    inv.solve(n, c, r, z, x, y, reinterpret_cast<rfm::InverseStatus*>(s));
    for (std::size_t i = 0; i < n; ++i) hz[i] = s[i] == 0 ? z[i] : NAN;
  } else {
    const rfm::RfmTransformer& t = self.transformer();
    py::gil_scoped_release release;
    for (std::size_t i = 0; i < n; ++i) {
      rfm::GroundPoint g;
      const bool ok = t.image_to_ground(c[i], r[i], z[i], g);
      s[i] = ok ? 0 : kFailedStatus;
      x[i] = ok ? g.lon : NAN;
      y[i] = ok ? g.lat : NAN;
      hz[i] = ok ? g.height : NAN;
    }
  }
  return py::make_tuple(lon, lat, height, status);
}

/// (lon, lat, h, status) on a DEM: status is rfm::IntersectionStatus (0 =
/// converged), or kFailedStatus for models that are not plain RPC00B. The
/// DEM is opened per call, so that threads never share one.
py::tuple localize_on_dem(Model& self, const Array& col, const Array& row,
                          const std::string& dem_path, const rfm::DemOptions& dem_options) {
  const std::size_t n = common_size({&col, &row});
  Array lon = new_array(n), lat = new_array(n), height = new_array(n);
  py::array_t<std::uint8_t> status(static_cast<py::ssize_t>(n));
  const double *c = col.data(), *r = row.data();
  double *x = lon.mutable_data(), *y = lat.mutable_data(), *hz = height.mutable_data();
  std::uint8_t* s = status.mutable_data();
  if (self.plain()) {
    const rfm::ImageToGround& inv = self.inverse();
    py::gil_scoped_release release;
    const rfm::Dem dem(dem_path, dem_options);
    const rfm::DemIntersector intersector(inv, dem);
    static_assert(sizeof(rfm::IntersectionStatus) == sizeof(std::uint8_t));
    intersector.intersect(n, c, r, x, y, hz, reinterpret_cast<rfm::IntersectionStatus*>(s));
  } else {
    rfm::RfmTransformerOptions o;
    o.heights.dem_path = dem_path;
    o.heights.dem = dem_options;
    const rfm::RfmModel& m = self.model();
    py::gil_scoped_release release;
    const rfm::RfmTransformer t(m, o);
    for (std::size_t i = 0; i < n; ++i) {
      rfm::GroundPoint g;
      const bool ok = t.image_to_ground(c[i], r[i], 0.0, g);
      s[i] = ok ? 0 : kFailedStatus;
      x[i] = ok ? g.lon : NAN;
      y[i] = ok ? g.lat : NAN;
      hz[i] = ok ? g.height : NAN;
    }
  }
  return py::make_tuple(lon, lat, height, status);
}

rfm::KeyValues key_values(const py::dict& d) {
  rfm::KeyValues items;
  for (const auto& kv : d) items.emplace_back(py::str(kv.first), py::str(kv.second));
  return items;
}

py::dict to_dict(const rfm::KeyValues& items) {
  py::dict d;
  for (const auto& [k, v] : items) d[py::str(k)] = v;
  return d;
}

/// GDAL progress callbacks that call a Python callable(fraction, message)
/// with the GIL held; a callable returning False cancels. A Python exception
/// in it cancels too and is raised by the caller (GDAL may call from another
/// thread, whose error indicator the caller would not see).
struct PythonProgress {
  py::object callable;
  std::shared_ptr<py::error_already_set> error;

  static int call(double fraction, const char* message, void* data) {
    auto* self = static_cast<PythonProgress*>(data);
    py::gil_scoped_acquire gil;
    try {
      const py::object r = self->callable(fraction, message ? message : "");
      return r.is_none() || r.cast<bool>() ? 1 : 0;
    } catch (py::error_already_set& e) {
      // No exception crosses GDAL's C callback.
      if (!self->error) self->error = std::make_shared<py::error_already_set>(std::move(e));
      return 0;
    }
  }
};

/// Runs a job with the GIL released and the progress callable installed in
/// the options' GDAL progress fields.
template <class Options, class Job>
auto run_with_progress(Options& options, const py::object& progress,
                       GDALProgressFunc Options::*func, void* Options::*data, Job job) {
  PythonProgress p{progress, nullptr};
  if (!progress.is_none()) {
    options.*func = &PythonProgress::call;
    options.*data = &p;
  }
  try {
    py::gil_scoped_release release;
    return job(options);
  } catch (const rfm::Error&) {
    if (p.error) throw *p.error;
    throw;
  }
}

py::object exception_class(rfm::ErrorKind kind) {
  const py::module_ errors = py::module_::import("rfm.errors");
  return errors.attr("error_class")(rfm::to_string(kind));
}

void translate(const rfm::Error& e) {
  const rfm::ErrorLocation& where = e.location();
  const py::object cls = exception_class(e.kind());
  const py::object instance = cls(e.what(), py::arg("kind") = rfm::to_string(e.kind()),
                                  py::arg("file") = where.file, py::arg("line") = where.line,
                                  py::arg("key") = where.key, py::arg("message") = e.message());
  PyErr_SetObject(cls.ptr(), instance.ptr());
}

void bind_options(py::module_& m) {
  py::class_<rfm::FitOptions>(m, "FitOptions")
      .def(py::init<>())
      .def_readwrite("order", &rfm::FitOptions::order)
      .def_property(
          "denominator", [](const rfm::FitOptions& o) { return rfm::to_string(o.denominator); },
          [](rfm::FitOptions& o, const std::string& s) {
            o.denominator = rfm::denominator_from_string(s);
          })
      .def_property(
          "regularization",
          [](const rfm::FitOptions& o) { return rfm::to_string(o.regularization); },
          [](rfm::FitOptions& o, const py::object& v) {
            o.regularization = rfm::regularization_from_string(py::str(v));
          })
      .def_readwrite("max_iterations", &rfm::FitOptions::max_iterations)
      .def_readwrite("max_refinements", &rfm::FitOptions::max_refinements)
      .def_readwrite("rpc00b_normalization", &rfm::FitOptions::rpc00b_normalization)
      .def_readwrite("denominator_check_grid", &rfm::FitOptions::denominator_check_grid);

  py::class_<rfm::DemOptions>(m, "DemOptions")
      .def(py::init<>())
      .def_readwrite("band", &rfm::DemOptions::band)
      .def_property(
          "interpolation",
          [](const rfm::DemOptions& o) {
            return o.interpolation == rfm::DemInterpolation::Cubic ? "cubic" : "bilinear";
          },
          [](rfm::DemOptions& o, const std::string& s) {
            if (s != "cubic" && s != "bilinear")
              throw rfm::Error(rfm::ErrorKind::Usage,
                               rfm::ErrorLocation().with_option("DemOptions.interpolation"),
                               "expected 'bilinear' or 'cubic', got '" + s + "'");
            o.interpolation =
                s == "cubic" ? rfm::DemInterpolation::Cubic : rfm::DemInterpolation::Bilinear;
          })
      .def_readwrite("fallback_height", &rfm::DemOptions::fallback_height)
      .def_readwrite("assume_ellipsoidal", &rfm::DemOptions::assume_ellipsoidal)
      .def_readwrite("vertical_crs", &rfm::DemOptions::vertical_crs);

  py::class_<rfm::GcpReadOptions>(m, "GcpReadOptions")
      .def(py::init<>())
      .def_readwrite("srs", &rfm::GcpReadOptions::srs)
      .def_readwrite("dem_path", &rfm::GcpReadOptions::dem_path)
      .def_readwrite("dem", &rfm::GcpReadOptions::dem)
      .def_property(
          "pixel_convention",
          [](const rfm::GcpReadOptions& o) -> py::object {
            if (!o.pixel_convention) return py::none();
            return py::str(*o.pixel_convention == rfm::PixelConvention::Center ? "center"
                                                                               : "corner");
          },
          [](rfm::GcpReadOptions& o, const py::object& v) {
            if (v.is_none())
              o.pixel_convention.reset();
            else
              o.pixel_convention = rfm::pixel_convention_from_string(py::str(v));
          })
      .def_readwrite("allow_outside", &rfm::GcpReadOptions::allow_outside)
      .def_property(
          "image", [](const rfm::GcpReadOptions&) -> py::object { return py::none(); },
          [](rfm::GcpReadOptions& o, const std::string& image) {
            o.image_box = rfm::image_box_of_image(image);
          },
          "the image the GCPs were measured in: points outside it are an error");

  py::class_<rfm::GcpSource>(m, "GcpSource")
      .def(py::init<>())
      .def_readwrite("path", &rfm::GcpSource::path)
      .def_readwrite("name", &rfm::GcpSource::name)
      .def_readwrite("read", &rfm::GcpSource::read)
      .def_readwrite("check_fraction", &rfm::GcpSource::check_fraction)
      .def(
          "set_points",
          [](rfm::GcpSource& s, const Array& col, const Array& row, const Array& lon,
             const Array& lat, const Array& h, const std::vector<std::string>& ids,
             const std::vector<bool>& check) {
            const std::size_t n = common_size({&col, &row, &lon, &lat, &h});
            rfm::Gcps gcps(n);
            const double *c = col.data(), *r = row.data(), *x = lon.data(), *y = lat.data(),
                         *z = h.data();
            for (std::size_t i = 0; i < n; ++i) {
              rfm::Gcp& g = gcps[i];
              g.point = {x[i],
                         y[i],
                         z[i],
                         c[i],
                         r[i],
                         1.0,
                         i < ids.size() ? ids[i] : std::to_string(i + 1)};
              g.check = i < check.size() && check[i];
              g.location = rfm::ErrorLocation().with_item("GCP " + g.point.id);
            }
            s.points = std::move(gcps);
          },
          "GCPs from arrays instead of a file");

  py::class_<rfm::GcpFitOptions>(m, "GcpFitOptions")
      .def(py::init<>())
      .def_readwrite("fit", &rfm::GcpFitOptions::fit)
      .def_readwrite("auto_order", &rfm::GcpFitOptions::auto_order)
      .def_readwrite("auto_denominator", &rfm::GcpFitOptions::auto_denominator)
      .def_readwrite("folds", &rfm::GcpFitOptions::folds)
      .def_readwrite("outlier_threshold_px", &rfm::GcpFitOptions::outlier_threshold_px)
      .def_readwrite("max_outlier_fraction", &rfm::GcpFitOptions::max_outlier_fraction);

  py::class_<rfm::GcpFitJobOptions>(m, "GcpFitJobOptions")
      .def(py::init<>())
      .def_readwrite("gcps", &rfm::GcpFitJobOptions::gcps)
      .def_readwrite("fit", &rfm::GcpFitJobOptions::fit)
      .def_readwrite("outputs", &rfm::GcpFitJobOptions::outputs)
      .def_readwrite("report_path", &rfm::GcpFitJobOptions::report_path)
      .def_readwrite("overwrite", &rfm::GcpFitJobOptions::overwrite);

  py::class_<rfm::RefineOptions>(m, "RefineOptions")
      .def(py::init<>())
      .def_property(
          "correction",
          [](const rfm::RefineOptions& o) {
            return o.auto_kind ? std::string("auto") : rfm::to_string(o.kind);
          },
          // "auto" chooses by leave-one-out error, as `rfm refine` does by default.
          [](rfm::RefineOptions& o, const std::string& s) {
            o.auto_kind = s == "auto";
            if (!o.auto_kind) o.kind = rfm::correction_from_string(s);
          })
      .def_readwrite("outlier_threshold_px", &rfm::RefineOptions::outlier_threshold_px)
      .def_readwrite("max_outlier_fraction", &rfm::RefineOptions::max_outlier_fraction);

  py::class_<rfm::RefineJobOptions>(m, "RefineJobOptions")
      .def(py::init<>())
      .def_readwrite("source_path", &rfm::RefineJobOptions::source_path)
      .def_property(
          "source", [](const rfm::RefineJobOptions&) -> py::object { return py::none(); },
          [](rfm::RefineJobOptions& o, const Model& model) { o.source = model.model(); })
      .def_readwrite("gcps", &rfm::RefineJobOptions::gcps)
      .def_readwrite("refine", &rfm::RefineJobOptions::refine)
      .def_readwrite("outputs", &rfm::RefineJobOptions::outputs)
      .def_readwrite("attach_image", &rfm::RefineJobOptions::attach_image)
      .def_property(
          "attach_as", [](const rfm::RefineJobOptions& o) { return rfm::to_string(o.attach_as); },
          [](rfm::RefineJobOptions& o, const std::string& s) {
            o.attach_as = rfm::attach_as_from_string(s);
          })
      .def_readwrite("report_path", &rfm::RefineJobOptions::report_path)
      .def_readwrite("overwrite", &rfm::RefineJobOptions::overwrite);

  py::class_<rfm::SensorFitOptions>(m, "SensorFitOptions")
      .def(py::init<>())
      .def_readwrite("model_path", &rfm::SensorFitOptions::model_path)
      .def_property(
          "model_format",
          [](const rfm::SensorFitOptions& o) { return rfm::to_string(o.model_format); },
          [](rfm::SensorFitOptions& o, const std::string& s) {
            o.model_format = rfm::sensor_model_format_from_string(s);
          })
      .def_readwrite("interior", &rfm::SensorFitOptions::interior)
      .def_readwrite("title", &rfm::SensorFitOptions::title)
      .def_readwrite("control_grid", &rfm::SensorFitOptions::control_grid)
      .def_readwrite("layers", &rfm::SensorFitOptions::layers)
      .def_readwrite("check_grid", &rfm::SensorFitOptions::check_grid)
      .def_property(
          "height_range",
          [](const rfm::SensorFitOptions& o) -> py::object {
            if (!o.height_range) return py::none();
            return py::make_tuple(o.height_range->min, o.height_range->max);
          },
          [](rfm::SensorFitOptions& o, const py::object& v) {
            if (v.is_none()) {
              o.height_range.reset();
              return;
            }
            const auto r = v.cast<std::pair<double, double>>();
            o.height_range = rfm::HeightRange{r.first, r.second};
          })
      .def_readwrite("dem", &rfm::SensorFitOptions::dem)
      .def_readwrite("check_dem", &rfm::SensorFitOptions::check_dem)
      .def_readwrite("dem_options", &rfm::SensorFitOptions::dem_options)
      .def_readwrite("fit", &rfm::SensorFitOptions::fit)
      .def_readwrite("all_variants", &rfm::SensorFitOptions::all_variants)
      .def_readwrite("inverse", &rfm::SensorFitOptions::inverse)
      .def_readwrite("pixel_size_mm", &rfm::SensorFitOptions::pixel_size_mm)
      .def_readwrite("outputs", &rfm::SensorFitOptions::outputs)
      .def_readwrite("report_path", &rfm::SensorFitOptions::report_path)
      .def_readwrite("overwrite", &rfm::SensorFitOptions::overwrite);

  py::class_<rfm::HeightSource>(m, "HeightSource")
      .def(py::init<>())
      .def_readwrite("constant", &rfm::HeightSource::constant)
      .def_readwrite("dem_path", &rfm::HeightSource::dem_path)
      .def_readwrite("dem", &rfm::HeightSource::dem);

  py::class_<rfm::OrthoOptions>(m, "OrthoOptions")
      .def(py::init<>())
      .def_readwrite("image_path", &rfm::OrthoOptions::image_path)
      .def_readwrite("output_path", &rfm::OrthoOptions::output_path)
      .def_readwrite("model_path", &rfm::OrthoOptions::model_path)
      .def_readwrite("heights", &rfm::OrthoOptions::heights)
      .def_readwrite("target_srs", &rfm::OrthoOptions::target_srs)
      .def_readwrite("resolution", &rfm::OrthoOptions::resolution)
      .def_readwrite("extent", &rfm::OrthoOptions::extent)
      .def_readwrite("resampling", &rfm::OrthoOptions::resampling)
      .def_readwrite("size", &rfm::OrthoOptions::size)
      .def_readwrite("extent_srs", &rfm::OrthoOptions::extent_srs)
      .def_readwrite("target_aligned", &rfm::OrthoOptions::target_aligned)
      .def_readwrite("output_type", &rfm::OrthoOptions::output_type)
      .def_readwrite("src_nodata", &rfm::OrthoOptions::src_nodata)
      .def_readwrite("dst_nodata", &rfm::OrthoOptions::dst_nodata)
      .def_readwrite("dst_alpha", &rfm::OrthoOptions::dst_alpha)
      .def_readwrite("no_src_alpha", &rfm::OrthoOptions::no_src_alpha)
      .def_readwrite("copy_metadata", &rfm::OrthoOptions::copy_metadata)
      .def_readwrite("warp_memory", &rfm::OrthoOptions::warp_memory)
      .def_readwrite("transformer_options", &rfm::OrthoOptions::transformer_options)
      .def_readwrite("vrt_plugin_transformer", &rfm::OrthoOptions::vrt_plugin_transformer)
      .def_readwrite("vrt_relative_dem", &rfm::OrthoOptions::vrt_relative_dem)
      .def_readwrite("format", &rfm::OrthoOptions::format)
      .def_readwrite("creation_options", &rfm::OrthoOptions::creation_options)
      .def_readwrite("warp_options", &rfm::OrthoOptions::warp_options)
      .def_readwrite("multi", &rfm::OrthoOptions::multi)
      .def_readwrite("overwrite", &rfm::OrthoOptions::overwrite)
      .def_readwrite("max_error", &rfm::OrthoOptions::max_error)
      .def_readwrite("knot_spacing", &rfm::OrthoOptions::knot_spacing)
      .def_readwrite("terrain_approx", &rfm::OrthoOptions::terrain_approx);
}

void bind_jobs(py::module_& m) {
  m.def(
      "run_sensor_fit",
      [](rfm::SensorFitOptions o, const py::object& progress) {
        const rfm::SensorFitResult r = run_with_progress(
            o, progress, &rfm::SensorFitOptions::progress, &rfm::SensorFitOptions::progress_data,
            [](const rfm::SensorFitOptions& opt) { return rfm::run_sensor_fit(opt); });
        py::list images;
        for (const rfm::SensorFitImage& image : r.images)
          images.append(py::make_tuple(Model(image.model), rfm::sensor_fit_image_json(image)));
        return py::make_tuple(images, r.batch, r.warnings);
      },
      py::arg("options"), py::arg("progress") = py::none());

  m.def(
      "run_gcp_fit_job",
      [](const rfm::GcpFitJobOptions& o) {
        rfm::GcpFitJobResult r;
        {
          py::gil_scoped_release release;
          r = rfm::run_gcp_fit_job(o);
        }
        return py::make_tuple(Model(r.fit.model), rfm::gcp_fit_job_json(r, o.outputs),
                              r.fit.report.diagnostics.warnings);
      },
      py::arg("options"));

  m.def(
      "run_refine_job",
      [](const rfm::RefineJobOptions& o) {
        rfm::RefineJobResult r;
        {
          py::gil_scoped_release release;
          r = rfm::run_refine_job(o);
        }
        return py::make_tuple(Model(r.refinement.corrected), Model(r.refinement.standard.model),
                              r.report_json);
      },
      py::arg("options"));

  m.def(
      "orthorectify",
      [](rfm::OrthoOptions o, const py::object& progress) {
        const rfm::OrthoResult r = run_with_progress(
            o, progress, &rfm::OrthoOptions::progress, &rfm::OrthoOptions::progress_arg,
            [](const rfm::OrthoOptions& opt) { return rfm::orthorectify(opt); });
        return rfm::ortho_result_json(r, o.output_path);
      },
      py::arg("options"), py::arg("progress") = py::none());
}

}  // namespace

PYBIND11_MODULE(_rfm, m) {
  m.doc() = "Native part of rfm: the core library's models, evaluators and jobs.";
  m.attr("__version__") = RFM_VERSION_STRING;
  py::register_exception_translator([](std::exception_ptr p) {
    try {
      if (p) std::rethrow_exception(p);
    } catch (const rfm::Error& e) {
      translate(e);
    }
  });

  py::class_<Model>(m, "Model")
      .def_static(
          "read",
          [](const std::string& path) {
            rfm::RfmModel model;
            std::optional<rfm::ImageBox> image;
            {
              py::gil_scoped_release release;
              model = rfm::read_model(path);
              image = rfm::image_box_of_model_source(model);
            }
            return Model(std::move(model), image);
          },
          py::arg("path"))
      .def_static(
          "from_gdal_metadata",
          [](const py::dict& d, const std::string& name) {
            rfm::RfmModel model = rfm::model_from_rpc_metadata(key_values(d), name);
            model.validate(name);
            model.source_format = "GDAL RPC metadata";
            return Model(std::move(model));
          },
          py::arg("metadata"), py::arg("name") = "GDAL RPC metadata")
      .def_static(
          "from_json",
          [](const std::string& text, const std::string& name) {
            rfm::RfmModel model = rfm::model_from_json(text, name);
            model.source_format = "JSON";
            return Model(std::move(model));
          },
          py::arg("text"), py::arg("name") = "JSON text")
      .def("to_json", [](const Model& self) { return rfm::model_to_json(self.model()); })
      .def(py::pickle(
          [](const Model& self) {
            const rfm::RfmModel& model = self.model();
            py::object image = py::none();
            if (const auto& b = self.image())
              image = py::make_tuple(b->min_col, b->max_col, b->min_row, b->max_row);
            return py::make_tuple(rfm::model_to_json(model), model.source_path, model.source_format,
                                  image);
          },
          [](const py::tuple& t) {
            rfm::RfmModel model = rfm::model_from_json(t[0].cast<std::string>(), "pickled model");
            model.source_path = t[1].cast<std::string>();
            model.source_format = t[2].cast<std::string>();
            std::optional<rfm::ImageBox> image;
            if (!t[3].is_none()) {
              const auto b = t[3].cast<std::array<double, 4>>();
              image = rfm::ImageBox{b[0], b[1], b[2], b[3]};
            }
            return Model(std::move(model), image);
          }))
      .def("to_gdal_metadata",
           [](const Model& self) {
             if (!self.plain())
               throw rfm::Error(
                   rfm::ErrorKind::Unsupported, self.model().source_path,
                   "GDAL's RPC metadata cannot hold this model (an affine correction or a ground "
                   "CRS); write it as .json");
             return to_dict(rfm::rpc_metadata_from_model(self.model()));
           })
      .def(
          "write",
          [](const Model& self, const std::string& path, bool overwrite) {
            py::gil_scoped_release release;
            rfm::write_model(self.model(), path, overwrite);
          },
          py::arg("path"), py::arg("overwrite") = false)
      .def("format_for",
           [](const Model&, const std::string& path) {
             return rfm::to_string(rfm::format_for_destination(path));
           })
      .def("info_json", [](const Model& self) { return rfm::description_to_json(self.describe()); })
      .def("info_text", [](const Model& self) { return rfm::description_to_text(self.describe()); })
      .def(
          "footprint_geojson",
          [](const Model& self, const std::optional<std::vector<double>>& heights) {
            const rfm::ModelDescription d = self.describe();
            const rfm::RfmModel& model = self.model();
            return rfm::footprints_to_geojson(
                heights ? rfm::image_footprint(model, d.footprint_image, *heights) : d.footprints,
                model.source_path, model.ground_crs);
          },
          py::arg("heights") = py::none())
      .def("project", &project, py::arg("lon"), py::arg("lat"), py::arg("h"),
           py::arg("want_status") = false, py::arg("out_col") = py::none(),
           py::arg("out_row") = py::none())
      .def("localize", &localize)
      .def("localize_on_dem", &localize_on_dem)
      .def_property_readonly("is_plain_rpc00b", &Model::plain)
      .def_property_readonly("order", [](const Model& s) { return s.model().order(); })
      .def_property_readonly("denominator",
                             [](const Model& s) { return rfm::to_string(s.model().denominator()); })
      .def_property_readonly("source_path", [](const Model& s) { return s.model().source_path; })
      .def_property_readonly("source_format",
                             [](const Model& s) { return s.model().source_format; })
      .def_property_readonly("err_bias", [](const Model& s) { return s.model().err_bias; })
      .def_property_readonly("err_rand", [](const Model& s) { return s.model().err_rand; })
      .def_property_readonly("image_domain",
                             [](const Model& s) {
                               const rfm::ImageBox b = s.model().image_domain();
                               return py::make_tuple(b.min_col, b.min_row, b.max_col, b.max_row);
                             })
      .def_property_readonly("ground_domain", [](const Model& s) {
        const rfm::GroundBox b = s.model().ground_domain();
        return py::make_tuple(b.min_lon, b.min_lat, b.min_height, b.max_lon, b.max_lat,
                              b.max_height);
      });

  bind_options(m);
  bind_jobs(m);

  py::list inverse_status, intersection_status;
  for (int i = 0; i <= static_cast<int>(rfm::InverseStatus::MaxIterations); ++i)
    inverse_status.append(rfm::to_string(static_cast<rfm::InverseStatus>(i)));
  for (int i = 0; i <= static_cast<int>(rfm::IntersectionStatus::NotConverged); ++i)
    intersection_status.append(rfm::to_string(static_cast<rfm::IntersectionStatus>(i)));
  m.attr("INVERSE_STATUS") = py::tuple(inverse_status);
  m.attr("INTERSECTION_STATUS") = py::tuple(intersection_status);
  m.attr("FAILED_STATUS") = kFailedStatus;
}
