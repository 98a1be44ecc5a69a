// rfm eval MODEL [--inverse] [--height H | --dem DEM] [--json]: like gdaltransform.
// Reads points on standard input, one per line, and prints one line per point.
#include <unistd.h>

#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>
#include <string_view>

#include "option_table.hpp"
#include "rfm/formats/model_io.hpp"
#include "rfm/model/ground_to_image.hpp"
#include "rfm/model/image_to_ground.hpp"
#include "rfm/terrain/dem.hpp"
#include "rfm/terrain/dem_intersection.hpp"
#include "rfm/transform/rfm_transformer.hpp"
#include "rfm/util/error.hpp"
#include "rfm/util/number_text.hpp"

namespace {

using rfm::cli::CommandSpec;
using rfm::cli::flag;
using rfm::cli::number;
using rfm::cli::text;

const CommandSpec& eval_spec() {
  static const CommandSpec spec{
      "eval",
      {"MODEL [--inverse] [--height H | --dem DEM] [--json] < POINTS"},
      "Evaluates MODEL on points read from standard input, one point per line.\n\n"
      "Forward (default): reads 'lon lat [h]' (degrees, metres above the WGS84 ellipsoid)\n"
      "and prints 'col row' in GDAL's pixel convention ((0,0) = top-left corner of the image),\n"
      "the same numbers as 'gdaltransform -rpc -i'. A missing h comes from --height or --dem.\n\n"
      "Inverse (--inverse): reads 'col row [h]' and prints 'lon lat h'; the height comes from the\n"
      "line, from --height, or from the intersection of the line of sight with --dem.\n\n"
      "A point that cannot be computed prints 'failed: REASON' on its line, so output lines\n"
      "always match input lines. A line that is not numbers is an error (exit code 1).\n"
      "MODEL may be a GDAL virtual file (/vsizip/..., /vsicurl/...), but not '-': standard\n"
      "input holds the points.",
      {{"Options",
        {flag({"-i", "--inverse"}, "image -> ground"),
         number({"--height"}, "H", "height for points given without one"),
         text({"--dem"}, "DEM", "any GDAL raster of ellipsoidal heights (see docs/conventions.md)"),
         flag({"--json"},
              "print one JSON object per point instead (JSON Lines): {\"line\": N, \"col\": ..., "
              "\"row\": ...}, {\"line\": N, \"lon\": ..., \"lat\": ..., \"height\": ...} or "
              "{\"line\": N, \"failed\": REASON}; empty lines are skipped"),
         flag({"-q", "--quiet"}, "accepted for symmetry: eval prints only the points")}}},
      ""};
  return spec;
}

/// Splits a line into numbers at white space (as `std::istream >> token`
/// in the C locale); throws naming the line when it is not numbers.
std::vector<double> parse_numbers(std::string_view line, std::size_t line_no) {
  auto space = [](char c) {
    return c == ' ' || c == '\t' || c == '\r' || c == '\n' || c == '\v' || c == '\f';
  };
  std::vector<double> v;
  std::size_t i = 0;
  for (;;) {
    while (i < line.size() && space(line[i])) ++i;
    if (i == line.size()) break;
    const std::size_t start = i;
    while (i < line.size() && !space(line[i])) ++i;
    const std::string_view token = line.substr(start, i - start);
    const std::optional<double> d = rfm::parse_double(token);
    if (!d)
      throw rfm::Error(rfm::ErrorKind::InvalidContent,
                       rfm::ErrorLocation("standard input", static_cast<long>(line_no)),
                       "expected numbers, found '" + std::string(token) + "'");
    v.push_back(*d);
  }
  return v;
}

/// Standard input is read once per process, so the line count lives here.
std::size_t line_no = 0;

/// One output line per input line: text like gdaltransform, or JSON Lines.
struct PointOutput {
  bool json = false;

