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

/// One mission item; NaN params are written as null (.plan) or 0 (text format).
struct QgcItem {
  int command = kCmdWaypoint;
  int frame = kFrameRelative;
  std::array<double, 7> params{};
};

/// The home position of the QGroundControl exports: the start, at the reference altitude.
GeoPoint qgc_home(const TrackExport& track);

/// The mission items of a trajectory (takeoff, speed changes, waypoints), without home.
std::vector<QgcItem> qgc_items(const TrackExport& track, const QgcOptions& options);

/// Adds one imported item to a route: waypoints (16, 21, 22 with a position) in the frames of
/// import.hpp, the first speed change as the airspeed, the rest counted as ignored. `where`
/// names the item in messages ("<file>: mission.items[3]"). Throws FileError.
void import_item(ImportedRoute& route, int command, int frame, const std::array<double, 7>& params,
                 double home_alt_m, const std::string& where);

/// Throws FileError "<display_name>: <what>" unless the route has two waypoints or more.
void require_route(const ImportedRoute& route, const std::string& display_name);

/// 1-based line of a byte offset in a text.
std::size_t line_of_offset(const std::string& text, std::size_t offset);

/// Degrees from radians.
double degrees(double radians);

}  // namespace riskplan::exchange::detail
