#include "riskplan/primitives/trajectory.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <string>
#include <utility>

#include "riskplan/core/error.hpp"

namespace riskplan {
namespace {

// A time this close past the end of a primitive or trajectory is taken as the end: sums of
// durations and user arithmetic (t = k * step) land a few ulps beyond it.
constexpr double kTimeSlack_s = 1e-9;
// Longest sample list a sampler will build; a finer step is refused rather than exhausting memory.
constexpr double kMaxSamples = 1e7;
// A distance sample this close to the end of the track is replaced by the end state itself.
constexpr double kDistanceSlack_m = 1e-9;

std::string format(double value) {
  std::ostringstream out;
  out.precision(17);
  out << value;
  return out.str();
}

// sin(x)/x, exact 1 at x = 0; sin(x)/x has no cancellation for any x != 0.
double sinc(double x) {
  return x == 0.0 ? 1.0 : std::sin(x) / x;
}

Vec3 velocity_ned(double ground_speed_mps, double heading_rad, double climb_rate_mps) {
  return {ground_speed_mps * std::cos(heading_rad), ground_speed_mps * std::sin(heading_rad),
          -climb_rate_mps};
}

void require_sample_count(double count, const char* what) {
  if (!(count <= kMaxSamples)) {
    throw InputError(std::string(what) + " would produce " + format(count) +
                     " samples (more than 1e7); use a larger step");
  }
}

}  // namespace

Vec3 primitive_displacement(const Primitive& primitive, double chi0_rad, double t_s) {
  if (!std::isfinite(chi0_rad) || !std::isfinite(t_s)) {
    throw InputError("primitive_displacement needs a finite heading and time, got chi0 " +
                     format(chi0_rad) + " rad, t " + format(t_s) + " s");
  }
  const double ground_m = primitive.ground_speed_mps() * t_s;
  const double half_turn = 0.5 * primitive.turn_rate_radps * t_s;
  // Chord form of the corrected 000 eqs 3-4 (DESIGN.md): the arc of length s = V cos(gamma) t
  // and heading change a = chidot t has chord 2R sin(a/2) = s sinc(a/2) pointing along
  // chi0 + a/2. Expanding cos/sin(chi0 + a/2) gives exactly R[sin a cos chi0 - (1 - cos a)
  // sin chi0] and R[sin a sin chi0 + (1 - cos a) cos chi0], but without the 1/chidot factor, so
  // tiny and zero turn rates (straight flight) need no special case and lose no precision.
  const double chord_m = ground_m * sinc(half_turn);
  const double direction = chi0_rad + half_turn;
  return {chord_m * std::cos(direction), chord_m * std::sin(direction),
          -primitive.climb_rate_mps * t_s};
}

Trajectory::Trajectory(const Pose& start, std::vector<Primitive> primitives)
    : start_(start), primitives_(std::move(primitives)) {
  require_finite(start_.position_ned_m.x(), "trajectory start position north_m");
  require_finite(start_.position_ned_m.y(), "trajectory start position east_m");
  require_finite(start_.position_ned_m.z(), "trajectory start position down_m");
  require_finite(start_.heading_rad, "trajectory start heading_rad");
  for (std::size_t k = 0; k < primitives_.size(); ++k) {
    primitives_[k].validate("primitive " + std::to_string(k));
  }
  State first;
  first.position_ned_m = start_.position_ned_m;
  first.heading_rad = wrap_pi(start_.heading_rad);
  starts_.assign(1, first);
  starts_.reserve(primitives_.size() + 1);
  for (std::size_t k = 0; k < primitives_.size(); ++k) {
    // Filling start k with primitive k's rates before propagating makes starts_[k] exactly the
    // state_in_primitive(k, 0) a caller would get.
    const Primitive& p = primitives_[k];
    State& s = starts_[k];
    s.primitive_index = k;
    s.airspeed_mps = p.airspeed_mps;
    s.climb_rate_mps = p.climb_rate_mps;
    s.turn_rate_radps = p.turn_rate_radps;
    s.velocity_ned_mps = velocity_ned(p.ground_speed_mps(), s.heading_rad, p.climb_rate_mps);
    starts_.push_back(state_in_primitive(k, p.duration_s));
  }
}

bool Trajectory::starts_at(const Pose& pose, double tolerance) const {
  return !empty() && (start_.position_ned_m - pose.position_ned_m).norm() < tolerance &&
         std::abs(wrap_pi(start_.heading_rad - pose.heading_rad)) < tolerance;
}

double Trajectory::duration_s() const {
  return starts_.back().time_s;
}

double Trajectory::length_m() const {
  return starts_.back().distance_m;
}

double Trajectory::primitive_start_time_s(std::size_t k) const {
  return primitive_start(k).time_s;
}

State Trajectory::primitive_start(std::size_t k) const {
  if (k >= starts_.size()) {
    throw InputError("primitive index " + std::to_string(k) + " is out of range (trajectory has " +
                     std::to_string(primitives_.size()) + " primitives)");
  }
  return starts_[k];
}

State Trajectory::state_at(double t_s) const {
  const double total = duration_s();
  if (!(t_s >= 0.0 && t_s <= total + kTimeSlack_s)) {
    throw InputError("time " + format(t_s) + " s is outside the trajectory [0, " + format(total) +
                     "] s");
  }
  if (primitives_.empty())
    return starts_.front();
  const double t = std::min(t_s, total);
  // Last primitive whose start time is <= t; t == total falls in the last primitive.
  const auto after = std::upper_bound(starts_.begin(), starts_.end() - 1, t,
                                      [](double time, const State& s) { return time < s.time_s; });
  const std::size_t k = static_cast<std::size_t>(after - starts_.begin()) - 1;
  const double tau = std::min(t - starts_[k].time_s, primitives_[k].duration_s);
  return state_in_primitive(k, tau);
}

State Trajectory::state_in_primitive(std::size_t k, double tau_s) const {
  if (k >= primitives_.size()) {
    throw InputError("primitive index " + std::to_string(k) + " is out of range (trajectory has " +
                     std::to_string(primitives_.size()) + " primitives)");
  }
  const Primitive& p = primitives_[k];
  if (!(tau_s >= 0.0 && tau_s <= p.duration_s + kTimeSlack_s)) {
    throw InputError("time " + format(tau_s) + " s into primitive " + std::to_string(k) +
                     " is outside [0, " + format(p.duration_s) + "] s");
  }
  const double tau = std::min(tau_s, p.duration_s);
  const State& s0 = starts_[k];
  State s = s0;
  s.time_s = s0.time_s + tau;
  s.position_ned_m = s0.position_ned_m + primitive_displacement(p, s0.heading_rad, tau);
  s.heading_rad = wrap_pi(s0.heading_rad + p.turn_rate_radps * tau);
  const double ground_speed = p.ground_speed_mps();
  s.velocity_ned_mps = velocity_ned(ground_speed, s.heading_rad, p.climb_rate_mps);
  s.distance_m = s0.distance_m + ground_speed * tau;
  return s;
}

std::vector<State> Trajectory::sample_by_time(double step_s) const {
  require_positive(step_s, "sample_by_time step_s");
  const double total = duration_s();
  require_sample_count(total / step_s, "sample_by_time");
  std::vector<State> out;
  // Times i * step (not a running sum, which drifts) strictly before the end, then the end.
  for (std::size_t i = 0;; ++i) {
    const double t = static_cast<double>(i) * step_s;
    if (t >= total || (i > 0 && t >= total - kTimeSlack_s))
      break;
    out.push_back(state_at(t));
  }
  out.push_back(end());
  return out;
}

std::vector<State> Trajectory::sample_by_distance(double step_m) const {
  require_positive(step_m, "sample_by_distance step_m");
  const double total = length_m();
  require_sample_count(total / step_m, "sample_by_distance");
  std::vector<State> out{starts_.front()};
  std::size_t j = 1;  // next sample at distance j * step
  for (std::size_t k = 0; k < primitives_.size(); ++k) {
    const Primitive& p = primitives_[k];
    const double ground_speed = p.ground_speed_mps();
    if (ground_speed == 0.0) {
      // Hover or vertical flight covers no ground: its start and end are both kept because
      // they differ in time (and altitude), which time-weighted risk sums need.
      if (out.back().time_s < starts_[k].time_s)
        out.push_back(starts_[k]);
      out.push_back(starts_[k + 1]);
      continue;
    }
    const double d0 = starts_[k].distance_m;
    const double d1 = starts_[k + 1].distance_m;
    for (;; ++j) {
      const double d = static_cast<double>(j) * step_m;
      if (d > d1 || d >= total - kDistanceSlack_m)
        break;
      const double tau = std::min((d - d0) / ground_speed, p.duration_s);
      out.push_back(state_in_primitive(k, tau));
    }
  }
  if (out.back().time_s < duration_s())
    out.push_back(end());
  return out;
}

std::vector<Vec2> Trajectory::ground_track(double step_m) const {
  require_positive(step_m, "ground_track step_m");
  require_sample_count(length_m() / step_m + static_cast<double>(primitives_.size()),
                       "ground_track");
  std::vector<Vec2> out{starts_.front().position_ne()};
  std::size_t j = 1;
  for (std::size_t k = 0; k < primitives_.size(); ++k) {
    const double ground_speed = primitives_[k].ground_speed_mps();
    if (ground_speed == 0.0)
      continue;  // no ground motion: the point is already in the track
    const double d0 = starts_[k].distance_m;
    const double d1 = starts_[k + 1].distance_m;
    for (;; ++j) {
      const double d = static_cast<double>(j) * step_m;
      if (d >= d1 - kDistanceSlack_m)
        break;
      out.push_back(state_in_primitive(k, (d - d0) / ground_speed).position_ne());
    }
    out.push_back(starts_[k + 1].position_ne());
    // A sample that would fall on (or within rounding of) this end is the end point itself.
    while (static_cast<double>(j) * step_m <= d1 + kDistanceSlack_m)
      ++j;
  }
  return out;
}

namespace {

// Horizontal geometry of one waypoint leg.
struct Leg {
  double length_m = 0.0;  // horizontal length between the two waypoints
  double climb_m = 0.0;   // altitude gained (h = -down)
  double heading_rad = 0.0;
};

std::string waypoint_name(std::size_t i) {
  return "waypoint " + std::to_string(i);
}

std::vector<Leg> route_legs(const std::vector<Vec3>& wp) {
  std::vector<Leg> legs;
  for (std::size_t i = 0; i < wp.size(); ++i) {
    require_finite(wp[i].x(), waypoint_name(i) + " north_m");
    require_finite(wp[i].y(), waypoint_name(i) + " east_m");
    require_finite(wp[i].z(), waypoint_name(i) + " down_m");
    if (i == 0)
      continue;
    const Vec3 d = wp[i] - wp[i - 1];
    Leg leg{std::hypot(d.x(), d.y()), -d.z(), std::atan2(d.y(), d.x())};
    if (leg.length_m == 0.0) {
      throw InputError(leg.climb_m == 0.0
                           ? waypoint_name(i - 1) + " and " + waypoint_name(i) + " coincide"
                           : waypoint_name(i) + " is directly above or below " +
                                 waypoint_name(i - 1) +
                                 ": a fly-by route has no heading for a vertical leg");
    }
    legs.push_back(leg);
  }
  return legs;
}

// Signed heading change at each waypoint (0 at both ends) [rad].
std::vector<double> route_turns(const std::vector<Leg>& legs) {
  std::vector<double> turns(legs.size() + 1, 0.0);
  for (std::size_t i = 1; i < legs.size(); ++i) {
    turns[i] = wrap_pi(legs[i].heading_rad - legs[i - 1].heading_rad);
    // A reversal needs an infinite tangent distance R tan(pi/2).
    if (std::abs(turns[i]) >= kPi - 1e-9) {
      throw InputError(waypoint_name(i) + " reverses the route (heading change of 180 deg)");
    }
  }
  return turns;
}

// The straight part of leg i, from the end of the arc at waypoint i to the start of the arc at
// waypoint i + 1, flown at constant climb angle so that it carries the whole altitude change.
void append_straight(std::size_t i, const Leg& leg, double tangent_start_m, double tangent_end_m,
                     double airspeed_mps, std::vector<Primitive>& out) {
  const double straight_m = leg.length_m - tangent_start_m - tangent_end_m;
  // Rounding of the tangent distances; a straight this short is taken as zero length.
  const double slack_m = 1e-9 * std::max(1.0, leg.length_m);
  if (straight_m < -slack_m) {
    std::ostringstream msg;
    msg << "leg from " << waypoint_name(i) << " to " << waypoint_name(i + 1) << " is "
        << leg.length_m << " m long, shorter than the " << tangent_start_m + tangent_end_m
        << " m its fly-by arcs need (turn radius from airspeed / turn rate)";
    throw InputError(msg.str());
  }
  if (straight_m <= slack_m) {
    if (leg.climb_m != 0.0) {
      throw InputError("leg from " + waypoint_name(i) + " to " + waypoint_name(i + 1) +
                       " has no straight part left to carry its altitude change of " +
                       format(leg.climb_m) + " m");
    }
    return;
  }
  const double gamma = std::atan2(leg.climb_m, straight_m);
  out.push_back({airspeed_mps, airspeed_mps * std::sin(gamma), 0.0,
                 straight_m / (airspeed_mps * std::cos(gamma))});
}

}  // namespace

Trajectory trajectory_from_waypoints(const std::vector<Vec3>& waypoints_ned_m,
                                     const WaypointOptions& options) {
  require_positive(options.airspeed_mps, "waypoint options airspeed_mps");
  require_positive(options.turn_rate_radps, "waypoint options turn_rate_radps");
  if (waypoints_ned_m.size() < 2) {
    throw InputError("a waypoint route needs at least 2 waypoints, got " +
                     std::to_string(waypoints_ned_m.size()));
  }
  const std::vector<Leg> legs = route_legs(waypoints_ned_m);
  const std::vector<double> turns = route_turns(legs);
  const double radius_m = options.airspeed_mps / options.turn_rate_radps;  // level arcs
  std::vector<double> tangent_m(turns.size());
  for (std::size_t i = 0; i < turns.size(); ++i) {
    tangent_m[i] = radius_m * std::tan(0.5 * std::abs(turns[i]));
  }
  std::vector<Primitive> primitives;
  for (std::size_t i = 0; i < legs.size(); ++i) {
    if (i > 0 && turns[i] != 0.0) {
      primitives.push_back({options.airspeed_mps, 0.0,
                            std::copysign(options.turn_rate_radps, turns[i]),
                            std::abs(turns[i]) / options.turn_rate_radps});
    }
    append_straight(i, legs[i], tangent_m[i], tangent_m[i + 1], options.airspeed_mps, primitives);
  }
  return Trajectory({waypoints_ned_m.front(), legs.front().heading_rad}, std::move(primitives));
}

}  // namespace riskplan
