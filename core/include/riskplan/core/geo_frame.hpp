#pragma once
// The mission frame: WGS84 <-> local North-East-Down around the mission's reference point.
//
// Horizontal positions come from GeographicLib's ellipsoidal azimuthal equidistant projection
// centred on the reference (PROJ "+proj=aeqd", which computes the same geodesics, so GDAL places
// rasters in this frame where riskplan does). Azimuthal equidistant is chosen over transverse
// Mercator because distance and bearing from the reference are exact at any range, and the scale
// error across a mission is small (1 + (d/R)^2/6 along the circle: 1.2e-4 at 170 km), and it has
// no preferred north-south axis (a 180 km east-west corridor is as good as a north-south one).
//
// Heights are kept apart from the projection: z = -(height above the ellipsoid - reference
// height), i.e. down is minus the height above the reference's ellipsoidal height, at every
// range. An ECEF tangent plane's z is never used: it bends away from the ground by d^2/2R
// (785 m at 100 km).

#include <memory>
#include <string>

#include "riskplan/core/types.hpp"

namespace riskplan {

/// A geodetic position on the WGS84 ellipsoid.
struct GeoPoint {
  double lat_deg = 0.0;  ///< latitude [deg], positive north
  double lon_deg = 0.0;  ///< longitude [deg], positive east
  double alt_m = 0.0;    ///< height above the ellipsoid [m]
};

/// The mission frame: azimuthal equidistant north/east around a reference point, heights above
/// the reference's ellipsoidal height. Cheap to copy; const methods are thread-safe.
class GeoFrame {
 public:
  /// Frame at the reference point. Throws InputError for latitude outside [-90, 90], longitude
  /// outside [-180, 360), or non-finite values.
  explicit GeoFrame(const GeoPoint& reference = {});

  const GeoPoint& reference() const { return reference_; }

  /// WGS84 point to local NED [m]: north/east projected, down = reference.alt_m - point.alt_m.
  /// Throws InputError for non-finite input or latitude outside [-90, 90].
  Vec3 to_ned(const GeoPoint& point) const;
  /// Local NED [m] to WGS84: alt_m = reference.alt_m - ned.z. Throws InputError for non-finite
  /// input.
  GeoPoint to_geo(const Vec3& ned_m) const;

  /// The frame's horizontal CRS as a PROJ string GDAL and PROJ understand (easting = NED y,
  /// northing = NED x): "+proj=aeqd +lat_0=... +lon_0=... +x_0=0 +y_0=0 +datum=WGS84 +units=m
  /// +no_defs". Coordinates printed with 12 significant digits after the point (sub-micrometre).
  std::string proj_definition() const;
  /// The same CRS as OGC WKT (via GDAL's OGRSpatialReference), for GeoTIFF and GeoPackage
  /// headers.
  std::string crs_wkt() const;

 private:
  struct Impl;
  GeoPoint reference_;
  std::shared_ptr<const Impl> impl_;
};

}  // namespace riskplan
