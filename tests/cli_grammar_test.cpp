// The grammar of every `rfm` sub-command, checked against the option tables
// the commands declare (converter/option_table.hpp): every option of every
// table parses in each of its spellings, --help lists it, and the binary
// follows the same conventions end to end (--opt=value, --, -q, --json,
// --version, exit code 2 for every usage error).
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <regex>
#include <set>
#include <sstream>

#include "commands.hpp"
#include "option_table.hpp"
#include "rfm/formats/model_io.hpp"
#include "rfm/version.hpp"
#include "support/cli_runner.hpp"
#include "support/gdal_oracle.hpp"
#include "support/test_data.hpp"

namespace rfm::cli {
namespace {

using namespace test;
// rfm::cli::run_command (the commands' dispatcher) would hide the shell runner.
using test::run_command;

/// Every table: one per command mode (rfm fit has two), with the arguments
/// that select it.
struct Table {
  std::string command;
  std::vector<std::string> selector;  ///< e.g. {"--gcps", "x.csv"}
  const CommandSpec* spec;
};

std::vector<Table> all_tables() {
  std::vector<Table> out;
  for (const Command& c : commands())
    for (const CommandMode& m : c.modes) {
      Table t{c.name, {}, &m.spec()};
      if (m.selector) t.selector = {m.selector, "x.csv"};
      out.push_back(t);
    }
  return out;
}

std::vector<const Option*> options_of(const CommandSpec& spec) {
  std::vector<const Option*> out;
  for (const OptionGroup& g : spec.groups)
    for (const Option& o : g.options) out.push_back(&o);
  return out;
}

/// Values that the option accepts, as typed: "2.5", "some/file.txt", the
/// first choice, or 1 2 3 ... for several numbers.
std::vector<std::string> sample_values(const Option& o) {
  std::vector<std::string> v;
  for (int k = 0; k < o.count; ++k) {
    switch (o.kind) {
      case ValueKind::Number:
        v.push_back(std::to_string(k + 1) + ".5");
        break;
      case ValueKind::Choice:
        v.push_back(o.choices.front().value);
        break;
      default:
        v.push_back("some/file" + std::to_string(k) + ".txt");
    }
  }
  return v;
}

TEST(CliGrammar, EveryCommandHasATableAndEveryModeIsReachable) {
  std::set<std::string> names;
  for (const Command& c : commands()) names.insert(c.name);
  EXPECT_EQ(names, (std::set<std::string>{"convert", "eval", "fit", "info", "ortho", "refine"}));
  // fit: the default mode (a rigorous model) and the GCP mode.
  for (const Command& c : commands()) {
    if (std::string(c.name) != "fit") continue;
    ASSERT_EQ(c.modes.size(), 2u);
    EXPECT_EQ(&mode_for(c, {"--gcps", "g.csv"}).spec(), &mode_for(c, {"--gcps=g.csv"}).spec());
    EXPECT_NE(&mode_for(c, {"--gcps", "g.csv"}).spec(), &mode_for(c, {"--model", "m"}).spec());
    // After "--" nothing selects a mode.
    EXPECT_EQ(&mode_for(c, {"--", "--gcps"}).spec(), &mode_for(c, {}).spec());
  }
}

TEST(CliGrammar, EveryOptionOfEveryTableParsesInEachSpelling) {
  std::size_t checked = 0;
  for (const Table& t : all_tables()) {
    for (const Option* o : options_of(*t.spec)) {
      for (const std::string& spelling : o->names) {
        std::vector<std::string> args{spelling};
        const std::vector<std::string> values = sample_values(*o);
        args.insert(args.end(), values.begin(), values.end());
        args.push_back("POSITIONAL");
        SCOPED_TRACE("rfm " + t.command + " " + spelling);
        ParsedArgs p;
        ASSERT_NO_THROW(p = parse_arguments(*t.spec, args));
        // Every other spelling finds the same option.
        for (const std::string& other : o->names) EXPECT_TRUE(p.given(other)) << other;
        ASSERT_EQ(p.positionals(), std::vector<std::string>{"POSITIONAL"});
        if (o->kind == ValueKind::Number) {
          const std::vector<double> n = p.numbers(spelling);
          ASSERT_EQ(n.size(), static_cast<std::size_t>(o->count));
          for (int k = 0; k < o->count; ++k) EXPECT_EQ(n[k], k + 1.5);
        } else if (o->kind != ValueKind::Flag) {
          EXPECT_EQ(p.values(spelling), values);
        }
        ++checked;
        // A single value also goes after '='.
        if (o->count == 1) {
          const std::vector<std::string> eq{spelling + "=" + values.front()};
          ParsedArgs q;
          ASSERT_NO_THROW(q = parse_arguments(*t.spec, eq)) << spelling << "=";
          EXPECT_EQ(q.value(spelling), values.front());
        }
      }
      // Every choice, and every other spelling of it, gives the listed value.
      for (const Choice& c : o->choices) {
        std::vector<std::string> spellings = c.aliases;
        spellings.push_back(c.value);
        for (const std::string& s : spellings) {
          const std::vector<std::string> args{o->name(), s};
          EXPECT_EQ(parse_arguments(*t.spec, args).value(o->name()), c.value)
              << t.command << " " << o->name() << " " << s;
        }
      }
    }
  }
  // Not vacuous: the tables together have more than 100 spellings.
  EXPECT_GT(checked, 100u);
}

TEST(CliGrammar, HelpIsMadeFromTheTableAndListsEveryOption) {
  for (const Table& t : all_tables()) {
    const std::string help = format_help(*t.spec);
    for (const Option* o : options_of(*t.spec))
      for (const std::string& spelling : o->names)
        EXPECT_NE(help.find(spelling), std::string::npos)
            << "rfm " << t.command << ": " << spelling;
    EXPECT_NE(help.find("--version"), std::string::npos);
    // The binary prints exactly that help, on standard output, exit code 0.
    std::string args;
    for (const std::string& s : t.selector) args += " " + s;
    int rc = -1;
    EXPECT_EQ(stdout_of(kCli + " " + t.command + args + " --help", &rc), help) << t.command;
    EXPECT_EQ(rc, 0);
    EXPECT_EQ(stdout_of(kCli + " " + t.command + args + " -h", &rc), help) << t.command;
    EXPECT_EQ(rc, 0);
    // --help wins over any other mistake on the line.
    EXPECT_EQ(stdout_of(kCli + " " + t.command + args + " --no-such-option --help", &rc), help);
    EXPECT_EQ(rc, 0);
  }
}

TEST(CliGrammar, EveryDocumentNamedInAHelpTextExists) {
  std::string texts = stdout_of(kCli + " --help");
  for (const Table& t : all_tables()) texts += format_help(*t.spec);
  const std::regex doc(R"(docs/[A-Za-z0-9_.-]+\.md)");
  std::set<std::string> named;
  for (auto it = std::sregex_iterator(texts.begin(), texts.end(), doc);
       it != std::sregex_iterator(); ++it)
    named.insert(it->str());
  EXPECT_GE(named.size(), 7u);  // not vacuous: the help texts do point to the docs
  for (const std::string& d : named)
    EXPECT_TRUE(std::filesystem::is_regular_file(std::string(RFM_SOURCE_DIR) + "/" + d)) << d;
}

TEST(CliGrammar, ParserConventions) {
  const Command* ortho = nullptr;
  for (const Command& c : commands())
    if (std::string(c.name) == "ortho") ortho = &c;
  ASSERT_NE(ortho, nullptr);
  const CommandSpec& spec = ortho->modes.front().spec();
  // --opt=value and -opt value; a negative number is a value, and a
  // positional when it stands alone.
  ParsedArgs p = parse_arguments(
      spec, {"--height=-12.5", "-te", "-1", "-2", "3", "4", "a.tif", "-", "-overwrite", "-7"});
  EXPECT_EQ(p.number("--height"), -12.5);
  EXPECT_EQ(p.numbers("-te"), (std::vector<double>{-1, -2, 3, 4}));
  EXPECT_TRUE(p.flag("--overwrite"));
  EXPECT_EQ(p.positionals(), (std::vector<std::string>{"a.tif", "-", "-7"}));
  // "--" ends the options.
  p = parse_arguments(spec, {"-q", "--", "-x.tif", "--json"});
  EXPECT_TRUE(p.flag("-q"));
  EXPECT_FALSE(p.flag("--json"));
  EXPECT_EQ(p.positionals(), (std::vector<std::string>{"-x.tif", "--json"}));
  // Repeatable options collect every value; the others are refused twice.
  p = parse_arguments(spec, {"-co", "TILED=YES", "-co=COMPRESS=LZW"});
  EXPECT_EQ(p.values("-co"), (std::vector<std::string>{"TILED=YES", "COMPRESS=LZW"}));
  EXPECT_THROW(parse_arguments(spec, {"--dem", "a.tif", "--dem", "b.tif"}), UsageError);
  // Case-insensitive choices give the listed spelling.
  EXPECT_EQ(parse_arguments(spec, {"--dem-interpolation", "Cubic"}).value("--dem-interpolation"),
            "cubic");
  EXPECT_EQ(parse_arguments(spec, {"-r", "Nearest"}).value("-r"), "near");
  // Malformed: the message says what was expected.
  const auto message = [&](const std::vector<std::string>& args) {
    try {
      parse_arguments(spec, args);
    } catch (const UsageError& e) {
      return std::string(e.what());
    }
    return std::string("(no error)");
  };
  EXPECT_EQ(message({"-r", "foo"}),
            "-r: expected near, bilinear, cubic, cubicspline, lanczos, average, rms, mode, max, "
            "min, med, q1, q3 or sum, found 'foo'");
  EXPECT_EQ(message({"-te", "1", "2", "3"}), "-te expects 4 values: XMIN YMIN XMAX YMAX");
  EXPECT_EQ(message({"--dem"}), "--dem expects a value (DEM)");
  EXPECT_EQ(message({"--dem", "--json"}), "--dem expects a value (DEM), found the option --json");
  EXPECT_EQ(message({"--height", "abc"}), "--height expects a finite number, got 'abc'");
  EXPECT_EQ(message({"--json=yes"}), "--json takes no value, got 'yes'");
  EXPECT_EQ(message({"--frobnicate"}), "unknown option '--frobnicate'");
  // A name the table does not have is a mistake in the command's code.
  EXPECT_THROW(p.value("--no-such-option"), std::logic_error);
}

TEST(CliGrammar, VersionOnEverySubCommand) {
  const std::string expected = std::string("rfm ") + rfm::library_version() + "\n";
  for (const Command& c : commands()) {
    int rc = -1;
    EXPECT_EQ(stdout_of(kCli + " " + c.name + " --version", &rc), expected) << c.name;
    EXPECT_EQ(rc, 0) << c.name;
  }
  EXPECT_EQ(stdout_of(kCli + " --version"), expected);
}

TEST(CliGrammar, EveryUsageErrorExitsTwo) {
  TempDir dir;
  std::string out;
  // No command at all, and an unknown one.
  EXPECT_EQ(run_command(kCli, &out), 2);
  EXPECT_NE(out.find("Usage: rfm <command>"), std::string::npos) << out;
  EXPECT_EQ(run_command(kCli + " frobnicate", &out), 2);
  // An unknown option on every command.
  for (const Command& c : commands()) {
    EXPECT_EQ(run_command(kCli + " " + c.name + " --frobnicate", &out), 2) << c.name;
    EXPECT_NE(out.find("unknown option '--frobnicate'"), std::string::npos) << out;
    EXPECT_NE(out.find("rfm " + std::string(c.name) + " --help"), std::string::npos) << out;
  }
  const std::string image = sample("ortho/ortho_image.tif");
  const std::string o = " -o " + dir.file("x.RPB");
  const struct {
    std::string args, message;
  } cases[] = {
      {"ortho " + image + " " + dir.file("o.tif") + " --height 500 -r foo",
       "-r: expected near, bilinear, cubic"},
      {"ortho " + image + " " + dir.file("o.tif") + " --height 500 -of NOSUCHDRIVER",
       "GDAL has no driver named 'NOSUCHDRIVER'"},
      {"ortho " + image + " " + dir.file("o.tif") + " --dem-interpolation nearest --height 1",
       "--dem-interpolation: expected bilinear or cubic, found 'nearest'"},
      {"ortho " + image + " " + dir.file("o.tif") + " --height", "--height expects a value (H)"},
      {"fit --model " + sample("aerial_frame.json") + " --height-range 650 950 --denominator x" + o,
       "--denominator: expected separate, common or none, found 'x'"},
      {"fit --model " + sample("aerial_frame.json") + " --model-format tiff" + o,
       "--model-format: expected auto, json, dg-xml"},
      {"fit --gcps g.csv --denominator x" + o,
       "--denominator: expected separate, common, none or auto, found 'x'"},
      {"fit --gcps g.csv --pixel-convention middle" + o,
       "--pixel-convention: expected corner or center, found 'middle'"},
      {"fit --gcps g.csv --model m.json" + o, "--model does not go with --gcps"},
      {"fit --model m.json --folds 3" + o, "--folds goes with --gcps"},
      {"refine " + kDgRpb + " --gcps g.csv --correction x" + o,
       "--correction: expected auto, shift, shift-drift, affine, radial or radial-k2, found 'x'"},
      {"convert " + kDgRpb + " --attach " + image + " --as tiff",
       "--as: expected rpb, rpctxt or aux, found 'tiff'"},
      {"convert " + kDgRpb + " " + dir.file("a.RPB") + " --overwrite=yes", "takes no value"},
      {"info " + kDgRpb + " " + kDgRpb, "expected exactly one SOURCE"},
      {"eval - --height 1", "MODEL cannot be '-': standard input holds the points"},
      {"refine - --gcps -" + o, "standard input was already read"},
  };
  for (const auto& c : cases) {
    EXPECT_EQ(run_command(kCli + " " + c.args + " < /dev/null", &out), 2) << c.args << "\n" << out;
    EXPECT_NE(out.find(c.message), std::string::npos) << c.args << "\n" << out;
  }
  // Nothing was written by any of them.
  EXPECT_TRUE(std::filesystem::is_empty(dir.path()));
}

TEST(CliGrammar, OptEqualsValueAndDoubleDashEndToEnd) {
  TempDir dir;
  // A file whose name starts with '-', after "--".
  const std::string dashed = dir.path() + "/-x.RPB";
  std::filesystem::copy_file(kDgRpb, dashed);
  std::string out;
  int rc = -1;
  const std::string plain = stdout_of(kCli + " info --json " + kDgRpb, &rc);
  ASSERT_EQ(rc, 0);
  ASSERT_EQ(run_command("cd " + dir.path() + " && " + kCli + " info --json -- -x.RPB", &out), 0)
      << out;
  nlohmann::json a = nlohmann::json::parse(plain), b = nlohmann::json::parse(out);
  EXPECT_EQ(b["source"]["path"], "-x.RPB");
  a["source"].erase("path");
  b["source"].erase("path");
  EXPECT_EQ(a, b);
  // Without "--" it is an option, and an unknown one.
  EXPECT_EQ(run_command("cd " + dir.path() + " && " + kCli + " info -x.RPB", &out), 2);
  EXPECT_NE(out.find("unknown option '-x.RPB'"), std::string::npos) << out;
  // --height=95 is --height 95.
  const std::string points = dir.file("p.txt");
  std::ofstream(points) << "12.58 41.88\n";
  const std::string spaced = stdout_of(kCli + " eval --height 95 " + kDgRpb + " < " + points);
  EXPECT_EQ(stdout_of(kCli + " eval --height=95 " + kDgRpb + " < " + points), spaced);
  EXPECT_EQ(spaced.rfind("failed", 0), std::string::npos) << spaced;
  // The GDAL spellings: -overwrite and --overwrite both replace.
  for (const std::string ow : {"-overwrite", "--overwrite"}) {
    ASSERT_EQ(run_command(kCli + " convert " + kDgRpb + " " + dir.file("a.json") + " " + ow, &out),
              0)
        << out;
  }
}

TEST(CliGrammar, QuietSuppressesProgressAndReports) {
  TempDir dir;
  const std::string image = sample("ortho/ortho_image.tif");
  std::string out;
  // ortho: the progress bar is there without -q, and nothing at all with it.
  ASSERT_EQ(run_command(kCli + " ortho " + image + " " + dir.file("a.tif") + " --height 500", &out),
            0);
  EXPECT_NE(out.find("0...10...20"), std::string::npos) << out;
  for (const std::string q : {"-q", "--quiet"}) {
    ASSERT_EQ(run_command(kCli + " ortho " + image + " " + dir.file("a.tif") +
                              " --height 500 -overwrite " + q,
                          &out),
              0);
    EXPECT_EQ(out, "") << q;
  }
  // convert: "Wrote ..." without -q; with -q the file is written silently.
  ASSERT_EQ(run_command(kCli + " convert " + kDgRpb + " " + dir.file("a.RPB"), &out), 0);
  EXPECT_EQ(out, "Wrote " + dir.file("a.RPB") + "\n");
  ASSERT_EQ(run_command(kCli + " convert -q " + kDgRpb + " " + dir.file("b.RPB"), &out), 0);
  EXPECT_EQ(out, "");
  EXPECT_EQ(read_all(dir.file("b.RPB")), read_all(dir.file("a.RPB")));
  // fit: the progress bar of the point generation goes away with -q.
  const std::string fit = kCli + " fit --model " + sample("aerial_frame.json") +
                          " --height-range 650 950 --grid 6x6 --layers 3 --order 1 -o ";
  ASSERT_EQ(run_command(fit + dir.file("f1.RPB"), &out), 0) << out;
  EXPECT_NE(out.find("0...10...20"), std::string::npos) << out;
  ASSERT_EQ(run_command(fit + dir.file("f2.RPB") + " -q", &out), 0) << out;
  EXPECT_EQ(out.find("0...10"), std::string::npos) << out;
  EXPECT_EQ(read_all(dir.file("f1.RPB")), read_all(dir.file("f2.RPB")));
  // ... and so does the report: nothing but what was asked for.
  EXPECT_NE(read_all(dir.file("f1.RPB")), "");
  ASSERT_EQ(run_command(fit + dir.file("f3.RPB") + " --quiet", &out), 0) << out;
  EXPECT_EQ(out, "");
  // refine: the report is its output, and -q drops it.
  const std::string qb = shared_data("rpc/orthority/qb2_basic1b.tif");
  const std::string refine = kCli + " refine " + qb + " --gcps " +
                             shared_data("rpc/orthority/gcps.geojson") + " --correction shift -o ";
  ASSERT_EQ(run_command(refine + dir.file("r1.RPB"), &out), 0) << out;
  EXPECT_NE(out.find("wrote " + dir.file("r1.RPB")), std::string::npos) << out;
  ASSERT_EQ(run_command(refine + dir.file("r2.RPB") + " -q", &out), 0) << out;
  EXPECT_EQ(out, "");
  EXPECT_EQ(read_all(dir.file("r1.RPB")), read_all(dir.file("r2.RPB")));
}

TEST(CliGrammar, ConvertJsonSaysWhatWasWritten) {
  TempDir dir;
  int rc = -1;
  const std::string ikonos = shared_data("rpc/rpcm/rpc_IKONOS.txt");
  const std::string out =
      stdout_of(kCli + " convert --json " + ikonos + " " + dir.file("ik_RPC.TXT"), &rc);
  ASSERT_EQ(rc, 0) << out;
  const nlohmann::json j = nlohmann::json::parse(out);
  EXPECT_EQ(j["source"], ikonos);
  EXPECT_EQ(j["source_format"], read_model(ikonos).source_format);
  EXPECT_EQ(j["variant"]["order"], 3);
  EXPECT_EQ(j["variant"]["denominator"], "common");  // IKONOS shares one denominator
  ASSERT_EQ(j["outputs"].size(), 1u);
  EXPECT_EQ(j["outputs"][0]["path"], dir.file("ik_RPC.TXT"));
  EXPECT_EQ(j["outputs"][0]["format"], "RPC TXT");
  EXPECT_EQ(read_model(dir.file("ik_RPC.TXT")).line_num, read_model(ikonos).line_num);

  // --attach: the sidecar written, the image it is for and GDAL's driver.
  const std::string tif = dir.file("scene.tif");
  test::write_blank_geotiff(tif, 16, 16);
  const std::string att =
      stdout_of(kCli + " convert " + kDgRpb + " --attach " + tif + " --as=rpctxt --json -q", &rc);
  ASSERT_EQ(rc, 0) << att;
  const nlohmann::json k = nlohmann::json::parse(att);
  EXPECT_EQ(k["source_format"], "RPB");
  EXPECT_EQ(k["variant"]["denominator"], "separate");
  EXPECT_EQ(k["outputs"][0]["path"], dir.file("scene_RPC.TXT"));
  EXPECT_EQ(k["outputs"][0]["format"], "RPC TXT");
  EXPECT_EQ(k["outputs"][0]["attached_to"], tif);
  EXPECT_EQ(k["outputs"][0]["gdal_driver"], "GTiff");
  EXPECT_TRUE(std::filesystem::exists(dir.file("scene_RPC.TXT")));
}

TEST(CliGrammar, EvalJsonLinesMatchTheTextOutput) {
  TempDir dir;
  const std::string text = stdout_of(kCli + " eval --inverse " + kDgRpb + " < /dev/null");
  EXPECT_EQ(text, "");
  std::ofstream(dir.file("img.txt")) << "848.26392192 806.702140394 95\n\n1e12 1e12 0\n";
  const std::string plain = stdout_of(kCli + " eval -i " + kDgRpb + " < " + dir.file("img.txt"));
  const std::string json =
      stdout_of(kCli + " eval -i --json " + kDgRpb + " < " + dir.file("img.txt"));
  std::istringstream lines(json);
  std::string first, second;
  std::getline(lines, first);
  std::getline(lines, second);
  const nlohmann::json a = nlohmann::json::parse(first), b = nlohmann::json::parse(second);
  EXPECT_EQ(a["line"], 1);
  std::istringstream p(plain);
  double lon = 0, lat = 0, h = 0;
  p >> lon >> lat >> h;
  EXPECT_EQ(a["lon"].get<double>(), lon);
  EXPECT_EQ(a["lat"].get<double>(), lat);
  EXPECT_EQ(a["height"].get<double>(), 95.0);
  // The empty line 2 is skipped; line 3 failed, with the reason.
  EXPECT_EQ(b["line"], 3);
  EXPECT_TRUE(b["failed"].is_string()) << second;
}

}  // namespace
}  // namespace rfm::cli
