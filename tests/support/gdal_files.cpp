#include "riskplan_test/gdal_files.hpp"

#include <gdal_priv.h>
#include <gtest/gtest.h>
#include <ogr_spatialref.h>

namespace riskplan::test {

void write_tiff_with_gdal(const std::filesystem::path& path, const std::array<double, 6>& gt,
                          std::vector<double> values, int cols, int rows,
                          std::optional<double> nodata, const std::string& crs) {
  GDALAllRegister();
  GDALDriver* driver = GetGDALDriverManager()->GetDriverByName("GTiff");
  ASSERT_NE(driver, nullptr);
  GDALDataset* dataset = driver->Create(path.c_str(), cols, rows, 1, GDT_Float64, nullptr);
  ASSERT_NE(dataset, nullptr);
  std::array<double, 6> transform = gt;
  dataset->SetGeoTransform(transform.data());
  if (!crs.empty()) {
    OGRSpatialReference srs;
    ASSERT_EQ(srs.SetFromUserInput(crs.c_str()), OGRERR_NONE);
    dataset->SetSpatialRef(&srs);
  }
  GDALRasterBand* band = dataset->GetRasterBand(1);
  if (nodata)
    band->SetNoDataValue(*nodata);
  ASSERT_EQ(band->RasterIO(GF_Write, 0, 0, cols, rows, values.data(), cols, rows, GDT_Float64, 0, 0,
                           nullptr),
            CE_None);
  GDALClose(GDALDataset::ToHandle(dataset));
}

}  // namespace riskplan::test
