#include "riskplan/missions/route_check.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <sstream>

#include "mission_format.hpp"
#include "riskplan/core/enum_names.hpp"
#include "riskplan/core/error.hpp"
#include "riskplan/core/format.hpp"
#include "riskplan/core/vector_io.hpp"
#include "riskplan/primitives/feasibility.hpp"

namespace riskplan {
namespace {

constexpr EnumName<RouteViolationKind> kKindNames[] = {
    {RouteViolationKind::no_fly, "no_fly"},   {RouteViolationKind::obstacle, "obstacle"},
    {RouteViolationKind::terrain, "terrain"}, {RouteViolationKind::off_map, "off_map"},
    {RouteViolationKind::goal, "goal"},       {RouteViolationKind::feasibility, "feasibility"},
};

// The kinds found by sampling the track, in the order a message lists them.
constexpr std::array<RouteViolationKind, 4> kTrackKinds = {
    RouteViolationKind::off_map, RouteViolationKind::no_fly, RouteViolationKind::obstacle,
    RouteViolationKind::terrain};

// Goal, start and height comparisons allow a micrometre for the rounding of closed-form points
// (a route landing at 0 m integrates to -7e-15 m over 180 km).
constexpr double kSlack = 1e-6;

std::string fixed(double value, int decimals = 1) {
  std::ostringstream out;
  out.setf(std::ios::fixed);
  out.precision(decimals);
  out << value;
  return out.str();
}

// The cells whose closed squares hold the point: one inside a cell, two on an edge, four on a
// corner, none off the closed map rectangle. A route along a zone's edge touches the zone.
std::vector<CellIndex> touching_cells(const GridGeometry& g, const Vec2& p) {
  std::vector<CellIndex> out;
  if (!g.contains(p))
    return out;
  const double row_f = (g.north_m - p.x()) / g.cell_m;
  const double col_f = (p.y() - g.west_m) / g.cell_m;
  const auto candidates = [](double f, std::size_t n) {
    const double below = std::floor(f);
    std::vector<std::size_t> idx;
    if (below >= 0.0 && below < static_cast<double>(n))
      idx.push_back(static_cast<std::size_t>(below));
    if (f == below && below >= 1.0)  // on a line: the cell before it touches too
      idx.push_back(static_cast<std::size_t>(below) - 1);
    return idx;
  };
  for (std::size_t r : candidates(row_f, g.rows)) {
    for (std::size_t c : candidates(col_f, g.cols))
      out.push_back(CellIndex{r, c});
  }
  return out;
}

// Feature names of the mission's vector no-fly and obstacle layers. The mission keeps only
// their rasterised grids, so the files are read again, once, when a violation needs a name; a
// file that cannot be read any more leaves the zone named by its cell.
class ZoneNames {
 public:
  explicit ZoneNames(const Mission& m) : mission_(m) {}

  // The first named feature touching the cell in the layer of `kind`; "" when there is none.
  std::string name(RouteViolationKind kind, CellIndex cell) {
    const bool no_fly = kind == RouteViolationKind::no_fly;
    if (!no_fly && kind != RouteViolationKind::obstacle)
      return "";
    auto& polygons = no_fly ? no_fly_ : obstacles_;
    if (!polygons)
      polygons = read(no_fly ? "no_fly" : "obstacles");
    for (const LocalPolygon& p : *polygons) {
      if (!p.name.empty() && polygon_touches_cell(p, mission_.layers.geometry(), cell))
        return p.name;
    }
    return "";
  }

 private:
  std::vector<LocalPolygon> read(const std::string& layer) const {
    for (const LayerSource& source : mission_.layer_sources) {
      if (source.layer != layer || !missions_detail::is_vector_file(source.file))
        continue;
      try {
        return read_polygons(source.file, mission_.frame, std::nullopt, mission_.layers.geometry());
      } catch (const Error&) {
        return {};
      }
    }
    return {};
  }