  void image(double col, double row) const {
    if (json)
      std::printf("{\"line\": %zu, \"col\": %s, \"row\": %s}\n", line_no,
                  rfm::format_double(col).c_str(), rfm::format_double(row).c_str());
    else
      std::printf("%s %s\n", rfm::format_double(col).c_str(), rfm::format_double(row).c_str());
  }
  void ground(const rfm::GroundPoint& g, std::size_t line = line_no) const {
    if (json)
      std::printf("{\"line\": %zu, \"lon\": %s, \"lat\": %s, \"height\": %s}\n", line,
                  rfm::format_double(g.lon).c_str(), rfm::format_double(g.lat).c_str(),
                  rfm::format_double(g.height).c_str());
    else
      std::printf("%s %s %s\n", rfm::format_double(g.lon).c_str(),
                  rfm::format_double(g.lat).c_str(), rfm::format_double(g.height).c_str());
  }
  void failed(const std::string& why, std::size_t line = line_no) const {
    if (json)
      std::printf("{\"line\": %zu, \"failed\": %s}\n", line, nlohmann::json(why).dump().c_str());
    else
      std::printf("failed: %s\n", why.c_str());
  }
  void blank() const {
    if (!json) std::printf("\n");
  }
};

/// One output line of the inverse: "lon lat h", or the failure marker.
void print_ground(const PointOutput& out, bool ok, const char* why, const rfm::GroundPoint& g,
                  std::size_t line = line_no) {
  if (!ok)
    out.failed(why, line);
  else
    out.ground(g, line);
}

/// Consecutive inverse points at known heights, solved together by the
/// SIMD batch solver (ImageToGround::solve on arrays) and printed in input
/// order: before any other output line, before a read of standard input that
/// may wait (so that interactive use still answers each line at once), and
/// every kMax points.
class InverseBatch {
 public:
  InverseBatch(const rfm::ImageToGround& solver, const PointOutput& out)
      : solver_(solver), out_(out) {}
  void add(double col, double row, double h) {
    col_.push_back(col);
    row_.push_back(row);
    h_.push_back(h);
    line_.push_back(line_no);
    if (col_.size() == kMax) flush();
  }
  void flush() {
    const std::size_t n = col_.size();
    if (n == 0) return;
    lon_.resize(n);
    lat_.resize(n);
    status_.resize(n);
    solver_.solve(n, col_.data(), row_.data(), h_.data(), lon_.data(), lat_.data(), status_.data());
    for (std::size_t i = 0; i < n; ++i)
      print_ground(out_, status_[i] == rfm::InverseStatus::Converged, rfm::to_string(status_[i]),
                   {lon_[i], lat_[i], h_[i]}, line_[i]);
    col_.clear();
    row_.clear();
    h_.clear();
    line_.clear();
  }

