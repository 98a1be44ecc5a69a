// The oracle test over every RPC file in ../shared/data/rpc that GDAL 3.6.2
// reads: our model, read straight from the file with rfm::read_model, must
// agree with GDAL's own RPC transformer built from the RPC domain GDAL reads
// from the file staged next to a blank GeoTIFF (as ../shared/data/README.md,
// "GDAL 3.6.2 checks", describes), to 1e-9 px on an 11x11x5 grid over the
// model's domain. For DIMAP, which GDAL reads with a pixel shift, the offsets
// must equal GDAL's.
//
// Skipped, because GDAL 3.6.2 does not read them: rpcm JAX_068_001_RGB.json
// (rpcm's own JSON, not a GDAL format) and the OTB/OSSIM .geom files.
#include <gdal.h>
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <functional>
#include <iostream>
#include <string>
#include <vector>

#include "formats/dimap_rpc_format.hpp"
#include "formats/gdal_rpc_source.hpp"
#include "rfm/formats/model_io.hpp"
#include "rfm/model/ground_to_image.hpp"
#include "rfm/util/error.hpp"
#include "rfm/util/number_text.hpp"
#include "support/gdal_oracle.hpp"
#include "support/test_data.hpp"

namespace fs = std::filesystem;
using rfm::test::shared_data;
using rfm::test::TempDir;