  const Mission& mission_;
  std::optional<std::vector<LocalPolygon>> no_fly_;
  std::optional<std::vector<LocalPolygon>> obstacles_;
};

struct Scene {
  const Mission& mission;
  double clearance_m = 0.0;
  ZoneNames* names = nullptr;
};

double layer_value(const std::optional<Grid<double>>& layer, CellIndex cell) {
  return layer ? (*layer)[cell] : 0.0;
}

// The cell that breaks the rule of `kind` at the state (for off_map: none is needed, the first
// touched cell or an empty optional). For obstacle and terrain the rule is the highest floor
// over the touched cells.
std::optional<CellIndex> breaking_cell(const Scene& scene, RouteViolationKind kind,
                                       const State& s) {
  const Layers& layers = scene.mission.layers;
  const auto cells = touching_cells(layers.geometry(), s.position_ne());
  for (const CellIndex& cell : cells) {
    const double terrain = layer_value(layers.terrain_height_m, cell);
    const double obstacle = layer_value(layers.obstacle_height_m, cell);
    const bool bad =
        (kind == RouteViolationKind::no_fly && layer_value(layers.no_fly, cell) != 0.0) ||
        (kind == RouteViolationKind::obstacle && obstacle > 0.0 &&
         s.altitude_m() < terrain + obstacle + scene.clearance_m - kSlack) ||
        (kind == RouteViolationKind::terrain &&
         s.altitude_m() < terrain + scene.clearance_m - kSlack);
    if (bad)
      return cell;
  }
  return std::nullopt;
}

// Whether the state breaks the rule of `kind`.
bool breaks(const Scene& scene, RouteViolationKind kind, const State& s) {
  if (kind == RouteViolationKind::off_map)
    return !scene.mission.layers.geometry().contains(s.position_ne());
  return breaking_cell(scene, kind, s).has_value();
}

// The first time in (ok_s, bad_s] at which the rule breaks, to a microsecond, given that it
// holds at ok_s and not at bad_s (and the reverse for an exit when `entering` is false).
double boundary_time(const Scene& scene, const Trajectory& t, RouteViolationKind kind,
                     double before_s, double after_s, bool entering) {
  for (int i = 0; i < 60 && after_s - before_s > 1e-6; ++i) {
    const double mid = 0.5 * (before_s + after_s);
    (breaks(scene, kind, t.state_at(mid)) == entering ? after_s : before_s) = mid;
  }
  return entering ? after_s : before_s;
}

// Samples no more than step_m apart in ground or vertical motion (|hdot| <= V, so a time step
// of step / max V does both), plus every primitive's start and the end.
std::vector<State> track_states(const Trajectory& t, double step_m) {
  double top_speed = 0.0;
  for (const Primitive& p : t.primitives())
    top_speed = std::max(top_speed, p.airspeed_mps);
  // A hover-only route moves nowhere: one sample a second still sees its start and end.
  std::vector<State> states = t.sample_by_time(step_m / std::max(top_speed, step_m));
  for (std::size_t k = 0; k <= t.size(); ++k)
    states.push_back(t.primitive_start(k));
  std::sort(states.begin(), states.end(),
            [](const State& a, const State& b) { return a.time_s < b.time_s; });
  return states;
}

std::string kind_text(RouteViolationKind kind) {
  switch (kind) {
    case RouteViolationKind::no_fly:
      return "no-fly zone";
    case RouteViolationKind::obstacle:
      return "obstacle";
    case RouteViolationKind::terrain:
      return "terrain clearance";
    case RouteViolationKind::off_map:
      return "outside the map";
    case RouteViolationKind::goal:
      return "goal";
    case RouteViolationKind::feasibility:
      return "vehicle limits";
  }
  return "rule";
}

std::string zone_of(const Scene& scene, RouteViolationKind kind, const State& s) {
  const auto cell = breaking_cell(scene, kind, s);
  if (!cell)
    return "";
  const std::string name = scene.names ? scene.names->name(kind, *cell) : "";
  return name.empty() ? "row " + std::to_string(cell->row) + ", col " + std::to_string(cell->col)
                      : name;
}

std::string where_text(const State& s) {
  return "at t = " + fixed(s.time_s) + " s (primitive " + std::to_string(s.primitive_index) +
         ", north " + fixed(s.position_ne().x()) + " m, east " + fixed(s.position_ne().y()) +
         " m, altitude " + fixed(s.altitude_m()) + " m)";
}

// What the rule asks for at the state, for the message.
std::string limit_text(const Scene& scene, RouteViolationKind kind, const State& s) {
  const Layers& layers = scene.mission.layers;
  const auto cell = breaking_cell(scene, kind, s);
  if (!cell || (kind != RouteViolationKind::obstacle && kind != RouteViolationKind::terrain))
    return "";
  const double terrain = layer_value(layers.terrain_height_m, *cell);
  const bool obstacle = kind == RouteViolationKind::obstacle;
  const double top = obstacle ? layer_value(layers.obstacle_height_m, *cell) : 0.0;
  return "; it needs terrain " + fixed(terrain) + " m" +
         (obstacle ? " + obstacle " + fixed(top) + " m" : "") + " + clearance " +
         fixed(scene.clearance_m) + " m = " + fixed(terrain + top + scene.clearance_m) + " m";
}

RouteViolation track_violation(const Scene& scene, const NamedTrajectory& named,
                               RouteViolationKind kind, const State& at, double end_s) {
  RouteViolation v;
  v.kind = kind;
  v.primitive_index = at.primitive_index;
  v.time_s = at.time_s;
  v.end_time_s = end_s;
  v.north_m = at.position_ne().x();
  v.east_m = at.position_ne().y();
  v.altitude_m = at.altitude_m();
  v.zone = zone_of(scene, kind, at);
  const std::string zone = v.zone.empty() ? "" : " (" + v.zone + ")";
  const std::string verb = kind == RouteViolationKind::off_map ? "leaves the map" : "enters";
  v.message = "trajectory '" + named.name + "' " +
              (kind == RouteViolationKind::off_map ? verb : verb + " " + kind_text(kind) + zone) +
              " " + where_text(at) + " for " + fixed(end_s - at.time_s) + " s" +
              limit_text(scene, kind, at);
  return v;
}

// One violation per stretch of samples that break a rule, its ends located by bisection.
void add_track_violations(const Scene& scene, const NamedTrajectory& named, double step_m,
                          std::vector<RouteViolation>& out) {
  const Trajectory& t = named.trajectory;
  const std::vector<State> states = track_states(t, step_m);
  for (const RouteViolationKind kind : kTrackKinds) {
    bool inside = false;
    double entered_s = 0.0;
    double last_s = 0.0;
    const auto close = [&](double exit_s) {
      out.push_back(track_violation(scene, named, kind, t.state_at(entered_s), exit_s));
      inside = false;
    };
    for (const State& s : states) {
      const bool bad = breaks(scene, kind, s);
      if (bad && !inside) {
        entered_s =
            s.time_s == 0.0 ? s.time_s : boundary_time(scene, t, kind, last_s, s.time_s, true);
        inside = true;
      } else if (!bad && inside) {
        close(boundary_time(scene, t, kind, last_s, s.time_s, false));
      }
      last_s = s.time_s;
    }
    if (inside)
      close(t.duration_s());
  }
}

void add_feasibility(const Mission& m, const NamedTrajectory& named,
                     std::vector<RouteViolation>& out) {
  const Trajectory& t = named.trajectory;
  const auto checks = check_feasibility(t, m.vehicle, m.reference.alt_m);
  for (std::size_t k = 0; k < checks.size(); ++k) {
    if (checks[k].feasible)
      continue;
    const State s = t.primitive_start(k);
    RouteViolation v;
    v.kind = RouteViolationKind::feasibility;
    v.primitive_index = k;
    v.time_s = v.end_time_s = s.time_s;
    v.north_m = s.position_ne().x();
    v.east_m = s.position_ne().y();
    v.altitude_m = s.altitude_m();
    v.message = "trajectory '" + named.name + "' primitive " + std::to_string(k) + " " +
                where_text(s) + " cannot be flown by '" + m.vehicle.name + "': " + checks[k].reason;
    out.push_back(std::move(v));
  }
}

std::string goal_miss_text(const GoalSpec& goal, const State& end) {
  const Vec2 d = end.position_ne() - goal.pose.position_ned_m.head<2>();
  const double dh = end.altitude_m() + goal.pose.position_ned_m.z();
  std::string out = "ends " + fixed(d.norm()) + " m from the goal (tolerance " +
                    fixed(goal.position_tolerance_m) + " m), " + fixed(dh) +
                    " m above it (tolerance " + fixed(goal.altitude_tolerance_m) + " m)";
  if (goal.heading_tolerance_rad) {
    const double dchi = wrap_pi(end.heading_rad - goal.pose.heading_rad);
    out += ", heading off by " + fixed(rad_to_deg(dchi)) + " deg (tolerance " +
           fixed(rad_to_deg(*goal.heading_tolerance_rad)) + " deg)";
  }
  return out;
}

void add_goal(const Mission& m, const NamedTrajectory& named, std::vector<RouteViolation>& out) {
  const State end = named.trajectory.end();
  if (!m.goal || !starts_at_planning_start(m, named.trajectory) || reaches_goal(*m.goal, end))
    return;
  RouteViolation v;
  v.kind = RouteViolationKind::goal;
  v.primitive_index = end.primitive_index;
  v.time_s = v.end_time_s = end.time_s;
  v.north_m = end.position_ne().x();
  v.east_m = end.position_ne().y();
  v.altitude_m = end.altitude_m();
  v.zone = "goal";
  v.message = "trajectory '" + named.name + "' starts at the planning start but " +
              goal_miss_text(*m.goal, end) + " " + where_text(end);
  out.push_back(std::move(v));
}

}  // namespace

std::string_view to_string(RouteViolationKind kind) {
  return enum_name(kind, kKindNames);
}

void RouteCheckOptions::validate(double cell_m) const {
  if (!std::isfinite(step_m) || step_m < 0.0 || step_m > 0.5 * cell_m) {
    throw InputError(
        "route check step_m must be in [0, half a cell = " + format_exact(0.5 * cell_m) +
        " m] (0: a quarter cell), got " + format_exact(step_m));
  }
  if (clearance_m && !(std::isfinite(*clearance_m) && *clearance_m >= 0.0))
    throw InputError("route check clearance_m must be finite and >= 0, got " +
                     format_exact(*clearance_m));
}

bool starts_at_planning_start(const Mission& m, const Trajectory& t) {
  if (!m.goal)
    return false;
  const Vec3& a = t.start().position_ned_m;
  const Vec3& s = m.start.position_ned_m;
  return (a.head<2>() - s.head<2>()).norm() <= m.goal->position_tolerance_m + kSlack &&
         std::abs(a.z() - s.z()) <= m.goal->altitude_tolerance_m + kSlack;
}

bool reaches_goal(const GoalSpec& goal, const State& end) {
  const Vec3& g = goal.pose.position_ned_m;
  if ((end.position_ne() - g.head<2>()).norm() > goal.position_tolerance_m + kSlack)
    return false;
  if (std::abs(end.altitude_m() + g.z()) > goal.altitude_tolerance_m + kSlack)
    return false;
  return !goal.heading_tolerance_rad ||
         std::abs(wrap_pi(end.heading_rad - goal.pose.heading_rad)) <=
             *goal.heading_tolerance_rad + kSlack;
}

bool flies_start_to_goal(const Mission& m, const Trajectory& t) {
  return starts_at_planning_start(m, t) && reaches_goal(*m.goal, t.end());
}

std::vector<RouteViolation> find_route_violations(const Mission& mission,
                                                  const NamedTrajectory& named,
                                                  const RouteCheckOptions& options) {
  const double cell_m = mission.layers.geometry().cell_m;
  options.validate(cell_m);
  ZoneNames names(mission);
  const Scene scene{mission, options.clearance_m.value_or(mission.planning.terrain_clearance_m),
                    &names};
  std::vector<RouteViolation> out;
  add_track_violations(scene, named, options.step_m > 0.0 ? options.step_m : 0.25 * cell_m, out);
  if (options.check_feasibility)
    add_feasibility(mission, named, out);
  std::stable_sort(out.begin(), out.end(), [](const RouteViolation& a, const RouteViolation& b) {
    return a.time_s < b.time_s;
  });
  if (options.check_goal)
    add_goal(mission, named, out);
  return out;
}

}  // namespace riskplan
