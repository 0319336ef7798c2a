#include "riskplan/core/raster_io.hpp"

#include <gdal_priv.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <functional>
#include <limits>
#include <string>
#include <vector>

#include "riskplan/core/random.hpp"
#include "riskplan_test/support.hpp"

namespace riskplan {
namespace {

using test::expect_file_error;

using test::make_geometry;
using test::TempDir;
using test::write_text;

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

// A GeoTIFF written directly with GDAL, for files riskplan itself would never write.
void write_tiff_with_gdal(const std::filesystem::path& path, const std::array<double, 6>& gt,
                          std::vector<double> values, int cols, int rows,
                          std::optional<double> nodata = std::nullopt) {
  GDALAllRegister();
  GDALDriver* driver = GetGDALDriverManager()->GetDriverByName("GTiff");
  ASSERT_NE(driver, nullptr);
  GDALDataset* dataset = driver->Create(path.c_str(), cols, rows, 1, GDT_Float64, nullptr);
  ASSERT_NE(dataset, nullptr);
  std::array<double, 6> transform = gt;
  dataset->SetGeoTransform(transform.data());
  GDALRasterBand* band = dataset->GetRasterBand(1);
  if (nodata)
    band->SetNoDataValue(*nodata);
  ASSERT_EQ(band->RasterIO(GF_Write, 0, 0, cols, rows, values.data(), cols, rows, GDT_Float64, 0, 0,
                           nullptr),
            CE_None);
  GDALClose(GDALDataset::ToHandle(dataset));
}

// Geometries whose corner and cell size are exact in binary, and ones that are not.
const GridGeometry kDyadic = make_geometry(7, 5, 12.5, 1500.0, -2000.0);
const GridGeometry kInexact = make_geometry(6, 4, 0.3, 0.1, -0.7);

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

}  // namespace
}  // namespace riskplan
