// Waypoints of an export within a cross-track tolerance of the scored path, and the local route
// check (no-fly cells, obstacles, map border).

#include "riskplan/exchange/route_geometry.hpp"

#include <GeographicLib/Geodesic.hpp>
#include <GeographicLib/GeodesicLine.hpp>
#include <algorithm>
#include <cmath>
#include <numbers>
#include <optional>

#include "riskplan/core/error.hpp"
#include "riskplan/core/format.hpp"

namespace riskplan::exchange {
namespace {

constexpr double kPi = std::numbers::pi;
constexpr std::size_t kMaxPieces = 100000;

double segment_distance(const Vec2& a, const Vec2& b, const Vec2& p) {
  const Vec2 ab = b - a;
  const double len2 = ab.squaredNorm();
  const double t = len2 > 0.0 ? std::clamp((p - a).dot(ab) / len2, 0.0, 1.0) : 0.0;
  return (a + t * ab - p).norm();
}

// Angle in [0, 2 pi).
double wrap_positive(double a) {
  const double w = std::fmod(a, 2.0 * kPi);
  return w < 0.0 ? w + 2.0 * kPi : w;
}

// A turn whose chord's sagitta R (1 - cos(theta / 2)) equals the tolerance turns theta.
std::size_t initial_pieces(const Primitive& p, double tolerance_m) {
  const double vg = p.ground_speed_mps();
  const double turn = std::abs(p.heading_change_rad());
  if (vg <= 0.0 || turn == 0.0)
    return 1;
  const double radius = vg / std::abs(p.turn_rate_radps);
  const double theta = std::min(kPi, 2.0 * std::acos(std::max(-1.0, 1.0 - tolerance_m / radius)));
  return std::max<std::size_t>(1, static_cast<std::size_t>(std::ceil(turn / theta)));
}

// Largest distance from the geodesic a-b (sampled at an even count, so its midpoint is one of
// the samples) to the piece of primitive k it replaces.
double leg_deviation(const Trajectory& traj, const GeoFrame& frame, std::size_t k, double tau0,
                     double tau1, const GeoPoint& a, const GeoPoint& b) {
  const GeographicLib::GeodesicLine line =
      GeographicLib::Geodesic::WGS84().InverseLine(a.lat_deg, a.lon_deg, b.lat_deg, b.lon_deg);
  const double length = line.Distance();
  const std::size_t samples =
      std::max<std::size_t>(8, 2 * static_cast<std::size_t>(std::ceil(length / 100.0)));
  double worst = 0.0;
  for (std::size_t j = 1; j < samples; ++j) {
    double lat = 0.0, lon = 0.0;
    line.Position(length * static_cast<double>(j) / static_cast<double>(samples), lat, lon);
    const Vec3 ned = frame.to_ned({lat, lon, frame.reference().alt_m});
    worst = std::max(worst, distance_to_track_piece(traj, k, tau0, tau1, ned.head<2>()));
  }
  return worst;
}

RoutePoint route_point(const Trajectory& traj, const GeoFrame& frame, const State& s, std::size_t k,
                       bool end) {
  return {frame.to_geo(s.position_ned_m),
          s.altitude_m(),
          traj.primitives()[k].airspeed_mps,
          k,
          s.time_s,
          end};
}

// The points of primitive k in `pieces` equal-time pieces (without its start) and the largest
// deviation of their legs.
double split_primitive(const Trajectory& traj, const GeoFrame& frame, std::size_t k,
                       std::size_t pieces, std::vector<RoutePoint>& out) {
  const double dt = traj.primitives()[k].duration_s;
  double worst = 0.0;
  RoutePoint previous = route_point(traj, frame, traj.primitive_start(k), k, true);
  for (std::size_t i = 1; i <= pieces; ++i) {
    const State s = i == pieces ? traj.primitive_start(k + 1)
                                : traj.state_in_primitive(
                                      k, dt * static_cast<double>(i) / static_cast<double>(pieces));
    RoutePoint p = route_point(traj, frame, s, k, i == pieces);
    const double tau0 = dt * static_cast<double>(i - 1) / static_cast<double>(pieces);
    const double tau1 = dt * static_cast<double>(i) / static_cast<double>(pieces);
    worst =
        std::max(worst, leg_deviation(traj, frame, k, tau0, tau1, previous.position, p.position));
    out.push_back(p);
    previous = p;
  }
  return worst;
}

}  // namespace

double distance_to_track_piece(const Trajectory& traj, std::size_t k, double tau0_s, double tau1_s,
                               const Vec2& point_ne) {
  if (k >= traj.size())
    throw InputError("primitive " + std::to_string(k) + " out of range (the trajectory has " +
                     std::to_string(traj.size()) + ")");
  const Primitive& p = traj.primitives()[k];
  const State s0 = traj.state_in_primitive(k, tau0_s);
  const Vec2 a = s0.position_ne();
  const double vg = p.ground_speed_mps();
  if (vg * (tau1_s - tau0_s) <= 0.0)
    return (point_ne - a).norm();
  if (p.turn_rate_radps == 0.0)
    return segment_distance(a, traj.state_in_primitive(k, tau1_s).position_ne(), point_ne);
  // The centre lies R to the right of the heading (R < 0 for a left turn); the bearing from the
  // centre advances by chidot t in both directions of turn.
  const double radius = vg / p.turn_rate_radps;
  const double chi = s0.heading_rad;
  const Vec2 centre = a + radius * Vec2(-std::sin(chi), std::cos(chi));
  const Vec2 ra = a - centre, rp = point_ne - centre;
  const double phi0 = std::atan2(ra.y(), ra.x());
  const double phi = std::atan2(rp.y(), rp.x());
  const double sweep = p.turn_rate_radps * (tau1_s - tau0_s);
  const double along = sweep > 0.0 ? wrap_positive(phi - phi0) : wrap_positive(phi0 - phi);
  if (along <= std::abs(sweep))
    return std::abs(rp.norm() - std::abs(radius));
  const Vec2 b = traj.state_in_primitive(k, tau1_s).position_ne();
  return std::min((point_ne - a).norm(), (point_ne - b).norm());
}

ExportRoute export_route(const Trajectory& trajectory, const GeoFrame& frame, double tolerance_m) {
  if (trajectory.empty())
    throw InputError("export route: the trajectory has no primitives");
  require_positive(tolerance_m, "export tolerance_m");
  ExportRoute route;
  route.points.push_back(route_point(trajectory, frame, trajectory.primitive_start(0), 0, true));
  for (std::size_t k = 0; k < trajectory.size(); ++k) {
    std::size_t pieces = initial_pieces(trajectory.primitives()[k], tolerance_m);
    std::vector<RoutePoint> points;
    double worst = split_primitive(trajectory, frame, k, pieces, points);
    while (worst > tolerance_m) {
      pieces *= 2;
      if (pieces > kMaxPieces) {
        throw InputError("export route: primitive " + std::to_string(k) + " needs more than " +
                         std::to_string(kMaxPieces) + " waypoints for a tolerance of " +
                         format_exact(tolerance_m) + " m");
      }
      points.clear();
      worst = split_primitive(trajectory, frame, k, pieces, points);
    }
    if (worst > route.max_deviation_m) {
      route.max_deviation_m = worst;
      route.max_deviation_primitive = k;
    }
    route.points.insert(route.points.end(), points.begin(), points.end());
  }
  return route;
}

std::string RouteViolation::describe() const {
  return kind + " at primitive " + std::to_string(primitive) + ", t = " + format_exact(time_s) +
         " s, lat " + format_exact(position.lat_deg) + " lon " + format_exact(position.lon_deg) +
         " (north " + format_exact(position_ne.x()) + " m, east " + format_exact(position_ne.y()) +
         " m): " + zone;
}

namespace {

std::string cell_name(CellIndex c) {
  return "cell (row " + std::to_string(c.row) + ", col " + std::to_string(c.col) + ")";
}

// The kinds of violation at one state, with the zone each concerns.
std::vector<std::pair<std::string, std::string>> violations_at(const State& s,
                                                               const Layers& layers) {
  const GridGeometry& g = layers.geometry();
  const std::optional<CellIndex> cell = g.cell_of(s.position_ne());
  if (!cell) {
    return {{"off_map", "outside the map border (north " + format_exact(g.south_m()) + " to " +
                            format_exact(g.north_m) + " m, east " + format_exact(g.west_m) +
                            " to " + format_exact(g.east_m()) + " m)"}};
  }
  std::vector<std::pair<std::string, std::string>> out;
  if (layers.no_fly && (*layers.no_fly)(cell->row, cell->col) == 1.0)
    out.emplace_back("no_fly", "no-fly " + cell_name(*cell));
  if (layers.obstacle_height_m) {
    const double obstacle = (*layers.obstacle_height_m)(cell->row, cell->col);
    const double ground =
        layers.terrain_height_m ? (*layers.terrain_height_m)(cell->row, cell->col) : 0.0;
    if (obstacle > 0.0 && ground + obstacle > s.altitude_m()) {
      out.emplace_back("obstacle", "obstacle at " + cell_name(*cell) + ": top " +
                                       format_exact(ground + obstacle) +
                                       " m above the reference, flight altitude " +
                                       format_exact(s.altitude_m()) + " m");
    }
  }
  return out;
}

}  // namespace

std::vector<RouteViolation> route_violations(const Trajectory& trajectory, const Layers& layers,
                                             const GeoFrame& frame) {
  const double step = layers.geometry().cell_m / 4.0;
  std::vector<RouteViolation> out;
  std::vector<std::string> active;  // kinds in violation at the previous sample
  for (std::size_t k = 0; k < trajectory.size(); ++k) {
    const Primitive& p = trajectory.primitives()[k];
    const auto n =
        std::max<std::size_t>(1, static_cast<std::size_t>(std::ceil(p.ground_length_m() / step)));
    for (std::size_t i = 0; i <= n; ++i) {
      const State s = trajectory.state_in_primitive(
          k, p.duration_s * static_cast<double>(i) / static_cast<double>(n));
      std::vector<std::string> now;
      for (auto& [kind, zone] : violations_at(s, layers)) {
        now.push_back(kind);
        if (std::find(active.begin(), active.end(), kind) == active.end())
          out.push_back({kind, k, s.time_s, frame.to_geo(s.position_ned_m), s.position_ne(), zone});
      }
      active = std::move(now);
    }
  }
  return out;
}

}  // namespace riskplan::exchange
