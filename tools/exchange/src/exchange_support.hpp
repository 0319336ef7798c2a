#pragma once
// Internal helpers shared by the exchange writers and readers.

#include <array>
#include <cstddef>
#include <string>
#include <vector>

#include "riskplan/exchange/export.hpp"
#include "riskplan/exchange/import.hpp"

namespace riskplan::exchange::detail {

/// MAVLink commands and frames used by the QGroundControl formats.
inline constexpr int kCmdWaypoint = 16;
inline constexpr int kCmdLand = 21;
inline constexpr int kCmdTakeoff = 22;
inline constexpr int kCmdChangeSpeed = 178;
inline constexpr int kFrameGlobal = 0;
inline constexpr int kFrameMission = 2;
inline constexpr int kFrameRelative = 3;
inline constexpr int kFrameGlobalInt = 5;
inline constexpr int kFrameRelativeInt = 6;
inline constexpr int kFrameTerrain = 10;
inline constexpr int kFrameTerrainInt = 11;

/// One mission item; NaN params are written as null (.plan) or 0 (text format).
struct QgcItem {
  int command = kCmdWaypoint;
  int frame = kFrameRelative;
  std::array<double, 7> params{};
};

/// The geoid of an export; throws InputError naming `format` when the track has none.
const Geoid& require_geoid(const TrackExport& track, const std::string& format);

/// The mission items of a trajectory (takeoff, speed changes, waypoints), without home.
std::vector<QgcItem> qgc_items(const TrackExport& track, const QgcOptions& options);

/// Adds one imported item to a route: waypoints (16, 21, 22 with a position) in the frames of
/// import.hpp, the first speed change as the airspeed, the rest counted as ignored. `where`
/// names the item in messages ("<file>: mission.items[3]"). Throws FileError naming the item
/// and its frame for a frame other than 0, 3, 5, 6, 10, 11.
void import_item(ImportedRoute& route, int command, int frame, const std::array<double, 7>& params,
                 const std::string& where);

/// Throws FileError "<display_name>: <what>" unless the route has two waypoints or more.
void require_route(const ImportedRoute& route, const std::string& display_name);

/// A closed polygon ring (first point repeated last) on the ground at the reference height from
/// local (north, east) points, counter-clockwise in (lon, lat) as RFC 7946 and KML want it.
std::vector<GeoPoint> exterior_ring(const std::vector<Vec2>& ring_ne, const GeoFrame& frame);

/// 1-based line of a byte offset in a text.
std::size_t line_of_offset(const std::string& text, std::size_t offset);

/// Degrees from radians.
double degrees(double radians);

}  // namespace riskplan::exchange::detail
