// Nothing is lost: an output that is an input, or two outputs that are one
// file, are usage errors before any work (whatever --overwrite says);
// --overwrite keeps the replaced file's mode and writes through a symlink;
// a signal removes the temporary output. Every refused command leaves every
// file of its folder byte-identical, with its mode.
#include <gtest/gtest.h>
#include <sys/stat.h>
#include <unistd.h>

#include <filesystem>
#include <string>

#include "support/cli_runner.hpp"
#include "support/file_snapshot.hpp"
#include "support/test_data.hpp"

namespace {

using namespace rfm;
namespace fs = std::filesystem;
using test::kCli;

const std::string kGrid = " -te 6.9925 44.9965 7.0075 45.0035 -tr 0.00002 0.00002 -q";

// The ortho sample's image (with its RPB) and DEM, copied into `dir`.
void copy_ortho_inputs(const test::TempDir& dir) {
  fs::copy_file(test::sample("ortho/ortho_image.tif"), dir.file("img.tif"));
  fs::copy_file(test::sample("ortho/ortho_image.RPB"), dir.file("img.RPB"));
  fs::copy_file(test::sample("ortho/ortho_dem.tif"), dir.file("dem.tif"));
}

unsigned mode_of(const std::string& path) {
  struct stat st {};
  ::stat(path.c_str(), &st);
  return st.st_mode & 07777;
}

// Runs `command` in `dir`, which it must leave as it was: exit status 2, the
// message contains `expected`.
void expect_refused(const test::TempDir& dir, const std::string& command,
                    const std::string& expected) {
  const test::FolderSnapshot before(dir.path());
  std::string out;
  EXPECT_EQ(test::run_command(command, &out), 2) << command << "\n" << out;
  EXPECT_NE(out.find(expected), std::string::npos) << command << "\n" << out;
  EXPECT_EQ(before.differences(), "") << command;
}

TEST(OutputSafety, OrthoRefusesToReplaceItsInputs) {
  test::TempDir dir;
  copy_ortho_inputs(dir);
  const std::string img = dir.file("img.tif"), dem = dir.file("dem.tif");
  ::chmod(img.c_str(), 0640);
  ::symlink(img.c_str(), dir.file("link.tif").c_str());
  ::link(dem.c_str(), dir.file("hard.tif").c_str());
  const std::string ortho = kCli + " ortho ";
  expect_refused(dir, ortho + img + " " + img + " --dem " + dem + kGrid + " -overwrite",
                 img + ": the output is the same file as the image; refusing to replace an input");
  expect_refused(dir, ortho + img + " " + dem + " --dem " + dem + kGrid + " -overwrite",
                 dem + ": the output is the same file as the DEM");
  // Another spelling, a symlink, a hard link: the same file.
  expect_refused(dir,
                 "cd " + dir.path() + " && " + ortho + "./img.tif ../" +
                     fs::path(dir.path()).filename().string() + "/img.tif --dem dem.tif" + kGrid +
                     " -overwrite",
                 "the output is the same file as the image");
  expect_refused(dir,
                 ortho + img + " " + dir.file("link.tif") + " --dem " + dem + kGrid + " -overwrite",
                 "the output is the same file as the image (" + img + ")");
  expect_refused(dir,
                 ortho + img + " " + dir.file("hard.tif") + " --dem " + dem + kGrid + " -overwrite",
                 "the output is the same file as the DEM (" + dem + ")");
  expect_refused(dir, ortho + img + " " + dem + " --dem " + dem + kGrid + " -overwrite -of VRT",
                 "the output is the same file as the DEM");
}

TEST(OutputSafety, FitAndRefineRefuseOutputsThatAreOneFile) {
  test::TempDir dir;
  const std::string fit = kCli + " fit --model " + test::sample("aerial_frame.json") +
                          " --height-range 650 950 --grid 6x6 --layers 3 --order 1 -q";
  test::write_all(dir.file("m.json"), "previous model\n");
  expect_refused(
      dir, fit + " -o " + dir.file("m.json") + " --report " + dir.file("m.json") + " --overwrite",
      dir.file("m.json") + ": the output and the report are the same file");
  expect_refused(dir, fit + " -o " + dir.file("a.RPB") + " -o " + dir.file("a.RPB"),
                 "output 1 and output 2 are the same file");
  const std::string qb = test::shared_data("rpc/orthority/qb2_basic1b.tif");
  const std::string gcps = test::shared_data("rpc/orthority/gcps.geojson");
  const std::string refine = kCli + " refine " + qb + " --gcps " + gcps + " --correction shift";
  expect_refused(
      dir,
      refine + " -o " + dir.file("m.json") + " --report " + dir.file("m.json") + " --overwrite",
      "the output and the report are the same file");
  // The GCP file is an input of refine.
  fs::copy_file(gcps, dir.file("g.geojson"));
  expect_refused(dir,
                 kCli + " refine " + qb + " --gcps " + dir.file("g.geojson") +
                     " --correction shift -o x.RPB --report " + dir.file("g.geojson") +
                     " --overwrite",
                 "the report is the same file as the GCP file");
}

TEST(OutputSafety, ConvertRefusesToReplaceItsSource) {
  test::TempDir dir;
  fs::copy_file(test::kDgRpb, dir.file("a.RPB"));
  ::symlink(dir.file("a.RPB").c_str(), dir.file("l.RPB").c_str());
  expect_refused(dir,
                 kCli + " convert " + dir.file("a.RPB") + " " + dir.file("a.RPB") + " --overwrite",
                 "the destination is the same file as the source");
  expect_refused(dir,
                 kCli + " convert " + dir.file("l.RPB") + " " + dir.file("a.RPB") + " --overwrite",
                 "the destination is the same file as the source");
}

TEST(OutputSafety, OverwriteKeepsTheModeAndWritesThroughSymlinks) {
  test::TempDir dir;
  const std::string rpb = test::kDgRpb;
  // A model file: 0600 stays 0600.
  test::write_all(dir.file("m.json"), "old\n");
  ::chmod(dir.file("m.json").c_str(), 0600);
  std::string out;
  ASSERT_EQ(test::run_command(
                kCli + " convert -q " + rpb + " " + dir.file("m.json") + " --overwrite", &out),
            0)
      << out;
  EXPECT_EQ(mode_of(dir.file("m.json")), 0600u);
  EXPECT_NE(test::read_all(dir.file("m.json")), "old\n");
  // Through a symlink: the link stays a link, its target gets the model.
  fs::create_directory(dir.file("real"));
  test::write_all(dir.file("real/t.json"), "old\n");
  ::chmod(dir.file("real/t.json").c_str(), 0640);
  ::symlink("real/t.json", dir.file("link.json").c_str());
  ASSERT_EQ(test::run_command(
                kCli + " convert -q " + rpb + " " + dir.file("link.json") + " --overwrite", &out),
            0)
      << out;
  EXPECT_TRUE(fs::is_symlink(dir.file("link.json")));
  EXPECT_EQ(test::read_all(dir.file("real/t.json")), test::read_all(dir.file("m.json")));
  EXPECT_EQ(mode_of(dir.file("real/t.json")), 0640u);
  // The ortho GeoTIFF the same way.
  copy_ortho_inputs(dir);
  test::write_all(dir.file("real/o.tif"), "old\n");
  ::chmod(dir.file("real/o.tif").c_str(), 0600);
  ::symlink("real/o.tif", dir.file("o.tif").c_str());
  ASSERT_EQ(test::run_command(kCli + " ortho " + dir.file("img.tif") + " " + dir.file("o.tif") +
                                  " --dem " + dir.file("dem.tif") + kGrid + " -overwrite",
                              &out),
            0)
      << out;
  EXPECT_TRUE(fs::is_symlink(dir.file("o.tif")));
  EXPECT_EQ(mode_of(dir.file("real/o.tif")), 0600u);
  EXPECT_GT(fs::file_size(dir.file("real/o.tif")), 100000u);
  for (const auto& e : fs::directory_iterator(dir.file("real")))
    EXPECT_EQ(e.path().filename().string().find("tmp"), std::string::npos) << e.path();
}

// SIGTERM, SIGINT, SIGHUP during an ortho: the temporary GeoTIFF goes away,
// the exit status still says the signal.
TEST(OutputSafety, SignalsRemoveTheTemporaryOutput) {
  for (const char* sig : {"TERM", "INT", "HUP"}) {
    test::TempDir dir;
    copy_ortho_inputs(dir);
    // A grid large enough that the warp is still running when the signal
    // arrives (the temporary file exists from the start of the warp).
    const std::string script =
        "set -m; cd " + dir.path() + " && { " + kCli +
        " ortho img.tif o.tif --dem dem.tif -te 6.9925 44.9965 7.0075 45.0035 -tr 0.000001 "
        "0.000001 -r cubic -q & pid=$!; }; "
        "for i in $(seq 1 2000); do ls -a | grep -q rfm-tmp && break; sleep 0.01; done; "
        "ls -a | grep -q rfm-tmp || echo NO-TEMPORARY-FILE; kill -" +
        std::string(sig) + " $pid; wait $pid; echo status=$?";
    std::string out;
    test::run_command("bash -c '" + script + "'", &out);
    SCOPED_TRACE(sig);
    EXPECT_EQ(out.find("NO-TEMPORARY-FILE"), std::string::npos) << out;
    EXPECT_NE(out.find("status=" + std::to_string(128 + (std::string(sig) == "TERM"  ? 15
                                                         : std::string(sig) == "INT" ? 2
                                                                                     : 1))),
              std::string::npos)
        << out;
    for (const auto& e : fs::directory_iterator(dir.path()))
      EXPECT_EQ(e.path().filename().string().find("rfm-tmp"), std::string::npos) << e.path();
    EXPECT_FALSE(fs::exists(dir.file("o.tif")));
  }
}

}  // namespace

