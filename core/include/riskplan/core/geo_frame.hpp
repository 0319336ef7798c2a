#pragma once
// WGS84 <-> local North-East-Down conversion around a reference point, with GeographicLib's
// LocalCartesian (exact, no flat-earth shortcut).

#include <memory>

#include "riskplan/core/types.hpp"

namespace riskplan {

/// A geodetic position on the WGS84 ellipsoid.
struct GeoPoint {
  double lat_deg = 0.0;  ///< latitude [deg], positive north
  double lon_deg = 0.0;  ///< longitude [deg], positive east
  double alt_m = 0.0;    ///< height above the ellipsoid [m]
};

/// Local NED frame tangent to WGS84 at a reference point. Cheap to copy; const methods are
/// thread-safe.
class GeoFrame {
 public:
  /// Frame at the reference point. Throws InputError for latitude outside [-90, 90], longitude
  /// outside [-180, 360), or non-finite values.
  explicit GeoFrame(const GeoPoint& reference = {});

  const GeoPoint& reference() const { return reference_; }

  /// WGS84 point to local NED [m].
  Vec3 to_ned(const GeoPoint& point) const;
  /// Local NED [m] to WGS84.
  GeoPoint to_geo(const Vec3& ned_m) const;

 private:
  struct Impl;
  GeoPoint reference_;
  std::shared_ptr<const Impl> impl_;
};

}  // namespace riskplan
