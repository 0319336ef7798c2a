#include "riskplan/core/geo_frame.hpp"

#include <ogr_spatialref.h>
#include <GeographicLib/AzimuthalEquidistant.hpp>
#include <GeographicLib/Geodesic.hpp>
#include <cstdio>
#include <string>

#include "riskplan/core/error.hpp"
#include "riskplan/core/format.hpp"

namespace riskplan {

struct GeoFrame::Impl {
  GeographicLib::AzimuthalEquidistant aeqd{GeographicLib::Geodesic::WGS84()};
};

GeoFrame::GeoFrame(const GeoPoint& reference) : reference_(reference) {
  require_finite(reference.lat_deg, "reference.lat_deg");
  require_finite(reference.lon_deg, "reference.lon_deg");
  require_finite(reference.alt_m, "reference.alt_m");
  if (reference.lat_deg < -90.0 || reference.lat_deg > 90.0) {
    throw InputError("reference.lat_deg must be in [-90, 90], got " +
                     format_exact(reference.lat_deg));
  }
  if (reference.lon_deg < -180.0 || reference.lon_deg >= 360.0) {
    throw InputError("reference.lon_deg must be in [-180, 360), got " +
                     format_exact(reference.lon_deg));
  }
  impl_ = std::make_shared<Impl>();
}

Vec3 GeoFrame::to_ned(const GeoPoint& point) const {
  require_finite(point.lat_deg, "latitude");
  require_finite(point.lon_deg, "longitude");
  require_finite(point.alt_m, "altitude");
  if (point.lat_deg < -90.0 || point.lat_deg > 90.0)
    throw InputError("latitude must be in [-90, 90], got " + format_exact(point.lat_deg));
  double east = 0.0, north = 0.0, azimuth = 0.0, scale = 0.0;
  impl_->aeqd.Forward(reference_.lat_deg, reference_.lon_deg, point.lat_deg, point.lon_deg, east,
                      north, azimuth, scale);
  return Vec3(north, east, reference_.alt_m - point.alt_m);
}

GeoPoint GeoFrame::to_geo(const Vec3& ned_m) const {
  require_finite(ned_m.x(), "north");
  require_finite(ned_m.y(), "east");
  require_finite(ned_m.z(), "down");
  GeoPoint point;
  double azimuth = 0.0, scale = 0.0;
  impl_->aeqd.Reverse(reference_.lat_deg, reference_.lon_deg, ned_m.y(), ned_m.x(), point.lat_deg,
                      point.lon_deg, azimuth, scale);
  point.alt_m = reference_.alt_m - ned_m.z();
  return point;
}

std::string GeoFrame::proj_definition() const {
  char text[256];
  std::snprintf(text, sizeof text,
                "+proj=aeqd +lat_0=%.12f +lon_0=%.12f +x_0=0 +y_0=0 +datum=WGS84 +units=m "
                "+no_defs",
                reference_.lat_deg, reference_.lon_deg);
  return text;
}

std::string GeoFrame::crs_wkt() const {
  OGRSpatialReference srs;
  if (srs.importFromProj4(proj_definition().c_str()) != OGRERR_NONE)
    throw Error("GDAL cannot read the mission CRS " + proj_definition());
  char* wkt = nullptr;
  srs.exportToWkt(&wkt);
  std::string out = wkt ? wkt : "";
  CPLFree(wkt);
  return out;
}

}  // namespace riskplan