namespace {

// A 3 MiB tmpfs, mounted for the test (root with CAP_SYS_ADMIN); unmounted
// by the destructor. ok() is false where mounting is not allowed.
class SmallDisk {
 public:
  SmallDisk() : path_(dir_.file("disk")) {
    fs::create_directory(path_);
    ok_ = test::run_command("mount -t tmpfs -o size=3m tmpfs " + path_) == 0;
  }
  ~SmallDisk() {
    if (ok_) test::run_command("umount " + path_);
  }
  bool ok() const { return ok_; }
  std::string file(const std::string& name) const { return path_ + "/" + name; }
  // Leaves about `free_kib` KiB free.
  void fill_to(int free_kib) const {
    test::run_command("dd if=/dev/zero of=" + file("filler") +
                      " bs=1k count=" + std::to_string(3072 - free_kib) + " 2>/dev/null");
  }

 private:
  test::TempDir dir_;
  std::string path_;
  bool ok_ = false;
};

// A full disk: refused before the warp when the folder has less room than
// the raster, and when the disk fills up during the warp (GDAL 3.6 reports
// it only through CPLError) no truncated output is renamed into place.
TEST(OutputSafety, AFullDiskIsAClearErrorAndLeavesNoOutput) {
  const SmallDisk disk;
  if (!disk.ok()) GTEST_SKIP() << "cannot mount a tmpfs here (needs root with CAP_SYS_ADMIN)";
  test::TempDir dir;
  copy_ortho_inputs(dir);
  const std::string ortho = kCli + " ortho " + dir.file("img.tif") + " " + disk.file("o.tif") +
                            " --dem " + dir.file("dem.tif") +
                            " -te 6.9925 44.9965 7.0075 45.0035 -q";
  disk.fill_to(1100);
  std::string out;
  // 1500 x 700 bytes need 2.0 MiB with the margin: refused at once.
  EXPECT_EQ(test::run_command(ortho + " -tr 0.00001 0.00001", &out), 1) << out;
  EXPECT_NE(out.find(disk.file("o.tif") + ": not enough free space in "), std::string::npos) << out;
  EXPECT_NE(out.find("MiB are free"), std::string::npos) << out;
  // A creation option COMPRESS= lowers the estimate below what the
  // uncompressed 3000 x 1400 raster needs: the disk fills during the warp.
  disk.fill_to(1500);
  EXPECT_EQ(test::run_command(ortho + " -tr 0.000005 0.000005 -co COMPRESS=NONE", &out), 1) << out;
  EXPECT_NE(out.find(disk.file("o.tif") + ": GDAL could not write the output ("), std::string::npos)
      << out;
  EXPECT_NE(out.find("is the disk full?"), std::string::npos) << out;
  for (const auto& e : fs::directory_iterator(fs::path(disk.file("filler")).parent_path()))
    EXPECT_EQ(e.path().filename().string(), "filler") << e.path();
}

}  // namespace
