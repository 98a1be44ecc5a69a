// `rfm fit --gcps`: the terrain-dependent fit (Gong & Zhang 2003, section
// 3.2). The job is the library's (rfm/fit/gcp_fit_job.hpp); this file parses
// and prints.
#include "fit_gcps.hpp"

#include <cmath>
#include <cstdio>

#include "error_output.hpp"
#include "gcp_options.hpp"
#include "option_table.hpp"
#include "rfm/fit/fit_job_json.hpp"
#include "rfm/fit/gcp_fit_job.hpp"
#include "rfm/util/error.hpp"
#include "standard_input.hpp"

namespace rfm::cli {

const CommandSpec& fit_gcps_spec() {
  static const CommandSpec spec{
      "fit",
      {"--gcps GCPS -o OUT [-o OUT2 ...] [--dem DEM] [--gcp-srs CRS]",
       "        [--order 1|2|3|auto] [--denominator separate|common|none|auto]",
       "        [--regularization none|auto|VALUE] [--folds K]",
       "        [--check-fraction F] [--outlier-threshold PX] [--image IMAGE]",
       "        [--report FILE.json] [--json] [-overwrite]"},
      "Fits a Rational Function Model to ground control points (the terrain-dependent\n"
      "scheme of Gong & Zhang 2003). With --order auto and/or --denominator auto the\n"
      "variant and the regularization are chosen by cross-validation (leave-one-out\n"
      "up to 40 points, else 10-fold); the report shows each candidate's score. GCPs\n"
      "whose residual exceeds --outlier-threshold are removed, worst first, and listed.\n"
      "GCPs at one height are refused (no 3D model); at two or three heights the\n"
      "height terms they cannot determine are dropped and the report says so.",
      {{"Options",
        {repeated(
             text({"-o", "--output"}, "FILE", "output model (.RPB, _RPC.TXT, .json); repeatable")),
         text({"--order"}, "1|2|3|auto", "polynomial order (default 3)"),
         choice({"--denominator"}, "D|auto", {"separate", "common", "none", "auto"},
                "separate (default), common, none, or auto (by cross-validation)"),
         text({"--regularization"}, "R", "none, auto (default, GCV) or a lambda"),
         number({"--folds"}, "K", "cross-validation folds (default: leave-one-out <= 40 points)"),
         text({"--report"}, "FILE.json", "the accuracy report as JSON"),
         flag({"--json"}, "print the report as JSON"),
         flag({"-q", "--quiet"}, "no report: only errors, warnings (stderr) and --json"),
         flag({"-overwrite", "--overwrite"}, "replace existing outputs")}},
       gcp_option_group()},
      ""};
  return spec;
}

namespace {

void print_json(const GcpFitJobResult& r, const std::vector<std::string>& outputs) {
  std::printf("%s\n", gcp_fit_job_json(r, outputs).c_str());
}

void print_text(const GcpFitJobResult& r, const std::string& gcps_path,
                const std::vector<std::string>& outputs) {
  print_gcp_counts(r.gcps, gcps_path);
  std::fputs(format_gcp_fit_text(r.fit).c_str(), stdout);
  std::fputs(format_fit_report_text(r.report).c_str(), stdout);
  for (const std::string& out : outputs) std::printf("wrote %s\n", out.c_str());
}

}  // namespace

int run_fit_gcps(const ParsedArgs& a) {
  const std::vector<std::string> outputs = a.values("-o");
  const std::optional<std::string> order = a.value("--order");
  const std::optional<std::string> denominator = a.value("--denominator");
  const std::optional<std::string> regularization = a.value("--regularization");
  const std::optional<double> folds = a.number("--folds");
  const std::optional<std::string> report_path = a.value("--report");
  const bool json = a.flag("--json");
  const bool quiet = a.flag("--quiet");
  const bool overwrite = a.flag("--overwrite");
  const std::vector<std::string>& rest = a.positionals();
  if (!rest.empty()) throw UsageError("unexpected argument '" + rest.front() + "'");
  if (outputs.empty()) throw UsageError("at least one -o OUTPUT is required");
  GcpCommandOptions g = gcp_options_from(a);

  GcpFitOptions opt;
  opt.outlier_threshold_px = g.outlier_threshold;
  if (order) {
    if (*order == "auto") {
      opt.auto_order = true;
    } else {
      const double o = parse_number(*order, "--order");
      if (o != 1 && o != 2 && o != 3)
        throw UsageError("--order expects 1, 2, 3 or auto, got " + *order);
      opt.fit.order = static_cast<int>(o);
    }
  }
  if (denominator && *denominator == "auto")
    opt.auto_denominator = true;
  else if (denominator)
    opt.fit.denominator = denominator_from_string(*denominator);
  try {
    if (regularization) opt.fit.regularization = regularization_from_string(*regularization);
  } catch (const Error& e) {
    throw usage_error("--regularization", e);
  }
  if (folds) {
    if (*folds < 2 || *folds != std::floor(*folds))
      throw UsageError("--folds expects a whole number >= 2");
    opt.folds = static_cast<int>(*folds);
  }
  GcpFitJobOptions job;
  job.gcps = gcp_source(g);
  job.fit = opt;
  job.outputs = outputs;
  job.report_path = report_path;
  job.overwrite = overwrite;
  const GcpFitJobResult r = run_gcp_fit_job(job);
  if (json)
    print_json(r, outputs);
  else if (quiet)
    print_fit_warnings(r.fit.report.diagnostics.warnings);
  else
    print_text(r, display_name(g.path), outputs);
  return 0;
}

void print_fit_warnings(const std::vector<std::string>& warnings) {
  for (const std::string& w : warnings) std::fprintf(stderr, "rfm fit: warning: %s\n", w.c_str());
}

}  // namespace rfm::cli
