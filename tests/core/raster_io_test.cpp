#include "riskplan/core/raster_io.hpp"

#include <gdal_alg.h>
#include <gdal_priv.h>
#include <gdal_utils.h>
#include <gtest/gtest.h>
#include <ogr_spatialref.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <functional>
#include <iostream>
#include <limits>
#include <numeric>
#include <string>
#include <vector>

#include "riskplan/core/random.hpp"
#include "riskplan_test/gdal_files.hpp"
#include "riskplan_test/support.hpp"

namespace riskplan {
namespace {

using test::expect_file_error;

using test::make_geometry;
using test::TempDir;
using test::write_text;
using test::write_tiff_with_gdal;

// Values with full 17-digit mantissas, tiny and huge magnitudes, negative zero and integers.
Grid<double> awkward_grid(const GridGeometry& g, std::uint64_t seed) {
  Rng rng(seed);
  Grid<double> grid(g, 0.0);
  for (double& v : grid.values())
    v = rng.normal() * std::pow(10.0, rng.uniform(-30.0, 30.0));
  grid(0, 0) = 1.0 / 3.0;
  grid(0, 1) = -0.0;
  grid(g.rows - 1, g.cols - 1) = 12345.0;
  return grid;
}

void expect_bitwise_equal(const Grid<double>& actual, const Grid<double>& expected) {
  EXPECT_EQ(actual.geometry(), expected.geometry())
      << actual.geometry().describe() << " vs " << expected.geometry().describe();
  ASSERT_EQ(actual.size(), expected.size());
  for (std::size_t i = 0; i < actual.size(); ++i) {
    ASSERT_EQ(actual.values()[i], expected.values()[i]) << "cell " << i;
  }
}

// Geometries whose corner and cell size are exact in binary, and ones that are not.
const GridGeometry kDyadic = make_geometry(7, 5, 12.5, 1500.0, -2000.0);
const GridGeometry kInexact = make_geometry(6, 4, 0.3, 0.1, -0.7);

TEST(RasterIo, TheVerticalCrsOfACompoundCrsIsNamed) {
  EXPECT_EQ(vertical_crs_name("EPSG:4326+5773"), "EGM96 height");
  EXPECT_EQ(vertical_crs_name("EPSG:4326+3855"), "EGM2008 height");
  EXPECT_EQ(vertical_crs_name("EPSG:5773"), "EGM96 height");
  EXPECT_EQ(vertical_crs_name("EPSG:4326"), std::nullopt);
  EXPECT_EQ(vertical_crs_name("+proj=aeqd +lat_0=44 +lon_0=9 +datum=WGS84 +units=m"), std::nullopt);
  EXPECT_THROW(vertical_crs_name("not a crs"), InputError);
}

TEST(RasterIo, GeoTiffRoundTripIsBitwise) {
  TempDir dir;
  for (const GridGeometry& g : {kDyadic, kInexact}) {
    const Grid<double> grid = awkward_grid(g, 1);
    write_raster(dir / "grid.tif", grid);
    expect_bitwise_equal(read_raster(dir / "grid.tif"), grid);
  }
}

TEST(RasterIo, AscRoundTripIsBitwise) {
  TempDir dir;
  const Grid<double> grid = awkward_grid(kDyadic, 2);
  write_raster(dir / "grid.asc", grid);
  expect_bitwise_equal(read_raster(dir / "grid.asc"), grid);
}

TEST(RasterIo, AscRoundTripOfAnyGeometryKeepsValuesAndAllButTheLastBitOfNorth) {
  TempDir dir;
  const Grid<double> grid = awkward_grid(kInexact, 2);
  write_raster(dir / "grid.asc", grid);
  const Grid<double> read = read_raster(dir / "grid.asc");
  EXPECT_EQ(read.values(), grid.values());
  EXPECT_EQ(read.geometry().cell_m, grid.geometry().cell_m);
  EXPECT_EQ(read.geometry().west_m, grid.geometry().west_m);
  // The format stores the south edge; north = south + rows * cell is a sum of numbers near 1.8
  // whose ulp (2.2e-16) is coarser than 0.1's, so north can come back one such ulp off.
  EXPECT_NEAR(read.geometry().north_m, grid.geometry().north_m, 2.3e-16);
}

TEST(RasterIo, CsvRoundTripIsBitwiseWhenCellCentresAreExactInBinary) {
  TempDir dir;
  const Grid<double> grid = awkward_grid(kDyadic, 3);
  write_raster(dir / "grid.csv", grid);
  expect_bitwise_equal(read_raster(dir / "grid.csv"), grid);
}

TEST(RasterIo, CsvRoundTripKeepsValuesAndGeoreferenceOfAnyGeometry) {
  TempDir dir;
  const Grid<double> grid = awkward_grid(kInexact, 4);
  write_raster(dir / "grid.csv", grid);
  const Grid<double> read = read_raster(dir / "grid.csv");
  // The cell size and corner are re-derived from rounded centres, so they come back to within
  // a few ulps (1e-15 m here), far inside same_as's millionth of a cell; values are exact.
  EXPECT_TRUE(read.geometry().same_as(grid.geometry()));
  EXPECT_NEAR(read.geometry().cell_m, grid.geometry().cell_m, 1e-14);
  EXPECT_NEAR(read.geometry().north_m, grid.geometry().north_m, 1e-14);
  EXPECT_NEAR(read.geometry().west_m, grid.geometry().west_m, 1e-14);
  EXPECT_EQ(read.values(), grid.values());
}

TEST(RasterIo, WriteUsesShortestExactNumbers) {
  TempDir dir;
  const Grid<double> grid(make_geometry(1, 2, 10.0, 20.0, 0.0), std::vector<double>{0.1, 2.0});
  write_raster(dir / "grid.asc", grid);
  EXPECT_EQ(test::read_text(dir / "grid.asc"),
            "ncols 2\nnrows 1\nxllcorner 0\nyllcorner 10\ncellsize 10\n0.1 2\n");
}

TEST(RasterIo, AscReadsCentreCoordinatesCaseInsensitiveKeysAndNodataFill) {
  TempDir dir;
  write_text(dir / "grid.asc",
             "NCOLS 3\nNRows 2\nxllcenter 105\nYLLCENTER -45\ncellsize 10\n"
             "NODATA_value -9999\n1 2 3\n4 -9999 6\n");
  const Grid<double> grid = read_raster(dir / "grid.asc", {.nodata_fill = 0.5});
  EXPECT_EQ(grid.geometry(), make_geometry(2, 3, 10.0, -30.0, 100.0));
  EXPECT_EQ(grid.values(), (std::vector<double>{1, 2, 3, 4, 0.5, 6}));
}

TEST(RasterIo, AscValuesMayWrapOverLines) {
  TempDir dir;
  write_text(dir / "grid.asc",
             "ncols 3\nnrows 2\nxllcorner 0\nyllcorner 0\ncellsize 1\n1 2\n3 4\n5 6\n");
  EXPECT_EQ(read_raster(dir / "grid.asc").values(), (std::vector<double>{1, 2, 3, 4, 5, 6}));
}

TEST(RasterIo, AscNodataWithoutFillNamesFileAndLine) {
  TempDir dir;
  const auto path = dir / "grid.asc";
  write_text(path,
             "ncols 3\nnrows 2\nxllcorner 0\nyllcorner 0\ncellsize 1\nNODATA_value -9999\n"
             "1 2 3\n4 -9999 6\n");
  expect_file_error([&] { read_raster(path); }, {path.string(), "line 8", "row 1, col 1"});
}

TEST(RasterIo, AscNaNWithoutFillIsRefused) {
  TempDir dir;
  const auto path = dir / "grid.asc";
  write_text(path, "ncols 2\nnrows 1\nxllcorner 0\nyllcorner 0\ncellsize 1\n1 nan\n");
  expect_file_error([&] { read_raster(path); }, {path.string(), "line 6", "NODATA"});
  EXPECT_EQ(read_raster(path, {.nodata_fill = 0.0}).values(), (std::vector<double>{1, 0}));
}

TEST(RasterIo, TruncatedAscNamesFileAndLastLine) {
  TempDir dir;
  const auto path = dir / "grid.asc";
  write_text(path, "ncols 3\nnrows 3\nxllcorner 0\nyllcorner 0\ncellsize 1\n1 2 3\n4 5 6\n7\n");
  expect_file_error([&] { read_raster(path); }, {path.string() + ":8:", "7 of", "9 values"});
}

TEST(RasterIo, AscWithTooManyValuesOrBadTokensNamesTheLine) {
  TempDir dir;
  const auto path = dir / "grid.asc";
  write_text(path, "ncols 2\nnrows 1\nxllcorner 0\nyllcorner 0\ncellsize 1\n1 2\n3\n");
  expect_file_error([&] { read_raster(path); }, {path.string() + ":7:", "more than"});
  write_text(path, "ncols 2\nnrows 1\nxllcorner 0\nyllcorner 0\ncellsize 1\n1 2x\n");
  expect_file_error([&] { read_raster(path); }, {path.string() + ":6:", "'2x'"});
}

TEST(RasterIo, AscHeaderErrorsNameTheKeyAndLine) {
  TempDir dir;
  const auto path = dir / "grid.asc";
  write_text(path, "ncols 2\nnrows 1\nxllcorner 0\ncellsize 1\n1 2\n");
  expect_file_error([&] { read_raster(path); }, {path.string(), "yllcorner"});
  write_text(path, "ncols 2.5\nnrows 1\nxllcorner 0\nyllcorner 0\ncellsize 1\n1 2\n");
  expect_file_error([&] { read_raster(path); }, {path.string() + ":1:", "ncols"});
  write_text(path, "ncols 2\nnrows 1\nxllcorner 0\nyllcorner 0\ncellsize -1\n1 2\n");
  expect_file_error([&] { read_raster(path); }, {path.string() + ":5:", "cellsize"});
  write_text(path, "ncols 2\nnrows 1\nxllcorner 0\nyllcorner 0\ndx 1\ndy 2\n1 2\n");
  expect_file_error([&] { read_raster(path); }, {path.string() + ":5:", "non-square"});
  write_text(path, "ncols 2\nnrows 1\nxllcorner 0\nyllcorner 0\nncols 2\ncellsize 1\n1 2\n");
  expect_file_error([&] { read_raster(path); }, {path.string() + ":5:", "twice"});
}

TEST(RasterIo, CsvRowsMayComeInAnyOrder) {
  TempDir dir;
  write_text(dir / "grid.csv",
             "east_m,north_m,value\n15,5,4\n5,15,1\r\n25,5,6\n5,5,3\n25,15,5.5\n15,15,2\n");
  const Grid<double> grid = read_raster(dir / "grid.csv");
  EXPECT_EQ(grid.geometry(), make_geometry(2, 3, 10.0, 20.0, 0.0));
  EXPECT_EQ(grid.values(), (std::vector<double>{1, 2, 5.5, 3, 4, 6}));
}

TEST(RasterIo, CsvWithAMissingCellNamesFileAndCell) {
  TempDir dir;
  const auto path = dir / "grid.csv";
  write_text(path, "east_m,north_m,value\n5,15,1\n15,15,2\n5,5,3\n");
  expect_file_error([&] { read_raster(path); },
                    {path.string(), "east_m 15, north_m 5", "row 1, col 1"});
}

TEST(RasterIo, CsvWithARepeatedCellNamesBothLines) {
  TempDir dir;
  const auto path = dir / "grid.csv";
  write_text(path, "east_m,north_m,value\n5,15,1\n15,15,2\n5,5,3\n15,5,4\n15,15,9\n");
  expect_file_error([&] { read_raster(path); }, {path.string() + ":6:", "repeats line 3"});
}

TEST(RasterIo, CsvErrorsNameFileAndLine) {
  TempDir dir;
  const auto path = dir / "grid.csv";
  write_text(path, "x,y,z\n5,15,1\n");
  expect_file_error([&] { read_raster(path); }, {path.string() + ":1:", "header"});
  write_text(path, "east_m,north_m,value\n5,15,1\n15,15,abc\n");
  expect_file_error([&] { read_raster(path); }, {path.string() + ":3:", "'abc'"});
  write_text(path, "east_m,north_m,value\n5,15,1\n15,15\n");
  expect_file_error([&] { read_raster(path); }, {path.string() + ":3:", "3 fields"});
  write_text(path, "east_m,north_m,value\n5,15,1\n15,15,nan\n");
  expect_file_error([&] { read_raster(path); }, {path.string(), "line 3", "NODATA"});
  write_text(path, "east_m,north_m,value\n0,0,1\n10,0,1\n25,0,1\n30,0,1\n");
  expect_file_error([&] { read_raster(path); }, {path.string() + ":4:", "regular spacing"});
  write_text(path, "east_m,north_m,value\n0,0,1\n10,0,1\n0,20,1\n10,20,1\n");
  expect_file_error([&] { read_raster(path); }, {path.string(), "not square"});
}

TEST(RasterIo, MissingFilesAreRefusedNamingTheFile) {
  TempDir dir;
  for (const char* name : {"absent.tif", "absent.asc", "absent.csv"}) {
    const auto path = dir / name;
    expect_file_error([&] { read_raster(path); }, {path.string(), "not found"});
  }
}

TEST(RasterIo, UnknownExtensionIsRefused) {
  TempDir dir;
  const Grid<double> grid(make_geometry(1, 1, 1.0), 0.0);
  expect_file_error([&] { write_raster(dir / "grid.png", grid); }, {"grid.png", ".png"});
  write_text(dir / "grid.txt", "1\n");
  expect_file_error([&] { read_raster(dir / "grid.txt"); }, {"grid.txt", ".txt"});
}

TEST(RasterIo, CorruptGeoTiffIsRefusedNamingTheFile) {
  TempDir dir;
  const auto path = dir / "broken.tif";
  write_text(path, "this is not a TIFF");
  expect_file_error([&] { read_raster(path); }, {path.string()});
}

TEST(RasterIo, RotatedGeoTiffIsRefused) {
  TempDir dir;
  const auto path = dir / "rotated.tif";
  write_tiff_with_gdal(path, {0.0, 10.0, 0.5, 100.0, 0.5, -10.0}, std::vector<double>(4, 1.0), 2,
                       2);
  expect_file_error([&] { read_raster(path); }, {path.string(), "rotated"});
}

TEST(RasterIo, NonSquareOrSouthUpGeoTiffIsRefused) {
  TempDir dir;
  const auto path = dir / "cells.tif";
  write_tiff_with_gdal(path, {0.0, 10.0, 0.0, 100.0, 0.0, -20.0}, std::vector<double>(4, 1.0), 2,
                       2);
  expect_file_error([&] { read_raster(path); }, {path.string(), "non-square"});
  write_tiff_with_gdal(path, {0.0, 10.0, 0.0, 100.0, 0.0, 10.0}, std::vector<double>(4, 1.0), 2, 2);
  expect_file_error([&] { read_raster(path); }, {path.string(), "north-up"});
}

TEST(RasterIo, GeoTiffNaNWithoutFillIsRefusedAndWithFillReplaced) {
  TempDir dir;
  const auto path = dir / "holes.tif";
  write_tiff_with_gdal(path, {0.0, 10.0, 0.0, 100.0, 0.0, -10.0}, {1.0, std::nan(""), 3.0, 4.0}, 2,
                       2);
  expect_file_error([&] { read_raster(path); }, {path.string(), "row 0, col 1"});
  EXPECT_EQ(read_raster(path, {.nodata_fill = 0.0}).values(), (std::vector<double>{1, 0, 3, 4}));
}

TEST(RasterIo, GeoTiffNodataValueIsMissingData) {
  TempDir dir;
  const auto path = dir / "nodata.tif";
  write_tiff_with_gdal(path, {0.0, 10.0, 0.0, 100.0, 0.0, -10.0}, {1.0, 2.0, -9999.0, 4.0}, 2, 2,
                       -9999.0);
  expect_file_error([&] { read_raster(path); }, {path.string(), "row 1, col 0"});
  EXPECT_EQ(read_raster(path, {.nodata_fill = 7.0}).values(), (std::vector<double>{1, 2, 7, 4}));
}

TEST(RasterIo, WriteRefusesNonFiniteValuesAndBadPaths) {
  TempDir dir;
  Grid<double> grid(make_geometry(2, 2, 1.0), 0.0);
  grid(1, 0) = std::nan("");
  for (const char* name : {"grid.tif", "grid.asc", "grid.csv"}) {
    expect_file_error([&] { write_raster(dir / name, grid); }, {name, "row 1, col 0"});
  }
  const Grid<double> good(make_geometry(2, 2, 1.0), 0.0);
  for (const char* name : {"no/such/folder/grid.tif", "no/such/folder/grid.asc"}) {
    expect_file_error([&] { write_raster(dir / name, good); }, {name});
  }
  expect_file_error([&] { write_raster(dir / "empty.asc", Grid<double>()); }, {"empty.asc"});
}

TEST(RasterIo, NodataFillMustBeFinite) {
  TempDir dir;
  write_raster(dir / "grid.asc", Grid<double>(make_geometry(1, 1, 1.0), 0.0));
  EXPECT_THROW(read_raster(dir / "grid.asc", {.nodata_fill = std::nan("")}), InputError);
}

TEST(RasterIo, HeaderSizesAreCheckedAgainstTheMemoryBudgetBeforeAllocating) {
  TempDir dir;
  const auto path = dir / "huge.asc";
  // 1e5 x 1e5 cells of 8 bytes = 80 GB, far above a 1 GB budget; no values follow the header, so
  // only the budget check can refuse it before the truncation check would.
  write_text(path, "ncols 100000\nnrows 100000\nxllcorner 0\nyllcorner 0\ncellsize 1\n");
  try {
    read_raster(path, {}, MemoryBudget::from_gb(1.0));
    ADD_FAILURE() << "no ResourceError";
  } catch (const ResourceError& e) {
    EXPECT_NE(std::string(e.what()).find(path.string()), std::string::npos) << e.what();
  }
  write_tiff_with_gdal(dir / "small.tif", {0.0, 10.0, 0.0, 100.0, 0.0, -10.0}, {1, 2, 3, 4}, 2, 2);
  // 4 cells of 8 bytes = 32 bytes, above a 16-byte budget.
  EXPECT_THROW(read_raster(dir / "small.tif", {}, MemoryBudget{16}), ResourceError);
  EXPECT_EQ(read_raster(dir / "small.tif", {}, MemoryBudget{32}).size(), 4u);
}

TEST(RasterIo, AGeoTiffWhoseBlocksHoldManyInterleavedBandsIsRefusedBeforeDecoding) {
  // GDAL decodes a pixel-interleaved block with all its bands at once: 300 Float32 bands in
  // 256 x 256 tiles are 78.6 MB per block for a 4 x 4 raster (found by fuzzing: 24577 bands asked
  // GDAL for 6.4 GB). The same bands stored band by band decode 262 kB at a time.
  TempDir dir;
  GDALAllRegister();
  GDALDriver* driver = GetGDALDriverManager()->GetDriverByName("GTiff");
  ASSERT_NE(driver, nullptr);
  for (const char* interleave : {"PIXEL", "BAND"}) {
    const auto path = dir / (std::string(interleave) + ".tif");
    const std::string option = std::string("INTERLEAVE=") + interleave;
    const char* options[] = {"TILED=YES", "BLOCKXSIZE=256", "BLOCKYSIZE=256", option.c_str(),
                             nullptr};
    GDALDataset* dataset =
        driver->Create(path.c_str(), 4, 4, 300, GDT_Float32, const_cast<char**>(options));
    ASSERT_NE(dataset, nullptr);
    std::array<double, 6> transform{0.0, 10.0, 0.0, 40.0, 0.0, -10.0};
    dataset->SetGeoTransform(transform.data());
    GDALClose(GDALDataset::ToHandle(dataset));
  }
  const MemoryBudget budget = MemoryBudget::from_gb(0.01);
  try {
    read_raster(dir / "PIXEL.tif", {.nodata_fill = 0.0}, budget);
    ADD_FAILURE() << "no ResourceError";
  } catch (const ResourceError& e) {
    EXPECT_NE(std::string(e.what()).find("300 interleaved bands"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("PIXEL.tif"), std::string::npos) << e.what();
  }
  EXPECT_EQ(read_raster(dir / "BAND.tif", {.nodata_fill = 0.0}, budget).size(), 16u);
}

// ---- risk-map GeoTIFFs

struct DatasetCloser {
  void operator()(GDALDataset* d) const { GDALClose(GDALDataset::ToHandle(d)); }
};
using Dataset = std::unique_ptr<GDALDataset, DatasetCloser>;

Dataset open_tiff(const std::filesystem::path& path) {
  GDALAllRegister();
  return Dataset(GDALDataset::Open(path.c_str(), GDAL_OF_RASTER | GDAL_OF_READONLY));
}

const GeoFrame kFarFrame(GeoPoint{55.5, 9.5, 30.0});

// A 100 x 80 map of 10 m cells, 100 km north and 30 km east of the reference, with -1 cells.
Grid<double> map_grid() {
  Grid<double> grid(make_geometry(80, 100, 10.0, 100000.0, 30000.0), 0.0);
  for (std::size_t i = 0; i < grid.size(); ++i)
    grid.values()[i] = 1e-7 * static_cast<double>(i % 97 + 1) / 3.0;
  grid(3, 4) = -1.0;
  grid(79, 99) = -1.0;
  return grid;
}

TEST(RasterIo, MapGeoTiffIsACloudOptimizedFloat32GeoTiffWithTheFrameCrsAndNodata) {
  TempDir dir;
  const auto path = dir / "final.tif";
  const Grid<double> grid = map_grid();
  write_map_geotiff(path, grid, {kFarFrame.crs_wkt(), -1.0});
  // Only the map is left: the temporary file was renamed onto it.
  EXPECT_EQ(std::distance(std::filesystem::directory_iterator(dir.path()), {}), 1);
  const Dataset d = open_tiff(path);
  ASSERT_TRUE(d);
  OGRSpatialReference frame_srs;
  frame_srs.importFromWkt(kFarFrame.crs_wkt().c_str());
  ASSERT_NE(d->GetSpatialRef(), nullptr);
  EXPECT_TRUE(d->GetSpatialRef()->IsSame(&frame_srs));
  GDALRasterBand* band = d->GetRasterBand(1);
  int has_nodata = 0;
  EXPECT_EQ(band->GetNoDataValue(&has_nodata), -1.0);
  EXPECT_TRUE(has_nodata);
  EXPECT_EQ(band->GetRasterDataType(), GDT_Float32);
  EXPECT_STREQ(d->GetMetadataItem("COMPRESSION", "IMAGE_STRUCTURE"), "DEFLATE");
  EXPECT_STREQ(d->GetMetadataItem("LAYOUT", "IMAGE_STRUCTURE"), "COG");
  int block_x = 0, block_y = 0;
  band->GetBlockSize(&block_x, &block_y);
  EXPECT_LT(block_x, 100);  // tiled, not strips of the full width
  EXPECT_EQ(block_x, block_y);
  EXPECT_GE(band->GetOverviewCount(), 1);
  std::array<double, 6> gt{};
  ASSERT_EQ(d->GetGeoTransform(gt.data()), CE_None);
  EXPECT_EQ(gt, (std::array<double, 6>{30000.0, 10.0, 0.0, 100000.0, 0.0, -10.0}));
  std::vector<float> values(grid.size());
  ASSERT_EQ(
      band->RasterIO(GF_Read, 0, 0, 100, 80, values.data(), 100, 80, GDT_Float32, 0, 0, nullptr),
      CE_None);
  for (std::size_t i = 0; i < values.size(); ++i)
    ASSERT_EQ(values[i], static_cast<float>(grid.values()[i])) << "cell " << i;
}

TEST(RasterIo, MapGeoTiffRefusesValuesBeyondFloat32AndABadCrs) {
  TempDir dir;
  Grid<double> grid(make_geometry(2, 2, 1.0), 0.0);
  expect_file_error(
      [&] {
        write_map_geotiff(dir / "m.tif", grid, {"not a crs", -1.0});
      },
      {"m.tif", "not a crs"});
  grid(1, 1) = 1e300;
  expect_file_error(
      [&] {
        write_map_geotiff(dir / "m.tif", grid, {kFarFrame.crs_wkt(), -1.0});
      },
      {"m.tif", "row 1, col 1", "Float32"});
  EXPECT_FALSE(std::filesystem::exists(dir / "m.tif"));
}

// East/north distance [m] between a WGS84 position and a point of the frame.
double offset_m(const GeoFrame& frame, double lon, double lat, const Vec2& ne) {
  const Vec3 ned = frame.to_ned({lat, lon, frame.reference().alt_m});
  return std::hypot(ned.x() - ne.x(), ned.y() - ne.y());
}

TEST(RasterIo, MapGeoTiffWarpedToWgs84LinesUpWithTheFrameToOneMetre) {
  TempDir dir;
  const auto path = dir / "final.tif";
  Grid<double> grid(map_grid().geometry(), 0.0);
  const CellIndex hot{20, 70};
  grid(hot.row, hot.col) = 1.0;
  write_map_geotiff(path, grid, {kFarFrame.crs_wkt(), -1.0});
  const Dataset source = open_tiff(path);
  ASSERT_TRUE(source);
  // GDAL's own pixel -> WGS84 transformation of the file (what gdalwarp uses) against the
  // frame's GeographicLib projection of the cell centres.
  CPLStringList options;
  options.SetNameValue("DST_SRS", "EPSG:4326");
  void* transformer = GDALCreateGenImgProjTransformer2(GDALDataset::ToHandle(source.get()), nullptr,
                                                       options.List());
  ASSERT_NE(transformer, nullptr);
  double worst_m = 0.0;
  for (std::size_t r = 0; r < grid.rows(); r += 13) {
    for (std::size_t c = 0; c < grid.cols(); c += 11) {
      double x = static_cast<double>(c) + 0.5, y = static_cast<double>(r) + 0.5, z = 0.0;
      int ok = 0;
      ASSERT_TRUE(GDALGenImgProjTransform(transformer, FALSE, 1, &x, &y, &z, &ok) && ok);
      const double lon = x, lat = y;
      worst_m =
          std::max(worst_m, offset_m(kFarFrame, lon, lat, grid.geometry().cell_center({r, c})));
    }
  }
  GDALDestroyGenImgProjTransformer(transformer);
  std::cout << "GDAL vs frame, cell centres 100 km out: worst " << worst_m << " m\n";
  EXPECT_LT(worst_m, 1.0);  // the 1 m
  // An actual warp to EPSG:4326 at ~0.5 m pixels: the hot cell's pixels centre on its centre.
  const std::vector<std::string> args = {"-t_srs", "EPSG:4326", "-r",  "near", "-tr",
                                         "8e-6",   "8e-6",      "-of", "MEM",  "-te",
                                         "",       "",          "",    ""};
  const Vec2 centre = grid.geometry().cell_center(hot);
  const GeoPoint geo = kFarFrame.to_geo({centre.x(), centre.y(), 0.0});
  std::vector<std::string> a = args;
  a[10] = std::to_string(geo.lon_deg - 2e-3);
  a[11] = std::to_string(geo.lat_deg - 2e-3);
  a[12] = std::to_string(geo.lon_deg + 2e-3);
  a[13] = std::to_string(geo.lat_deg + 2e-3);
  std::vector<char*> argv;
  for (std::string& s : a)
    argv.push_back(s.data());
  argv.push_back(nullptr);
  GDALWarpAppOptions* warp_options = GDALWarpAppOptionsNew(argv.data(), nullptr);
  ASSERT_NE(warp_options, nullptr);
  GDALDatasetH handles[1] = {GDALDataset::ToHandle(source.get())};
  int usage_error = 0;
  const Dataset warped(
      GDALDataset::FromHandle(GDALWarp("", nullptr, 1, handles, warp_options, &usage_error)));
  GDALWarpAppOptionsFree(warp_options);
  ASSERT_TRUE(warped);
  std::array<double, 6> gt{};
  warped->GetGeoTransform(gt.data());
  const int nx = warped->GetRasterXSize(), ny = warped->GetRasterYSize();
  std::vector<double> v(static_cast<std::size_t>(nx) * ny);
  ASSERT_EQ(warped->GetRasterBand(1)->RasterIO(GF_Read, 0, 0, nx, ny, v.data(), nx, ny, GDT_Float64,
                                               0, 0, nullptr),
            CE_None);
  double sum_lon = 0.0, sum_lat = 0.0, count = 0.0;
  for (int j = 0; j < ny; ++j) {
    for (int i = 0; i < nx; ++i) {
      if (v[static_cast<std::size_t>(j) * nx + i] == 1.0) {
        sum_lon += gt[0] + (i + 0.5) * gt[1];
        sum_lat += gt[3] + (j + 0.5) * gt[5];
        count += 1.0;
      }
    }
  }
  ASSERT_GT(count, 100.0);  // a 10 m cell holds ~ 20 x 12 pixels of 8e-6 deg
  const double hot_offset_m = offset_m(kFarFrame, sum_lon / count, sum_lat / count, centre);
  std::cout << "gdalwarp to EPSG:4326: hot cell centred " << hot_offset_m << " m off\n";
  EXPECT_LT(hot_offset_m, 1.0);  // the 1 m
}

// ---- rasters in other CRSs

// People per cell on a 40 x 30 EPSG:4326 grid of 0.002 deg around lat 55.5, lon 9.5 (the
// kFarFrame reference), rising from west to east and north to south.
struct Wgs84Source {
  std::array<double, 6> gt{9.46, 0.002, 0.0, 55.53, 0.0, -0.002};
  int cols = 40, rows = 30;
  std::vector<double> people;
  Wgs84Source() {
    for (int r = 0; r < rows; ++r)
      for (int c = 0; c < cols; ++c)
        people.push_back(1.0 + c + 2.0 * r);
  }
  double total() const { return std::accumulate(people.begin(), people.end(), 0.0); }
};

ReprojectOptions options_for(RasterQuantity quantity, double scale = 1.0,
                             std::optional<double> fill = std::nullopt) {
  ReprojectOptions options;
  options.quantity = quantity;
  options.density_scale = scale;
  options.nodata_fill = fill;
  return options;
}

// Independent of GDAL: each source cell split into 25 x 25 equal parts placed with the frame's
// GeographicLib projection; the people of the parts whose centres fall on the grid.
double people_on_grid_by_subsampling(const Wgs84Source& s, const GridGeometry& g) {
  constexpr int kSplit = 25;
  double on_grid = 0.0;
  for (int r = 0; r < s.rows; ++r) {
    for (int c = 0; c < s.cols; ++c) {
      for (int i = 0; i < kSplit; ++i) {
        for (int j = 0; j < kSplit; ++j) {
          const double lon = s.gt[0] + (c + (i + 0.5) / kSplit) * s.gt[1];
          const double lat = s.gt[3] + (r + (j + 0.5) / kSplit) * s.gt[5];
          const Vec3 ned = kFarFrame.to_ned({lat, lon, 30.0});
          if (g.contains(ned.head<2>()))
            on_grid += s.people[static_cast<std::size_t>(r * s.cols + c)] / (kSplit * kSplit);
        }
      }
    }
  }
  return on_grid;
}

TEST(RasterIo, Wgs84PeoplePerCellAreConservedOntoTheMissionGrid) {
  TempDir dir;
  const auto path = dir / "people.tif";
  const Wgs84Source s;
  write_tiff_with_gdal(path, s.gt, s.people, s.cols, s.rows, std::nullopt, "EPSG:4326");
  ASSERT_TRUE(raster_crs_wkt(path).has_value());
  // A grid inside the footprint: part of the people fall outside it.
  const GridGeometry inside = footprint_grid(path, kFarFrame, 100.0);
  const ReprojectedRaster r =
      read_raster_onto(path, kFarFrame, inside, options_for(RasterQuantity::people_per_cell));
  const double expected = people_on_grid_by_subsampling(s, inside);
  const double in_map = std::accumulate(r.grid.values().begin(), r.grid.values().end(), 0.0);
  std::cout << "people: source " << s.total() << ", on the inner grid " << in_map
            << " (sub-sampled " << expected << "), outside " << r.people_outside_map << "\n";
  EXPECT_DOUBLE_EQ(r.source_people, s.total());
  EXPECT_NEAR(in_map, expected, 0.005 * expected);  // the 0.5 % for the overlap
  EXPECT_NEAR(r.people_outside_map, s.total() - expected, 0.005 * expected);
  EXPECT_GT(r.people_outside_map, 0.0);
  // A grid that holds the whole source (cells beyond it filled with 0): every person lands.
  GridGeometry outer = inside;
  outer.west_m -= 1000.0;
  outer.north_m += 1000.0;
  outer.cols += 20;
  outer.rows += 20;
  EXPECT_THROW(
      read_raster_onto(path, kFarFrame, outer, options_for(RasterQuantity::people_per_cell)),
      FileError);
  const ReprojectedRaster whole = read_raster_onto(
      path, kFarFrame, outer, options_for(RasterQuantity::people_per_cell, 1.0, 0.0));
  const double all = std::accumulate(whole.grid.values().begin(), whole.grid.values().end(), 0.0);
  std::cout << "people on a grid holding the source: " << all << " of " << s.total() << "\n";
  EXPECT_NEAR(all, s.total(), 0.005 * s.total());  // the 0.5 %
}

TEST(RasterIo, Wgs84DensityIsConvertedWithTheTrueCellAreas) {
  TempDir dir;
  const auto path = dir / "density.tif";
  const Wgs84Source s;
  // A uniform 25 people per hectare: every mission cell must hold 25e-4 people/m^2 * its area,
  // although a source cell of 0.002 x 0.002 deg is 126 x 222 m, not square metres of anything.
  write_tiff_with_gdal(path, s.gt, std::vector<double>(s.people.size(), 25.0), s.cols, s.rows,
                       std::nullopt, "EPSG:4326");
  const GridGeometry g = footprint_grid(path, kFarFrame, 100.0);
  const ReprojectedRaster r =
      read_raster_onto(path, kFarFrame, g, options_for(RasterQuantity::people_density, 1e-4));
  const double total = std::accumulate(r.grid.values().begin(), r.grid.values().end(), 0.0);
  const double expected = 25e-4 * g.cell_area_m2() * static_cast<double>(g.size());
  EXPECT_NEAR(total, expected, 0.005 * expected);  // the 0.5 %
  // Per cell too: each 100 m cell holds 25 people.
  double worst = 0.0;
  for (const double v : r.grid.values())
    worst = std::max(worst, std::abs(v / (25e-4 * g.cell_area_m2()) - 1.0));
  std::cout << "density: total " << total << " of " << expected << ", worst cell off by " << worst
            << "\n";
  // GDAL's sum weighs source cells by their overlap with each mission cell's box in source
  // pixels; over 5 km the grids turn by 0.04 deg (meridian convergence), so boxes and cells agree
  // to ~1e-7 (measured 6.7e-8).
  EXPECT_LT(worst, 1e-5);
  // The source's people: 25 per hectare times the true area of the lat/lon rectangle on the
  // WGS84 ellipsoid, from the closed form b^2 dlon / 2 [q(lat)] (authalic q function).
  const double a_m = 6378137.0, f = 1.0 / 298.257223563, e2 = f * (2.0 - f), e = std::sqrt(e2);
  const double b2 = a_m * a_m * (1.0 - e2);
  const auto q = [&](double lat_deg) {
    const double x = std::sin(lat_deg * M_PI / 180.0);
    return x / (1.0 - e2 * x * x) + std::log((1.0 + e * x) / (1.0 - e * x)) / (2.0 * e);
  };
  const double area = b2 * (0.08 * M_PI / 180.0) / 2.0 * (q(55.53) - q(55.47));
  EXPECT_NEAR(r.source_people, 25e-4 * area, 1e-9 * r.source_people);  // rounding only
}

TEST(RasterIo, ProjectedDensityIsConvertedWithTheTrueCellAreas) {
  TempDir dir;
  const auto path = dir / "utm.tif";
  // 100 x 100 cells of 100 m in UTM 32N on its central meridian (easting 495-505 km, northing
  // 50-60 km, latitude 0.45-0.54 deg), a uniform 25 people per hectare.
  write_tiff_with_gdal(path, {495000.0, 100.0, 0.0, 60000.0, 0.0, -100.0},
                       std::vector<double>(10000, 25.0), 100, 100, std::nullopt, "EPSG:32632");
  const GeoFrame frame(GeoPoint{0.5, 9.0, 0.0});
  const GridGeometry g = footprint_grid(path, frame, 50.0);
  const ReprojectedRaster r =
      read_raster_onto(path, frame, g, options_for(RasterQuantity::people_density, 1e-4));
  // UTM shrinks lengths by k0 = 0.9996 on the central meridian, and by under 1e-7 more within
  // 5 km of it (k = k0 (1 + x^2 / 2R^2)): a 100 m cell is (100 / 0.9996)^2 m^2 on the ground.
  const double expected = 25e-4 * 10000.0 * std::pow(100.0 / 0.9996, 2.0);
  EXPECT_NEAR(r.source_people, expected, 1e-6 * expected);  // 1e-7 scale variation, rounding
  const double in_map = std::accumulate(r.grid.values().begin(), r.grid.values().end(), 0.0);
  // The mission cells are metres of the azimuthal equidistant frame (scale 1 within 1e-6 here).
  const double density_area = 25e-4 * g.cell_area_m2() * static_cast<double>(g.size());
  EXPECT_NEAR(in_map, density_area, 0.005 * density_area);  // the 0.5 %
  EXPECT_NEAR(in_map + r.people_outside_map, r.source_people, 1e-9 * r.source_people);
}

TEST(RasterIo, ARasterWithoutCrsIsRefusedForReprojectionNamingTheFile) {
  TempDir dir;
  const auto path = dir / "nocrs.tif";
  write_tiff_with_gdal(path, {0.0, 10.0, 0.0, 100.0, 0.0, -10.0}, {1, 2, 3, 4}, 2, 2);
  EXPECT_FALSE(raster_crs_wkt(path).has_value());
  expect_file_error(
      [&] { read_raster_onto(path, kFarFrame, make_geometry(1, 1, 10.0, 100.0), {}); },
      {path.string(), "declares no CRS"});
  write_text(dir / "grid.csv", "east_m,north_m,value\n0,0,1\n1,0,1\n");
  EXPECT_FALSE(raster_crs_wkt(dir / "grid.csv").has_value());
}

// ---------------------------------------------------------------- windows and tiles

TEST(RasterIoWindow, WindowedReadEqualsTheSliceOfAWholeRead) {
  TempDir dir;
  const GridGeometry g = make_geometry(37, 23, 12.5, 1500.0, -2000.0);
  const Grid<double> grid = awkward_grid(g, 5);
  write_raster(dir / "grid.tif", grid);
  EXPECT_EQ(read_raster_geometry(dir / "grid.tif"), g);
  const Grid<double> whole = read_raster(dir / "grid.tif");
  for (const RasterWindow w : {RasterWindow{0, 0, 37, 23}, RasterWindow{5, 7, 11, 3},
                               RasterWindow{36, 22, 1, 1}, RasterWindow{10, 0, 27, 23}}) {
    const Grid<double> part = read_raster_window(dir / "grid.tif", w);
    ASSERT_EQ(part.rows(), w.rows);
    ASSERT_EQ(part.cols(), w.cols);
    EXPECT_EQ(part.geometry().cell_m, g.cell_m);
    // The window's corner is the whole raster's cell corner (bitwise: the same arithmetic).
    const Vec2 centre = part.geometry().cell_center({0, 0});
    const Vec2 expected = g.cell_center({w.row, w.col});
    EXPECT_NEAR(centre.x(), expected.x(), 1e-9);
    EXPECT_NEAR(centre.y(), expected.y(), 1e-9);
    for (std::size_t r = 0; r < w.rows; ++r) {
      for (std::size_t c = 0; c < w.cols; ++c)
        ASSERT_EQ(part(r, c), whole(w.row + r, w.col + c)) << r << ", " << c;
    }
  }
}

TEST(RasterIoWindow, WindowsOutsideTheRasterAndNodataAreErrorsNamingTheCell) {
  TempDir dir;
  write_tiff_with_gdal(dir / "n.tif", {0.0, 10.0, 0.0, 100.0, 0.0, -10.0},
                       {1.0, 2.0, -9.0, 4.0, 5.0, 6.0}, 3, 2, -9.0);
  expect_file_error([&] { read_raster_window(dir / "n.tif", {1, 0, 2, 3}); }, {"outside"});
  expect_file_error([&] { read_raster_window(dir / "n.tif", {0, 0, 0, 3}); }, {"empty"});
  expect_file_error([&] { read_raster_window(dir / "n.tif", {0, 1, 1, 2}); }, {"row 0, col 2"});
  const Grid<double> filled = read_raster_window(dir / "n.tif", {0, 1, 2, 2}, {0.0});
  EXPECT_EQ(filled(0, 1), 0.0);
  EXPECT_EQ(filled(1, 1), 6.0);
  write_text(dir / "g.asc", "ncols 1\nnrows 1\nxllcorner 0\nyllcorner 0\ncellsize 1\n5\n");
  expect_file_error([&] { read_raster_window(dir / "g.asc", {0, 0, 1, 1}); }, {"GeoTIFF"});
}

TEST(RasterIoWindow, TileWriterWritesTheSameCogAsAWholeWrite) {
  TempDir dir;
  const GridGeometry g = make_geometry(70, 45, 10.0, 5000.0, -3000.0);
  Grid<double> grid(g, 0.0);
  Rng rng(9);
  for (double& v : grid.values())
    v = rng.uniform() < 0.1 ? -1.0 : rng.uniform(0.0, 1e-5);
  write_map_geotiff(dir / "whole.tif", grid, {kFarFrame.crs_wkt(), -1.0});
  {
    MapGeoTiffTileWriter writer(dir / "tiled.tif", g, {kFarFrame.crs_wkt(), -1.0});
    // Tiles of 16 x 13 cells (not dividing the map), written in an arbitrary order.
    for (std::size_t r0 = 0; r0 < g.rows; r0 += 16) {
      for (std::size_t c0 = 0; c0 < g.cols; c0 += 13) {
        const std::size_t rows = std::min<std::size_t>(16, g.rows - r0);
        const std::size_t cols = std::min<std::size_t>(13, g.cols - c0);
        writer.write(slice(grid, {r0, c0, rows, cols}));
      }
    }
    // A tile off the map is refused.
    GridGeometry off = g;
    off.rows = 2;
    off.north_m = g.north_m - 69.0 * g.cell_m;
    expect_file_error([&] { writer.write(Grid<double>(off, 0.0)); }, {"outside"});
    writer.finish();
  }
  EXPECT_FALSE(std::filesystem::exists(dir / ".tiled.tif.tiles.tif"));
  const Grid<double> a = read_raster(dir / "whole.tif", {-1.0});
  const Grid<double> b = read_raster(dir / "tiled.tif", {-1.0});
  ASSERT_EQ(a.geometry(), b.geometry());
  for (std::size_t i = 0; i < a.size(); ++i)
    ASSERT_EQ(a.values()[i], b.values()[i]) << "cell " << i;
  EXPECT_TRUE(same_crs(*raster_crs_wkt(dir / "tiled.tif"), *raster_crs_wkt(dir / "whole.tif")));
}

}  // namespace
}  // namespace riskplan