 private:
  static constexpr std::size_t kMax = 4096;
  const rfm::ImageToGround& solver_;
  const PointOutput& out_;
  std::vector<double> col_, row_, h_, lon_, lat_;
  std::vector<std::size_t> line_;
  std::vector<rfm::InverseStatus> status_;
};

/// The batch whose points are not printed yet (read_line and next_point
/// print them before they wait or print something else).
InverseBatch* pending_batch = nullptr;

/// The next line of standard input (without its newline); false at the end.
/// Reads through its own buffer with read(2), which returns what is there,
/// and flushes standard output only before a read that may wait: a program
/// that feeds points one at a time gets each answer at once, and a file of
/// points costs a write per buffer, not one per line (std::cin, tied to
/// std::cout, flushes at every line: 1,000 write calls for 1,000 points).
bool read_line(std::string& line) {
  static char buffer[1 << 16];
  static std::size_t pos = 0, end = 0;
  static bool at_end = false;
  line.clear();
  for (;;) {
    if (pos == end) {
      if (at_end) return !line.empty();
      if (pending_batch) pending_batch->flush();
      std::fflush(stdout);
      ssize_t got;
      do got = ::read(STDIN_FILENO, buffer, sizeof buffer);
      while (got < 0 && errno == EINTR);
      if (got < 0)
        throw rfm::Error(rfm::ErrorKind::Io, rfm::ErrorLocation("standard input"),
                         std::string("cannot read: ") + std::strerror(errno));
      if (got == 0) {
        at_end = true;
        continue;
      }
      pos = 0;
      end = static_cast<std::size_t>(got);
    }
    const char* start = buffer + pos;
    const void* newline = std::memchr(start, '\n', end - pos);
    if (newline) {
      const std::size_t n = static_cast<std::size_t>(static_cast<const char*>(newline) - start);
      line.append(start, n);
      pos += n + 1;
      return true;
    }
    line.append(start, end - pos);
    pos = end;
  }
}

/// Reads the next input line into `v` (2 or 3 numbers); an empty line is
/// echoed as an empty output line and skipped. False at the end of input.
bool next_point(bool inverse, const PointOutput& out, std::vector<double>& v) {
  std::string line;
  while (read_line(line)) {
    ++line_no;
    v = parse_numbers(line, line_no);
    if (v.empty()) {
      if (pending_batch) pending_batch->flush();
      out.blank();
      continue;
    }
    if (v.size() < 2 || v.size() > 3)
      throw rfm::Error(rfm::ErrorKind::InvalidContent,
                       rfm::ErrorLocation("standard input", static_cast<long>(line_no)),
                       std::string("expected ") + (inverse ? "'col row [h]'" : "'lon lat [h]'") +
                           ", found " + std::to_string(v.size()) + " numbers");
    return true;
  }
  return false;
}

/// Models GDAL's RPC cannot hold (an affine correction, another ground CRS)
/// go through rfm::RfmTransformer, which applies them; failures have no
/// finer reason there.
int eval_extended(const rfm::RfmModel& model, bool inverse, std::optional<double> height,
                  const std::optional<std::string>& dem_path, const PointOutput& out) {
  rfm::RfmTransformerOptions fixed_options;
  const rfm::RfmTransformer fixed(model, fixed_options);
  std::unique_ptr<rfm::RfmTransformer> on_dem;
  if (dem_path) {
    rfm::RfmTransformerOptions o;
    o.heights.dem_path = *dem_path;
    on_dem = std::make_unique<rfm::RfmTransformer>(model, o);
  }
  std::vector<double> v;
  while (next_point(inverse, out, v)) {
    const std::optional<double> h = v.size() == 3 ? std::optional<double>(v[2]) : height;
    if (!h && !on_dem) {
      out.failed("no height (give it on the line, --height or --dem)");
      continue;
    }
    if (!inverse) {
      double col = 0.0, row = 0.0;
      const bool ok = h ? fixed.ground_to_image_at(v[0], v[1], *h, col, row)
                        : on_dem->ground_to_image(v[0], v[1], 0.0, col, row);
      if (!ok)
        out.failed("no image position (outside the DEM or the model)");
      else
        out.image(col, row);
    } else {
      rfm::GroundPoint g;
      const bool ok = h ? fixed.image_to_ground(v[0], v[1], *h, g)
                        : on_dem->image_to_ground(v[0], v[1], 0.0, g);
      print_ground(out, ok, "no ground position (outside the DEM or the model)", g);
    }
  }
  return 0;
}

int run_eval(const rfm::cli::ParsedArgs& args) {
  const bool inverse = args.flag("--inverse");
  const std::optional<double> height = args.number("--height");
  const std::optional<std::string> dem_path = args.value("--dem");
  const PointOutput out{args.flag("--json")};
  const std::vector<std::string>& pos = args.positionals();
  if (pos.size() != 1) throw rfm::cli::UsageError("expected exactly one MODEL");
  if (pos[0] == "-")
    throw rfm::cli::UsageError(
        "MODEL cannot be '-': standard input holds the points; give the model as a file");
  if (height && dem_path) throw rfm::cli::UsageError("give --height or --dem, not both");
  const rfm::RfmModel model = rfm::read_model(pos[0]);
  if (!rfm::is_plain_rpc00b(model)) return eval_extended(model, inverse, height, dem_path, out);
  std::unique_ptr<rfm::ImageToGround> solver;
  if (inverse) solver = std::make_unique<rfm::ImageToGround>(model);
  std::unique_ptr<rfm::Dem> dem;
  std::unique_ptr<rfm::DemIntersector> intersector;
  if (dem_path) {
    dem = std::make_unique<rfm::Dem>(*dem_path);
    if (inverse) intersector = std::make_unique<rfm::DemIntersector>(*solver, *dem);
  }

  std::unique_ptr<InverseBatch> batch;
  if (inverse) {
    batch = std::make_unique<InverseBatch>(*solver, out);
    pending_batch = batch.get();
  }
  // Lines before a bad one are printed before the error ends the command.
  struct Finish {
    ~Finish() {
      if (pending_batch) pending_batch->flush();
      pending_batch = nullptr;
    }
  } finish;
  std::vector<double> v;
  while (next_point(inverse, out, v)) {
    std::optional<double> h = v.size() == 3 ? std::optional<double>(v[2]) : height;
    if (batch && !h) batch->flush();  // what follows prints
    if (!h && dem && !inverse) {
      const rfm::DemSample s = dem->sample(v[0], v[1]);
      if (!s.ok()) {
        out.failed(std::string("DEM ") + rfm::to_string(s.status));
        continue;
      }
      h = s.height;
    }
    if (!h && intersector) {
      const rfm::IntersectionResult r = intersector->intersect({v[0], v[1]});
      print_ground(out, r.ok(), rfm::to_string(r.status), r.ground);
      continue;
    }
    if (!h) {
      out.failed("no height (give it on the line, --height or --dem)");
      continue;
    }
    if (!inverse) {
      const rfm::ImagePoint p = rfm::ground_to_image(model, {v[0], v[1], *h});
      if (!std::isfinite(p.col) || !std::isfinite(p.row))
        out.failed(std::isfinite(v[0]) && std::isfinite(v[1]) && std::isfinite(*h) &&
                           std::fabs(*h) < 1e6
                       ? "a denominator is zero at this point"
                       : "the point is out of any range the model can evaluate (check its "
                         "longitude, latitude and height)");
      else
        out.image(p.col, p.row);
    } else {
      batch->add(v[0], v[1], *h);
    }
  }
  return 0;
}

}  // namespace

RFM_REGISTER_COMMAND(eval, "eval", "evaluate a model on points (like gdaltransform)",
                     {&eval_spec, &run_eval});