namespace {

struct SidecarCopy {
  std::string from;  // relative to ../shared/data
  std::string as;    // name in the staging folder
};

struct Case {
  std::string label;
  std::string source;  // relative to ../shared/data; what read_model reads
  std::string expected_format;
  // Blank GeoTIFF name + sidecars; empty image = GDAL opens `source` itself.
  std::string image;
  std::vector<SidecarCopy> sidecars;
  bool dimap = false;
};

const std::string G = "rpc/gdal_autotest/";
const std::string R = "rpc/rpcm/";
const std::string S = "rpc/shareloc/";

std::vector<Case> all_cases() {
  return {
      {"1 md_dg.RPB",
       G + "md_dg.RPB",
       "RPB",
       "img.tif",
       {{G + "md_dg.RPB", "img.RPB"}, {G + "md_dg.IMD", "img.IMD"}}},
      {"2 md_dg_2.XML", G + "md_dg_2.XML", "DG_XML", "img.tif", {{G + "md_dg_2.XML", "img.XML"}}},
      {"3 md_ge_rgb_0010000_rpc.txt",
       G + "md_ge_rgb_0010000_rpc.txt",
       "RPC_TXT",
       "img.tif",
       {{G + "md_ge_rgb_0010000_rpc.txt", "img_rpc.txt"}}},
      {"4 md_kompsat.rpc",
       G + "md_kompsat.rpc",
       "RPC_TXT",
       "img.tif",
       {{G + "md_kompsat.rpc", "img.rpc"}, {G + "md_kompsat.txt", "img.txt"}}},
      {"5 md_eros.rpc",
       G + "md_eros.rpc",
       "RPC_TXT",
       "img.tif",
       {{G + "md_eros.rpc", "img.rpc"}, {G + "md_eros.pass", "img.pass"}}},
      {"6 md_ov_rpc.txt",
       G + "md_ov_rpc.txt",
       "RPC_TXT",
       "img.tif",
       {{G + "md_ov_rpc.txt", "img_rpc.txt"}, {G + "md_ov.pvl", "img.pvl"}}},
      {"7 test_rpc.txt",
       G + "test_rpc.txt",
       "RPC_TXT",
       "img.tif",
       {{G + "test_rpc.txt", "img_rpc.txt"}}},
      {"8 RPC-md_alos.txt",
       G + "RPC-md_alos.txt",
       "ALOS_RPC",
       "IMG-x.tif",
       {{G + "RPC-md_alos.txt", "RPC-x.txt"}, {G + "summary.txt", "summary.txt"}}},
      {"9 byte_rpc.tif", G + "byte_rpc.tif", "GDAL_GTiff", "", {}},
      {"10 rpc.vrt", G + "rpc.vrt", "GDAL_VRT", "", {}},
      {"11 RPC_md_ple.XML + DIM",
       G + "RPC_md_ple.XML",
       "DIMAP_V2",
       "IMG_md_ple_R1C1.tif",
       {{G + "RPC_md_ple.XML", "RPC_md_ple.XML"}, {G + "DIM_md_ple.XML", "DIM_md_ple.XML"}},
       true},
      {"12 RPC_md_pneo.XML + DIM",
       G + "RPC_md_pneo.XML",
       "DIMAP_V3",
       "IMG_md_pneo_R1C1.tif",
       {{G + "RPC_md_pneo.XML", "RPC_md_pneo.XML"}, {G + "DIM_md_pneo.XML", "DIM_md_pneo.XML"}},
       true},
      {"13 rpcm rpc_IKONOS.txt",
       R + "rpc_IKONOS.txt",
       "RPC_TXT",
       "img.tif",
       {{R + "rpc_IKONOS.txt", "img_rpc.txt"}}},
      {"14 rpcm rpc_PLANET_L1A.txt",
       R + "rpc_PLANET_L1A.txt",
       "RPC_TXT",
       "img.tif",
       {{R + "rpc_PLANET_L1A.txt", "img_RPC.TXT"}}},
      {"15 rpcm rpc_PLANET_L1B.txt",
       R + "rpc_PLANET_L1B.txt",
       "RPC_TXT",
       "img.tif",
       {{R + "rpc_PLANET_L1B.txt", "img_RPC.TXT"}}},
      {"16 rpcm SkySat _RPC.TXT",
       R + "20191015_073816_ssc1d3_0011_basic_l1a_panchromatic_dn_RPC.TXT",
       "RPC_TXT",
       "img.tif",
       {{R + "20191015_073816_ssc1d3_0011_basic_l1a_panchromatic_dn_RPC.TXT", "img_RPC.TXT"}}},
      {"17 rpcm rpc_PLEIADES.xml",
       R + "rpc_PLEIADES.xml",
       "DIMAP_V2",
       "IMG_x_R1C1.tif",
       {{R + "rpc_PLEIADES.xml", "RPC_x.XML"}},
       true},
      {"18 rpcm rpc_SPOT6.xml",
       R + "rpc_SPOT6.xml",
       "DIMAP_V2",
       "IMG_x_R1C1.tif",
       {{R + "rpc_SPOT6.xml", "RPC_x.XML"}},
       true},
      {"19 rpcm rpc_WV2.xml",
       R + "rpc_WV2.xml",
       "DG_XML",
       "img.tif",
       {{R + "rpc_WV2.xml", "img.XML"}}},
      {"20 rpcm rpc_WV1.xml",
       "rigorous/rpcm_worldview/rpc_WV1.xml",
       "DG_XML",
       "img.tif",
       {{"rigorous/rpcm_worldview/rpc_WV1.xml", "img.XML"}}},
      {"21 rpcm rpc_WV3.xml",
       "rigorous/rpcm_worldview/rpc_WV3.xml",
       "DG_XML",
       "img.tif",
       {{"rigorous/rpcm_worldview/rpc_WV3.xml", "img.XML"}}},
      {"23 shareloc 178608",
       S + "RPC_PHR1B_P_201709281038045_SEN_PRG_FC_178608-001.XML",
       "DIMAP_V2",
       "IMG_x_R1C1.tif",
       {{S + "RPC_PHR1B_P_201709281038045_SEN_PRG_FC_178608-001.XML", "RPC_x.XML"}},
       true},
      {"24 shareloc 178609",
       S + "RPC_PHR1B_P_201709281038393_SEN_PRG_FC_178609-001.XML",
       "DIMAP_V2",
       "IMG_x_R1C1.tif",
       {{S + "RPC_PHR1B_P_201709281038393_SEN_PRG_FC_178609-001.XML", "RPC_x.XML"}},
       true},
      {"25 shareloc oise",
       S + "RPC_PHR1A_P_202503191043438_SEN_7342362101-1.XML",
       "DIMAP_V2",
       "IMG_x_R1C1.tif",
       {{S + "RPC_PHR1A_P_202503191043438_SEN_7342362101-1.XML", "RPC_x.XML"}},
       true},
      {"26 shareloc ventoux",
       S + "RPC_PHR1B_P_201308051042194_SEN_690908101-001.XML",
       "DIMAP_V2",
       "IMG_x_R1C1.tif",
       {{S + "RPC_PHR1B_P_201308051042194_SEN_690908101-001.XML", "RPC_x.XML"}},
       true},
      {"27 shareloc GeoTIFF RPC tag",
       S + "PHR1B_P_201709281038393_SEN_PRG_FC_178609-001.tif",
       "GDAL_GTiff",
       "",
       {}},
      {"28 shareloc wv3_20.NTF", S + "wv3_20.NTF", "GDAL_NITF", "", {}},
      {"29 shareloc wv3_30.NTF", S + "wv3_30.NTF", "GDAL_NITF", "", {}},
      {"32 orthority qb2_basic1b.tif", "rpc/orthority/qb2_basic1b.tif", "GDAL_GTiff", "", {}},
  };
}

// Stages the case for GDAL and returns the path GDAL opens.
std::string stage(const Case& c, const TempDir& dir) {
  if (c.image.empty()) return shared_data(c.source);
  rfm::test::write_blank_geotiff(dir.file(c.image), 16, 16);
  for (const SidecarCopy& s : c.sidecars) fs::copy_file(shared_data(s.from), dir.file(s.as));
  return dir.file(c.image);
}

double value_of(const rfm::KeyValues& kv, const char* key) {
  const std::string* v = rfm::find_key(kv, key);
  if (!v) return std::nan("");
  const auto d = rfm::parse_double(*v, true);
  return d ? *d : std::nan("");
}

TEST(AllSharedRpc, EveryFileGdalReadsAgreesWithGdalsTransformer) {
  int checked = 0;
  for (const Case& c : all_cases()) {
    SCOPED_TRACE(c.label);
    TempDir dir;
    const std::string gdal_path = stage(c, dir);
    const rfm::KeyValues domain = rfm::test::gdal_rpc_domain(gdal_path);
    ASSERT_GE(domain.size(), 14u) << "GDAL finds no complete RPC domain for " << gdal_path;

    const rfm::RfmModel ours = rfm::read_model(shared_data(c.source));
    EXPECT_EQ(ours.source_format, c.expected_format);
    const rfm::test::GdalRpcOracle oracle(domain);

    if (c.dimap) {
      // GDAL converts the DIMAP offsets (1-based for v2, FIRST_COL for v3).
      EXPECT_NEAR(ours.norm.line_off, value_of(domain, "LINE_OFF"), 1e-9);
      EXPECT_NEAR(ours.norm.samp_off, value_of(domain, "SAMP_OFF"), 1e-9);
    }

    const rfm::GroundBox box = ours.ground_domain();
    double worst = 0.0;
    int n = 0;
    for (int i = 0; i <= 10; ++i)
      for (int j = 0; j <= 10; ++j)
        for (int k = 0; k <= 4; ++k) {
          const rfm::GroundPoint g{box.min_lon + (box.max_lon - box.min_lon) * i / 10.0,
                                   box.min_lat + (box.max_lat - box.min_lat) * j / 10.0,
                                   box.min_height + (box.max_height - box.min_height) * k / 4.0};
          rfm::ImagePoint expected;
          ASSERT_TRUE(oracle.ground_to_image(g, expected));
          const rfm::ImagePoint got = rfm::ground_to_image(ours, g);
          worst = std::max(
              {worst, std::fabs(got.col - expected.col), std::fabs(got.row - expected.row)});
          ++n;
        }
    EXPECT_EQ(n, 605);
    EXPECT_LE(worst, 1e-9) << "max |ours - GDAL| = " << worst << " px";
    std::cout << "[ info ] " << c.label << ": max |ours - GDAL| = " << worst << " px\n";
    ++checked;
  }
  EXPECT_EQ(checked, 29);
}

// PHRDIMAP (DIMAP v1) staged as RPC_x.XML: GDAL's Pleiades reader finds none
// of the RFM_Validity keys it expects, and its domain is unusable. Both GDAL's
// transformer and our GDAL source refuse it; our DIMAP v1 reader reads it.
TEST(AllSharedRpc, PhrDimapV1IsUnusableThroughGdalButReadDirectly) {
  const std::string phr = "rigorous/shareloc_pleiades/PHRDIMAP_P1BP--2018122638935449CP.XML";
  TempDir dir;
  rfm::test::write_blank_geotiff(dir.file("IMG_x_R1C1.tif"), 16, 16);
  fs::copy_file(shared_data(phr), dir.file("RPC_x.XML"));
  const rfm::KeyValues domain = rfm::test::gdal_rpc_domain(dir.file("IMG_x_R1C1.tif"));
  EXPECT_LT(domain.size(), 14u);
  // GDAL 3.6.2 accepts the domain (empty coefficient strings, no offsets) but
  // its transformer then yields NaN: unusable.
  try {
    const rfm::test::GdalRpcOracle oracle(domain);
    rfm::ImagePoint p;
    const bool ok = oracle.ground_to_image({2.23, 31.02, 575.0}, p);
    EXPECT_TRUE(!ok || !std::isfinite(p.col) || !std::isfinite(p.row)) << p.col << " " << p.row;
  } catch (const std::runtime_error&) {
    // Refusing it outright is fine too.
  }
  try {
    rfm::read_gdal_rpc_model(dir.file("IMG_x_R1C1.tif"));
    FAIL() << "expected rfm::Error";
  } catch (const rfm::Error& e) {
    const std::string msg = e.what();
    EXPECT_NE(msg.find("IMG_x_R1C1.tif"), std::string::npos) << msg;
    EXPECT_NE(msg.find("missing key"), std::string::npos) << msg;
  }
  const rfm::RfmModel m = rfm::read_model(shared_data(phr));
  EXPECT_EQ(m.source_format, "DIMAP_V1");
  EXPECT_DOUBLE_EQ(m.norm.samp_off, 20000.5 - 1.0);
  EXPECT_DOUBLE_EQ(m.norm.line_off, 19124.5 - 1.0);
  EXPECT_DOUBLE_EQ(m.norm.height_off, 575.0);
  ASSERT_TRUE(m.image_validity.has_value());
  EXPECT_DOUBLE_EQ(m.image_validity->min_col, 0.0);
  EXPECT_DOUBLE_EQ(m.image_validity->max_col, 40000.0);
  EXPECT_DOUBLE_EQ(m.image_validity->max_row, 38248.0);
}

// A CNES location grid (rigorous model, lon/lat band pairs per altitude) vs
// an RPC: max |ours(lon,lat,h) - grid node (col,row)| in pixels, per altitude.
// Grid node (i, j) sits at image (x0 + j*dx, y0 + i*dy) of the grid's
// geotransform, in GDAL's corner convention (README, cross-check 1).
std::vector<std::pair<double, double>> grid_errors(const std::string& grid_path,
                                                   const rfm::RfmModel& m) {
  rfm::ensure_gdal_registered();
  GDALDatasetH ds = GDALOpen(grid_path.c_str(), GA_ReadOnly);
  EXPECT_NE(ds, nullptr);
  if (!ds) return {};
  double gt[6];
  GDALGetGeoTransform(ds, gt);
  const int w = GDALGetRasterXSize(ds), h = GDALGetRasterYSize(ds);
  const int bands = GDALGetRasterCount(ds);
  std::vector<std::pair<double, double>> out;
  std::vector<double> lon(static_cast<std::size_t>(w * h)), lat(lon.size());
  for (int b = 0; b + 1 < bands; b += 2) {
    const char* alt = GDALGetMetadataItem(ds, ("ALTITUDE_B" + std::to_string(b)).c_str(), "");
    if (!alt) continue;
    const double height = std::stod(alt);
    CPLErr e1 = GDALRasterIO(GDALGetRasterBand(ds, b + 1), GF_Read, 0, 0, w, h, lon.data(), w, h,
                             GDT_Float64, 0, 0);
    CPLErr e2 = GDALRasterIO(GDALGetRasterBand(ds, b + 2), GF_Read, 0, 0, w, h, lat.data(), w, h,
                             GDT_Float64, 0, 0);
    EXPECT_EQ(e1, CE_None);
    EXPECT_EQ(e2, CE_None);
    double worst = 0.0;
    for (int i = 0; i < h; ++i)
      for (int j = 0; j < w; ++j) {
        const std::size_t k = static_cast<std::size_t>(i * w + j);
        const rfm::ImagePoint p = rfm::ground_to_image(m, {lon[k], lat[k], height});
        worst = std::max({worst, std::fabs(p.col - (gt[0] + j * gt[1])),
                          std::fabs(p.row - (gt[3] + i * gt[5]))});
      }
    out.emplace_back(height, worst);
  }
  GDALClose(ds);
  return out;
}

// DIMAP v1 Global_RFM vs the CNES grid of the same image: 1-based pixel
// centre confirmed (a wrong half- or one-pixel convention gives >= 0.5 px).
TEST(AllSharedRpc, PhrDimapV1MatchesTheCnesLocationGrid) {
  const rfm::RfmModel m = rfm::read_model(
      shared_data("rigorous/shareloc_pleiades/PHRDIMAP_P1BP--2018122638935449CP.XML"));
  const auto errors =
      grid_errors(shared_data("rigorous/shareloc_pleiades/GRID_P1BP--2018122638935449CP.tif"), m);
  ASSERT_EQ(errors.size(), 9u);
  for (const auto& [height, worst] : errors) {
    SCOPED_TRACE("altitude " + std::to_string(height));
    std::cout << "[ info ] PHRDIMAP v1 vs grid, h = " << height << " m: max " << worst << " px\n";
    if (std::fabs(height - 586.25) < 1e-6) {
      EXPECT_LE(worst, 0.003);
    }
    if (height > -31 && height < 1203) {
      EXPECT_LE(worst, 0.03);
    }
  }
}

// DIMAP v2 RPC_*.XML vs the CNES grid of the same image (README pairing
// 178608 <-> GRID_P1BP--2017092838284574CP): confirms GDAL's -1 shift.
TEST(AllSharedRpc, DimapV2MatchesTheCnesLocationGrid) {
  const rfm::RfmModel m = rfm::read_model(
      shared_data("rpc/shareloc/RPC_PHR1B_P_201709281038045_SEN_PRG_FC_178608-001.XML"));
  const auto errors =
      grid_errors(shared_data("rigorous/shareloc_pleiades/GRID_P1BP--2017092838284574CP.tif"), m);
  ASSERT_FALSE(errors.empty());
  for (const auto& [height, worst] : errors) {
    SCOPED_TRACE("altitude " + std::to_string(height));
    std::cout << "[ info ] DIMAP v2 178608 vs grid, h = " << height << " m: max " << worst
              << " px\n";
    if (height > -31 && height < 1203) {
      EXPECT_LE(worst, 0.005);
    }
  }
}

// The direct (image->ground) models DIMAP files carry invert their inverse
// models to a few hundredths of a pixel (README cross-check 3), except the
// Oise strip, whose vendor direct model is known to be off by ~70 px.
TEST(AllSharedRpc, DimapDirectModelsInvertTheRpc) {
  struct C {
    std::string path;
    double max_px;
  };
  const std::vector<C> cases = {
      {"rpc/rpcm/rpc_PLEIADES.xml", 0.05},
      {"rpc/rpcm/rpc_SPOT6.xml", 0.05},
      {"rpc/gdal_autotest/RPC_md_ple.XML", 0.05},
      {"rpc/gdal_autotest/RPC_md_pneo.XML", 0.05},
      {"rpc/shareloc/RPC_PHR1B_P_201709281038045_SEN_PRG_FC_178608-001.XML", 0.05},
      {"rigorous/shareloc_pleiades/PHRDIMAP_P1BP--2018122638935449CP.XML", 0.05},
  };
  for (const C& c : cases) {
    SCOPED_TRACE(c.path);
    const rfm::DimapRpc d = rfm::read_dimap_rpc_file(shared_data(c.path));
    ASSERT_TRUE(d.direct.has_value());
    const rfm::ImageBox ib = d.model.image_domain();
    const rfm::GroundBox gb = d.model.ground_domain();
    double worst = 0.0;
    for (int i = 1; i < 10; ++i)
      for (int j = 1; j < 10; ++j)
        for (int k = 0; k <= 2; ++k) {
          const rfm::ImagePoint p{ib.min_col + (ib.max_col - ib.min_col) * i / 10.0,
                                  ib.min_row + (ib.max_row - ib.min_row) * j / 10.0};
          const double h = gb.min_height + (gb.max_height - gb.min_height) * k / 2.0;
          const rfm::GroundPoint g = rfm::evaluate_inverse_rfm(*d.direct, d.model.norm, p, h);
          const rfm::ImagePoint back = rfm::ground_to_image(d.model, g);
          worst = std::max({worst, std::fabs(back.col - p.col), std::fabs(back.row - p.row)});
        }
    EXPECT_LE(worst, c.max_px);
    std::cout << "[ info ] direct->inverse round trip " << c.path << ": max " << worst << " px\n";
  }
  const rfm::DimapRpc oise = rfm::read_dimap_rpc_file(
      shared_data("rpc/shareloc/RPC_PHR1A_P_202503191043438_SEN_7342362101-1.XML"));
  ASSERT_TRUE(oise.direct.has_value());
  const rfm::ImageBox ib = oise.model.image_domain();
  const rfm::ImagePoint centre{(ib.min_col + ib.max_col) / 2, (ib.min_row + ib.max_row) / 2};
  const rfm::GroundPoint g =
      rfm::evaluate_inverse_rfm(*oise.direct, oise.model.norm, centre, oise.model.norm.height_off);
  const rfm::ImagePoint back = rfm::ground_to_image(oise.model, g);
  EXPECT_GT(std::fabs(back.col - centre.col), 10.0);
}

}  // namespace
