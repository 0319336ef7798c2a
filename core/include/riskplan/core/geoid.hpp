#pragma once
// The EGM96 geoid, for altitudes above mean sea level (AMSL = height above the WGS84 ellipsoid
// minus the geoid undulation N). Read from the 15-minute grid that Debian's `proj-data` ships
// (/usr/share/proj/egm96_15.gtx) with GDAL, interpolated bilinearly as PROJ does.

#include <cstddef>
#include <filesystem>
#include <vector>

namespace riskplan {

/// Where Debian's proj-data package installs the EGM96 grid.
inline constexpr const char* kDefaultGeoidFile = "/usr/share/proj/egm96_15.gtx";

/// A global geoid undulation grid (latitude rows, longitude columns, wrapping in longitude).
/// Cheap to share; const methods are thread-safe.
class Geoid {
 public:
  /// Reads a global geographic (EPSG:4326) single-band raster of undulations [m], e.g. the
  /// EGM96 .gtx. Throws FileError naming the file when GDAL cannot open it, it is not
  /// georeferenced in degrees, does not cover all longitudes, or holds NoData or non-finite
  /// cells.
  static Geoid load(const std::filesystem::path& file = kDefaultGeoidFile);

  /// Geoid undulation N [m] (geoid above the ellipsoid) at a point, bilinear between the four
  /// surrounding grid nodes. Throws InputError for a non-finite position or latitude outside
  /// [-90, 90].
  double undulation_m(double lat_deg, double lon_deg) const;

  /// Height above mean sea level [m] of a height above the ellipsoid: h - N.
  double amsl_m(double lat_deg, double lon_deg, double ellipsoidal_m) const {
    return ellipsoidal_m - undulation_m(lat_deg, lon_deg);
  }
  /// Height above the ellipsoid [m] of a height above mean sea level: H + N.
  double ellipsoidal_m(double lat_deg, double lon_deg, double amsl_m) const {
    return amsl_m + undulation_m(lat_deg, lon_deg);
  }

  const std::filesystem::path& file() const { return file_; }

 private:
  std::filesystem::path file_;
  double lat0_deg_ = 0.0;  ///< latitude of row 0's nodes
  double lon0_deg_ = 0.0;  ///< longitude of column 0's nodes
  double step_deg_ = 0.0;  ///< node spacing in both directions
  std::size_t rows_ = 0;
  std::size_t cols_ = 0;
  std::vector<float> values_;  ///< row-major, row 0 northernmost
};

}  // namespace riskplan
