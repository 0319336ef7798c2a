#include "riskplan/core/geoid.hpp"

#include <gdal_priv.h>
#include <cmath>
#include <memory>

#include "riskplan/core/error.hpp"
#include "riskplan/core/format.hpp"

namespace riskplan {
namespace {

struct DatasetCloser {
  void operator()(GDALDataset* d) const { GDALClose(d); }
};

[[noreturn]] void refuse(const std::filesystem::path& file, const std::string& what) {
  throw FileError(file.string() + ": " + what + " (expected a global EGM96 geoid grid such as " +
                  kDefaultGeoidFile + " from Debian's proj-data package)");
}

}  // namespace

Geoid Geoid::load(const std::filesystem::path& file) {
  GDALAllRegister();
  std::unique_ptr<GDALDataset, DatasetCloser> ds(
      GDALDataset::FromHandle(GDALOpen(file.c_str(), GA_ReadOnly)));
  if (!ds)
    refuse(file, "GDAL cannot open the geoid grid");
  double gt[6] = {};
  if (ds->GetRasterCount() != 1 || ds->GetGeoTransform(gt) != CE_None || gt[2] != 0.0 ||
      gt[4] != 0.0 || gt[1] <= 0.0 || std::abs(gt[1] + gt[5]) > 1e-12)
    refuse(file, "not a north-up single-band grid with square cells");
  Geoid g;
  g.file_ = file;
  g.cols_ = static_cast<std::size_t>(ds->GetRasterXSize());
  g.rows_ = static_cast<std::size_t>(ds->GetRasterYSize());
  g.step_deg_ = gt[1];
  // GDAL's geotransform gives cell corners; the grid's values sit at the cell centres (nodes).
  g.lon0_deg_ = gt[0] + 0.5 * g.step_deg_;
  g.lat0_deg_ = gt[3] - 0.5 * g.step_deg_;
  const double lat_last = g.lat0_deg_ - g.step_deg_ * static_cast<double>(g.rows_ - 1);
  if (std::abs(g.step_deg_ * static_cast<double>(g.cols_) - 360.0) > 1e-9 ||
      g.lat0_deg_ < 90.0 - 1e-9 || lat_last > -90.0 + 1e-9)
    refuse(file, "does not cover the whole globe in degrees");
  g.values_.resize(g.rows_ * g.cols_);
  GDALRasterBand* band = ds->GetRasterBand(1);
  if (band->RasterIO(GF_Read, 0, 0, static_cast<int>(g.cols_), static_cast<int>(g.rows_),
                     g.values_.data(), static_cast<int>(g.cols_), static_cast<int>(g.rows_),
                     GDT_Float32, 0, 0) != CE_None)
    refuse(file, "cannot read the grid values");
  int has_nodata = 0;
  const double nodata = band->GetNoDataValue(&has_nodata);
  for (float v : g.values_) {
    if (!std::isfinite(v) || (has_nodata && static_cast<double>(v) == nodata))
      refuse(file, "the grid holds NoData or non-finite undulations");
  }
  return g;
}

double Geoid::undulation_m(double lat_deg, double lon_deg) const {
  require_finite(lat_deg, "geoid latitude");
  require_finite(lon_deg, "geoid longitude");
  if (lat_deg < -90.0 || lat_deg > 90.0)
    throw InputError("geoid latitude must be in [-90, 90], got " + format_exact(lat_deg));
  const double y = (lat0_deg_ - lat_deg) / step_deg_;
  const double x_raw = std::fmod(lon_deg - lon0_deg_, 360.0);
  const double x = (x_raw < 0.0 ? x_raw + 360.0 : x_raw) / step_deg_;
  const auto r0 = std::min(static_cast<std::size_t>(std::floor(y)), rows_ - 2);
  const auto c0 = std::min(static_cast<std::size_t>(std::floor(x)), cols_ - 1);
  const std::size_t c1 = (c0 + 1) % cols_;  // wraps across the antimeridian
  const double fy = y - static_cast<double>(r0);
  const double fx = x - static_cast<double>(c0);
  auto at = [&](std::size_t r, std::size_t c) {
    return static_cast<double>(values_[r * cols_ + c]);
  };
  const double north = at(r0, c0) * (1.0 - fx) + at(r0, c1) * fx;
  const double south = at(r0 + 1, c0) * (1.0 - fx) + at(r0 + 1, c1) * fx;
  return north * (1.0 - fy) + south * fy;
}

}  // namespace riskplan
