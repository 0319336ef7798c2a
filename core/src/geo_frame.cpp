#include "riskplan/core/geo_frame.hpp"

#include <GeographicLib/LocalCartesian.hpp>
#include <string>

#include "riskplan/core/error.hpp"
#include "riskplan/core/format.hpp"

namespace riskplan {

struct GeoFrame::Impl {
  GeographicLib::LocalCartesian enu;  // GeographicLib works in East-North-Up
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
  auto impl = std::make_shared<Impl>();
  impl->enu.Reset(reference.lat_deg, reference.lon_deg, reference.alt_m);
  impl_ = std::move(impl);
}

Vec3 GeoFrame::to_ned(const GeoPoint& point) const {
  double east = 0.0, north = 0.0, up = 0.0;
  impl_->enu.Forward(point.lat_deg, point.lon_deg, point.alt_m, east, north, up);
  return Vec3(north, east, -up);
}

GeoPoint GeoFrame::to_geo(const Vec3& ned_m) const {
  GeoPoint point;
  impl_->enu.Reverse(ned_m.y(), ned_m.x(), -ned_m.z(), point.lat_deg, point.lon_deg, point.alt_m);
  return point;
}

}  // namespace riskplan
