#include "riskplan/optimizer/primitive_library.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <limits>
#include <sstream>

#include "riskplan/core/error.hpp"
#include "riskplan/core/format.hpp"
#include "riskplan/core/types.hpp"
#include "riskplan/primitives/feasibility.hpp"
#include "riskplan/primitives/trajectory.hpp"

namespace riskplan {
namespace {

constexpr double kDeg = 180.0 / kPi;
// Straight pieces shorter than this are dropped from a turn; the end then misses its lattice
// point by at most this much (far below any map cell).
constexpr double kMinPieceM = 1e-9;

std::string fmt(double v) {
  return format_exact(v);
}

// Offsets of the first quadrant (north, east), in clockwise heading order from north; the other
// quadrants are 90-degree rotations.
std::vector<std::pair<int, int>> quadrant_offsets(unsigned headings) {
  switch (headings) {
    case 4:
      return {{1, 0}};
    case 8:
      return {{1, 0}, {1, 1}};
    case 16:
      return {{1, 0}, {2, 1}, {1, 1}, {1, 2}};
    default:
      throw InputError("planning headings must be 4, 8 or 16, got " + std::to_string(headings));
  }
}

std::vector<std::pair<int, int>> all_offsets(unsigned headings) {
  auto q = quadrant_offsets(headings);
  std::vector<std::pair<int, int>> out;
  for (int turn = 0; turn < 4; ++turn) {
    for (auto [n, e] : q) {
      for (int r = 0; r < turn; ++r) {
        // A clockwise quarter turn maps north to east: (n, e) -> (-e, n).
        const int t = n;
        n = -e;
        e = t;
      }
      out.emplace_back(n, e);
    }
  }
  return out;
}

bool feasible(const Primitive& p, const Vehicle& vehicle, double alt_msl_m, double g,
              std::string* reason = nullptr, double* margin = nullptr) {
  FlightConditions c;
  c.altitude_msl_m = alt_msl_m;
  c.gravity_mps2 = g;
  const PrimitiveFeasibility f = check_feasibility(p, vehicle, c);
  if (reason != nullptr)
    *reason = f.reason;
  if (margin != nullptr)
    *margin = f.power_margin_w;
  return f.feasible;
}

// Straight lengths a, b with a u0 + arc + b u1 = r (u0, u1 unit vectors along chi0, chi1);
// std::nullopt when the headings are parallel.
std::optional<std::pair<double, double>> solve_pieces(const Vec2& r, const Vec2& arc, double chi0,
                                                      double chi1) {
  const Vec2 u0(std::cos(chi0), std::sin(chi0));
  const Vec2 u1(std::cos(chi1), std::sin(chi1));
  const double det = u0.x() * u1.y() - u0.y() * u1.x();
  if (std::abs(det) < 1e-12)
    return std::nullopt;
  const Vec2 d = r - arc;
  return std::pair{(d.x() * u1.y() - d.y() * u1.x()) / det,
                   (u0.x() * d.y() - u0.y() * d.x()) / det};
}

// A piece length is acceptable when it is (to rounding) zero and zero is allowed, or at least
// `min_m`; returns the length to fly (0 for a dropped piece) or std::nullopt.
std::optional<double> piece(double len, double min_m, bool zero_ok, double tol) {
  if (zero_ok && std::abs(len) <= tol)
    return 0.0;
  if (len >= min_m - tol && len > tol)
    return len;
  return std::nullopt;
}

struct TurnSolution {
  double before_m = 0.0;
  double after_m = 0.0;
  int d_north = 0;
  int d_east = 0;
};

// Straight lengths a, b with a u0 + arc + b u1 on the lattice point that makes a + b smallest,
// a = 0 or >= min_before, b >= min_after (ties: the first found in a fixed scan order, for
// determinism).
std::optional<TurnSolution> solve_turn(const Vec2& arc, double chi0, double chi1, double spacing,
                                       double min_before, double min_after) {
  const int box =
      static_cast<int>(std::ceil((arc.norm() + 2.0 * (min_before + min_after)) / spacing)) + 12;
  const double tol = 1e-9 * spacing;
  std::optional<TurnSolution> best;
  double best_len = std::numeric_limits<double>::infinity();
  for (int n = -box; n <= box; ++n) {
    for (int e = -box; e <= box; ++e) {
      const auto ab = solve_pieces(Vec2(n * spacing, e * spacing), arc, chi0, chi1);
      if (!ab)
        return std::nullopt;
      const auto a = piece(ab->first, min_before, true, tol);
      const auto b = piece(ab->second, min_after, false, tol);
      if (!a || !b)
        continue;
      const double len = *a + *b;
      if (len < best_len - tol) {
        best_len = len;
        best = TurnSolution{*a, *b, n, e};
      }
    }
  }
  return best;
}

// Level flight at v, turning at the bank `bank_rad`, needs this power fraction at most (the power
// reserve), at the air density of alt_msl; bisection finds the fastest such speed above `from`
// (power rises with speed above the minimum-power speed). Turning at the bank the moves use
// keeps the top airspeed one the lattice can also turn at.
double fastest_level_speed(const Vehicle& vehicle, double alt_msl, double g, double reserve,
                           double bank_rad, double from, double cap) {
  auto ok = [&](double v) {
    FlightConditions c{alt_msl, g};
    const PrimitiveFeasibility f =
        check_feasibility({v, 0.0, g * std::tan(bank_rad) / v, 1.0}, vehicle, c);
    return f.feasible && f.power_margin_w >= reserve * vehicle.max_power_w;
  };
  if (!ok(from))
    return from;
  if (ok(cap))
    return cap;
  double lo = from;
  double hi = cap;
  for (int i = 0; i < 60; ++i) {
    const double mid = 0.5 * (lo + hi);
    (ok(mid) ? lo : hi) = mid;
  }
  return lo;
}

double sum_duration(const std::vector<Primitive>& ps) {
  double t = 0.0;
  for (const auto& p : ps)
    t += p.duration_s;
  return t;
}

double sum_ground(const std::vector<Primitive>& ps) {
  double d = 0.0;
  for (const auto& p : ps)
    d += p.ground_length_m();
  return d;
}

std::string yaml_quote(const std::string& s) {
  std::string out = "\"";
  for (char c : s) {
    if (c == '"' || c == '\\')
      out += '\\';
    out += c;
  }
  return out + "\"";
}

}  // namespace

std::string_view to_string(MoveKind kind) {
  switch (kind) {
    case MoveKind::straight:
      return "straight";
    case MoveKind::turn:
      return "turn";
    case MoveKind::climb:
      return "climb";
    case MoveKind::descent:
      return "descent";
    case MoveKind::hover_turn:
      return "hover_turn";
    case MoveKind::speed_change:
      return "speed_change";
  }
  return "unknown";
}

void PrimitiveLibraryOptions::validate() const {
  const std::string w = "primitive library options: ";
  for (std::size_t i = 0; i < airspeeds_mps.size(); ++i)
    require_positive(airspeeds_mps[i], w + "airspeeds_mps[" + std::to_string(i) + "]");
  if (altitude_layers_m.empty())
    throw InputError(w + "altitude_layers_m must list at least one layer");
  for (std::size_t i = 0; i < altitude_layers_m.size(); ++i) {
    require_finite(altitude_layers_m[i], w + "altitude_layers_m[" + std::to_string(i) + "]");
    if (i > 0 && !(altitude_layers_m[i] > altitude_layers_m[i - 1])) {
      throw InputError(w + "altitude_layers_m must increase strictly, got " +
                       fmt(altitude_layers_m[i - 1]) + " then " + fmt(altitude_layers_m[i]));
    }
  }
  for (std::size_t i = 1; i < airspeeds_mps.size(); ++i) {
    if (!(airspeeds_mps[i] > airspeeds_mps[i - 1]))
      throw InputError(w + "airspeeds_mps must increase strictly, got " +
                       fmt(airspeeds_mps[i - 1]) + " then " + fmt(airspeeds_mps[i]));
  }
  if (airspeed_count < 1)
    throw InputError(w + "airspeed_count must be >= 1, got 0");
  limits.validate();
  (void)quadrant_offsets(headings);
  require_positive(lattice_spacing_m, w + "lattice_spacing_m");
  if (max_heading_steps != 0 && 2 * max_heading_steps >= headings) {
    throw InputError(w +
                     "max_heading_steps must be < headings / 2 = " + std::to_string(headings / 2) +
                     " (or 0: automatic), got " + std::to_string(max_heading_steps));
  }
  if (!(turn_rate_fraction > 0.0 && turn_rate_fraction <= 1.0))
    throw InputError(w + "turn_rate_fraction must be in (0, 1], got " + fmt(turn_rate_fraction));
  require_positive(max_turn_rate_radps, w + "max_turn_rate_radps");
  if (!(max_flight_path_angle_rad > 0.0 && max_flight_path_angle_rad < kPi / 2)) {
    throw InputError(w + "max_flight_path_angle_rad must be in (0, pi/2), got " +
                     fmt(max_flight_path_angle_rad));
  }
  if (max_climb_steps < 1)
    throw InputError(w + "max_climb_steps must be >= 1, got 0");
  require_non_negative(max_climb_rate_mps, w + "max_climb_rate_mps");
  require_positive(hover_turn_rate_radps, w + "hover_turn_rate_radps");
  require_finite(reference_alt_msl_m, w + "reference_alt_msl_m");
  require_positive(gravity_mps2, w + "gravity_mps2");
}

namespace {

// The airspeeds of the lattice: the options', checked against the band, or spread over it.
std::vector<double> lattice_airspeeds(const PrimitiveLibraryOptions& o, const Vehicle& vehicle,
                                      double lo, double hi) {
  const double tol = 1e-9 * std::max(1.0, hi);
  if (!o.airspeeds_mps.empty()) {
    for (double v : o.airspeeds_mps) {
      if (v < lo - tol || v > hi + tol) {
        throw InputError("planning airspeeds_mps: " + fmt(v) +
                         " m/s lies outside the airspeed band [" + fmt(lo) + ", " + fmt(hi) +
                         "] m/s (min_airspeed_mps / max_airspeed_mps, or the vehicle '" +
                         vehicle.name + "')");
      }
    }
    return o.airspeeds_mps;
  }
  const unsigned n = o.airspeed_count;
  if (n == 1) {
    const double c = vehicle.cruise_speed_mps;
    return {c >= lo && c <= hi && c > 0.0 ? c : 0.5 * (lo + hi)};
  }
  std::vector<double> out;
  for (unsigned i = 0; i < n; ++i) {
    // A rotorcraft's band starts at hover, which is no airspeed to fly straight moves at.
    out.push_back(lo > 0.0 ? lo + (hi - lo) * i / (n - 1) : hi * (i + 1) / n);
  }
  return out;
}

}  // namespace

std::optional<std::string> PrimitiveLibrary::primitive_violation(const Primitive& p,
                                                                 double alt_msl_m) const {
  const FlightLimits& lim = options_.limits;
  const double g = options_.gravity_mps2;
  std::string reason;
  double margin = 0.0;
  if (!feasible(p, vehicle_, alt_msl_m, g, &reason, &margin))
    return reason;
  const double reserve_w = lim.power_reserve_fraction * vehicle_.max_power_w;
  if (margin < reserve_w - 1e-9) {
    return "power required " + fmt(vehicle_.max_power_w - margin) + " W exceeds " +
           fmt(vehicle_.max_power_w - reserve_w) + " W (power_reserve_fraction " +
           fmt(lim.power_reserve_fraction) + ")";
  }
  if (p.duration_s < lim.min_primitive_s * (1.0 - kLimitRoundingRelative))
    return "duration " + fmt(p.duration_s) + " s is below min_primitive_s " +
           fmt(lim.min_primitive_s) + " s";
  const double climb = climb_rate_bound_mps(options_.max_climb_rate_mps, vehicle_.cruise_speed_mps);
  if (std::abs(p.climb_rate_mps) > climb * (1.0 + kLimitRoundingRelative))
    return "climb rate " + fmt(p.climb_rate_mps) + " m/s exceeds the bound " + fmt(climb) + " m/s";
  const double bank = std::abs(bank_angle_rad(p, g));
  if (bank > entry_bank_rad_ * (1.0 + 1e-9) + 1e-12) {
    return "bank " + fmt(bank * kDeg) + " deg exceeds " + fmt(entry_bank_rad_ * kDeg) +
           " deg (max_bank_deg " + fmt(lim.max_bank_deg) + ", max_roll_rate_deg_s " +
           fmt(lim.max_roll_rate_deg_s) + ")";
  }
  if (p.airspeed_mps > 0.0 &&
      (p.airspeed_mps < band_lo_ * (1.0 - 1e-9) || p.airspeed_mps > band_hi_ * (1.0 + 1e-9))) {
    return "airspeed " + fmt(p.airspeed_mps) + " m/s outside the band [" + fmt(band_lo_) + ", " +
           fmt(band_hi_) + "] m/s";
  }
  return std::nullopt;
}

PrimitiveLibrary::PrimitiveLibrary(const Vehicle& vehicle, const PrimitiveLibraryOptions& options)
    : options_(options), vehicle_(vehicle) {
  options_.validate();
  vehicle.validate();
  if (options_.max_heading_steps == 0)
    options_.max_heading_steps = std::min(2u, options_.headings / 2 - 1);
  const FlightLimits& lim = options_.limits;
  const double g = options_.gravity_mps2;
  const double ref = options_.reference_alt_msl_m;
  const double top_alt = ref + options_.altitude_layers_m.back();
  const bool fixed = vehicle.type == VehicleType::fixed_wing;

  // The roll into an arc from wings level happens within roll_transition_s of the neighbours,
  // each at least min_primitive_s long (flight_limits.hpp).
  const double roll_bank =
      lim.max_roll_rate_deg_s / kDeg * roll_transition_s(lim.min_primitive_s, lim.min_primitive_s);
  // A rotorcraft has no bank limit of its own; its bank stays short of 90 degrees (where
  // tan(bank) = V chidot / g has no solution) and the power limit bounds it further.
  entry_bank_rad_ = std::min(roll_bank, fixed ? lim.max_bank_deg / kDeg : 0.49 * kPi);

  // Airspeed band: the limits, or the vehicle's (missions/README.md).
  if (fixed) {
    const FixedWingParams& fw = vehicle.fixed_wing;
    const double rho = check_feasibility({vehicle.cruise_speed_mps, 0.0, 0.0, 1.0}, vehicle,
                                         FlightConditions{top_alt, g})
                           .air_density_kgpm3;
    const double stall = std::sqrt(2.0 * vehicle.weight_n(g) / (rho * fw.wing_area_m2 * fw.cl_max));
    band_lo_ = lim.min_airspeed_mps > 0.0 ? lim.min_airspeed_mps : 1.3 * stall;
  } else {
    band_lo_ = lim.min_airspeed_mps;
  }
  if (lim.max_airspeed_mps > 0.0) {
    band_hi_ = lim.max_airspeed_mps;
  } else {
    const double cap = fixed ? 4.0 * vehicle.cruise_speed_mps : vehicle.rotorcraft.max_speed_mps;
    const double from = std::max(band_lo_, std::min(vehicle.cruise_speed_mps, cap));
    band_hi_ = fastest_level_speed(vehicle, top_alt, g, lim.power_reserve_fraction, entry_bank_rad_,
                                   from, cap);
  }
  if (!(band_hi_ > band_lo_) &&
      !(band_hi_ == band_lo_ && options_.airspeed_count == 1 && options_.airspeeds_mps.empty())) {
    throw InputError(
        "primitive library for vehicle '" + vehicle.name + "': the airspeed band [" +
        fmt(band_lo_) + ", " + fmt(band_hi_) +
        "] m/s is empty (min_airspeed_mps / max_airspeed_mps, power_reserve_fraction " +
        fmt(lim.power_reserve_fraction) + ")");
  }
  // An airspeed the vehicle cannot hold in level flight within the limits is no state to be in.
  for (double v : lattice_airspeeds(options_, vehicle, band_lo_, band_hi_)) {
    const Primitive level{v, 0.0, 0.0, std::max(lim.min_primitive_s, 1.0)};
    if (auto why = primitive_violation(level, top_alt))
      notes_.push_back("airspeed " + fmt(v) + " m/s left out: " + *why);
    else
      airspeeds_.push_back(v);
  }
  if (airspeeds_.empty()) {
    std::string why;
    for (const auto& n : notes_)
      why += "; " + n;
    throw InputError("primitive library for vehicle '" + vehicle.name +
                     "': no flyable move from heading 0 in layer 0 at any airspeed" + why);
  }
  offsets_ = all_offsets(options_.headings);
  for (auto [n, e] : offsets_)
    headings_rad_.push_back(std::atan2(static_cast<double>(e), static_cast<double>(n)));

  const unsigned nh = options_.headings;
  const unsigned nl = layer_count();
  const unsigned nv = speed_count();
  const double s = options_.lattice_spacing_m;
  const double tmin = lim.min_primitive_s;
  by_start_.assign(static_cast<std::size_t>(nh) * nl * nv, {});

  auto add = [&](LatticeMove m, double alt_msl) {
    double margin = std::numeric_limits<double>::infinity();
    for (const Primitive& p : m.primitives) {
      if (auto why = primitive_violation(p, alt_msl)) {
        notes_.push_back(std::string(to_string(m.kind)) + " from heading " +
                         std::to_string(m.start_heading) + " layer " +
                         std::to_string(m.start_layer) + " at " + fmt(m.airspeed_mps) +
                         " m/s left out: " + *why);
        return;
      }
      std::string reason;
      double pm = 0.0;
      (void)feasible(p, vehicle, alt_msl, g, &reason, &pm);
      margin = std::min(margin, pm);
    }
    m.duration_s = sum_duration(m.primitives);
    m.ground_length_m = sum_ground(m.primitives);
    m.min_power_margin_w = margin;
    for (const auto& p : m.primitives)
      top_ground_speed_ = std::max(top_ground_speed_, p.ground_speed_mps());
    by_start_[(static_cast<std::size_t>(m.start_speed) * nl + m.start_layer) * nh + m.start_heading]
        .push_back(moves_.size());
    moves_.push_back(std::move(m));
  };

  for (unsigned vi = 0; vi < nv; ++vi) {
    const double v = airspeeds_[vi];
    double w = 0.0;
    {
      // Largest rate that keeps the vehicle limits and the power reserve, by bisection (all
      // of load factor, lift coefficient and induced power grow with the turn rate).
      const double hi = options_.max_turn_rate_radps / options_.turn_rate_fraction;
      auto ok = [&](double rate) {
        Primitive p{v, 0.0, rate, std::max(tmin, 1.0)};
        FlightConditions c{top_alt, g};
        const PrimitiveFeasibility f = check_feasibility(p, vehicle, c);
        return f.feasible && f.power_margin_w >= lim.power_reserve_fraction * vehicle.max_power_w;
      };
      double w_max = 0.0;
      if (ok(hi)) {
        w_max = hi;
      } else if (ok(0.0)) {
        double lo = 0.0, up = hi;
        for (int i = 0; i < 60; ++i) {
          const double mid = 0.5 * (lo + up);
          (ok(mid) ? lo : up) = mid;
        }
        w_max = lo;
      }
      w = std::min(options_.turn_rate_fraction * w_max, options_.max_turn_rate_radps);
      w = std::min(w, g * std::tan(entry_bank_rad_) / v);
    }
    // A turn radius beyond 40 lattice steps is no turn a lattice of this spacing can use (and
    // would make the lattice-point search below needlessly wide).
    if (w > 0.0 && v / w > 40.0 * s) {
      notes_.push_back("turns at " + fmt(v) + " m/s left out: the flyable turn radius " +
                       fmt(v / w) + " m exceeds 40 lattice steps");
      w = 0.0;
    } else if (!(w > 0.0)) {
      notes_.push_back("turns at " + fmt(v) + " m/s left out: not even level flight is flyable");
    }
    turn_rates_.push_back(w);
    const double lmin = v * tmin;
    for (unsigned l = 0; l < nl; ++l) {
      const double h = options_.altitude_layers_m[l];
      for (unsigned k = 0; k < nh; ++k) {
        const auto [on, oe] = offsets_[k];
        const double step_len = s * std::hypot(on, oe);
        const int n_min = std::max(1, static_cast<int>(std::ceil(lmin / step_len - 1e-9)));
        LatticeMove base;
        base.start_heading = k;
        base.end_heading = k;
        base.start_layer = l;
        base.end_layer = l;
        base.start_speed = vi;
        base.end_speed = vi;
        base.airspeed_mps = v;

        for (int n = n_min; n < 2 * n_min; ++n) {
          LatticeMove st = base;
          st.kind = MoveKind::straight;
          st.d_north = n * on;
          st.d_east = n * oe;
          st.primitives = {{v, 0.0, 0.0, n * step_len / v}};
          add(st, ref + h);
        }

        for (int dv : {-1, 1}) {
          if ((dv < 0 && vi == 0) || (dv > 0 && vi + 1 == nv))
            continue;
          const unsigned v1i = static_cast<unsigned>(static_cast<int>(vi) + dv);
          const double v1 = airspeeds_[v1i];
          const double step = lim.max_accel_mps2 * tmin;
          const int pieces =
              std::max(1, static_cast<int>(std::ceil(std::abs(v1 - v) / step - 1e-9)));
          LatticeMove sc = base;
          sc.kind = MoveKind::speed_change;
          sc.end_speed = v1i;
          double flown = 0.0;
          for (int j = 1; j < pieces; ++j) {
            const double vj = v + (v1 - v) * j / pieces;
            sc.primitives.push_back({vj, 0.0, 0.0, tmin});
            flown += vj * tmin;
          }
          const int n =
              std::max(1, static_cast<int>(std::ceil((flown + v1 * tmin) / step_len - 1e-9)));
          sc.primitives.push_back({v1, 0.0, 0.0, (n * step_len - flown) / v1});
          sc.d_north = n * on;
          sc.d_east = n * oe;
          add(sc, ref + h);
        }

        for (int dir : {-1, 1}) {
          for (unsigned steps = 1; steps <= options_.max_heading_steps; ++steps) {
            const unsigned k1 =
                (k + nh + static_cast<unsigned>(dir * static_cast<int>(steps))) % nh;
            const double chi0 = headings_rad_[k];
            const double dchi = wrap_pi(headings_rad_[k1] - chi0);
            if (w > 0.0) {
              LatticeMove t = base;
              t.kind = MoveKind::turn;
              t.end_heading = k1;
              const double wm = std::min(w, std::abs(dchi) / tmin);
              const Primitive arc{v, 0.0, dir * wm, std::abs(dchi) / wm};
              const Vec3 d = primitive_displacement(arc, chi0, arc.duration_s);
              const auto sol = solve_turn(d.head<2>(), chi0, chi0 + dchi, s, lmin, lmin);
              if (!sol) {
                notes_.push_back("turn from heading " + std::to_string(k) + " by " +
                                 std::to_string(dir * static_cast<int>(steps)) + " steps at " +
                                 fmt(v) + " m/s left out: no lattice point found");
              } else {
                if (sol->before_m > kMinPieceM)
                  t.primitives.push_back({v, 0.0, 0.0, sol->before_m / v});
                t.primitives.push_back(arc);
                t.primitives.push_back({v, 0.0, 0.0, sol->after_m / v});
                t.d_north = sol->d_north;
                t.d_east = sol->d_east;
                add(t, ref + h);
              }
            }
            if (vi == 0 && vehicle.type == VehicleType::rotorcraft && options_.hover_turns) {
              if (v > lim.max_accel_mps2 * tmin) {
                if (l == 0 && k == 0 && dir < 0 && steps == 1)
                  notes_.push_back("hover turns left out: the lowest airspeed " + fmt(v) +
                                   " m/s is more than one acceleration step from hover");
              } else {
                LatticeMove ht = base;
                ht.kind = MoveKind::hover_turn;
                ht.end_heading = k1;
                const double wh = std::min(options_.hover_turn_rate_radps, std::abs(dchi) / tmin);
                // Hover turn, then back to the state's airspeed for min_primitive_s: the move
                // ends, like every other, in straight flight at its airspeed.
                ht.primitives = {{0.0, 0.0, dir * wh, std::abs(dchi) / wh}};
                ht.primitives.push_back({v, 0.0, 0.0, 0.0});
                const auto [hn, he] = offsets_[k1];
                const double len1 = s * std::hypot(hn, he);
                const int n = std::max(1, static_cast<int>(std::ceil(lmin / len1 - 1e-9)));
                ht.primitives.back().duration_s = n * len1 / v;
                ht.d_north = n * hn;
                ht.d_east = n * he;
                add(ht, ref + h);
              }
            }
          }
        }

        for (int dl : {-1, 1}) {
          if ((dl < 0 && l == 0) || (dl > 0 && l + 1 == nl))
            continue;
          const unsigned l1 = static_cast<unsigned>(static_cast<int>(l) + dl);
          const double dh = options_.altitude_layers_m[l1] - h;
          LatticeMove c = base;
          c.kind = dl > 0 ? MoveKind::climb : MoveKind::descent;
          c.end_layer = l1;
          std::string why = "flight-path angle above " + fmt(options_.max_flight_path_angle_rad) +
                            " rad up to " + std::to_string(options_.max_climb_steps) + " steps";
          bool done = false;
          const double alt = ref + std::max(h, h + dh);
          for (unsigned n = 1; n <= options_.max_climb_steps && !done; ++n) {
            const double len = n * step_len;
            const double gamma = std::atan2(dh, len);
            if (std::abs(gamma) > options_.max_flight_path_angle_rad)
              continue;
            const Primitive p{v, v * std::sin(gamma), 0.0, std::hypot(len, dh) / v};
            if (auto bad = primitive_violation(p, alt)) {
              why = *bad;
              continue;
            }
            c.primitives = {p};
            c.d_north = static_cast<int>(n) * on;
            c.d_east = static_cast<int>(n) * oe;
            add(c, alt);
            done = true;
          }
          if (!done) {
            notes_.push_back(std::string(to_string(c.kind)) + " from heading " + std::to_string(k) +
                             " layer " + std::to_string(l) + " at " + fmt(v) +
                             " m/s left out: " + why);
          }
        }
      }
    }
  }

  for (unsigned vi = 0; vi < nv; ++vi) {
    for (unsigned l = 0; l < nl; ++l) {
      for (unsigned k = 0; k < nh; ++k) {
        if (!by_start_[(static_cast<std::size_t>(vi) * nl + l) * nh + k].empty())
          continue;
        std::string why;
        for (const auto& n : notes_)
          why += "; " + n;
        throw InputError("primitive library for vehicle '" + vehicle.name +
                         "': no flyable move from heading " + std::to_string(k) + " in layer " +
                         std::to_string(l) + " at " + fmt(airspeeds_[vi]) + " m/s" + why);
      }
    }
  }
}

unsigned PrimitiveLibrary::nearest_speed(double airspeed_mps) const {
  unsigned best = 0;
  for (unsigned i = 1; i < speed_count(); ++i) {
    if (std::abs(airspeeds_[i] - airspeed_mps) < std::abs(airspeeds_[best] - airspeed_mps))
      best = i;
  }
  return best;
}

double PrimitiveLibrary::turn_rate_radps(unsigned speed) const {
  if (speed >= speed_count())
    throw InputError("airspeed index " + std::to_string(speed) + " out of range (" +
                     std::to_string(speed_count()) + " airspeeds)");
  return turn_rates_[speed];
}

std::optional<LatticeConnector> PrimitiveLibrary::start_connector(double heading, unsigned layer,
                                                                  unsigned speed) const {
  require_finite(heading, "start heading_rad");
  const double v = airspeeds_.at(speed);
  const double w = turn_rate_radps(speed);
  const double tmin = options_.limits.min_primitive_s;
  const double alt = options_.reference_alt_msl_m + layer_altitude_m(layer);
  std::optional<LatticeConnector> best;
  // The nearest lattice heading on either side (an exact match needs no connector) is enough: a
  // farther one only adds turning. The headings are those of lattice directions (atan2 of whole
  // cell steps), so they are not evenly spaced: find the two, do not assume 2 pi / count.
  double left = -kPi - 1.0;
  double right = kPi + 1.0;
  for (unsigned k = 0; k < heading_count(); ++k) {
    const double dchi = wrap_pi(headings_rad_[k] - heading);
    if (dchi < 0.0)
      left = std::max(left, dchi);
    else
      right = std::min(right, dchi);
  }
  for (unsigned k = 0; k < heading_count(); ++k) {
    const double dchi = wrap_pi(headings_rad_[k] - heading);
    if ((dchi != left && dchi != right) || !(w > 0.0))
      continue;
    if (std::abs(dchi) <= 1e-12)
      continue;  // already on a lattice heading: no connector needed
    // The library's turn rate, or a gentler one: at the top airspeed a full-rate turn can need
    // more than the power reserve allows at a lower layer than the one the band was set at.
    const double w0 = std::min(w, std::abs(dchi) / tmin);
    for (double wm : {w0, 0.5 * w0, 0.25 * w0}) {
      const Primitive arc{v, 0.0, std::copysign(wm, dchi), std::abs(dchi) / wm};
      if (primitive_violation(arc, alt))
        continue;
      const Vec3 d = primitive_displacement(arc, heading, arc.duration_s);
      const auto sol =
          solve_turn(d.head<2>(), heading, headings_rad_[k], spacing_m(), v * tmin, v * tmin);
      if (!sol)
        continue;
      LatticeConnector c;
      c.end_heading = k;
      if (sol->before_m > kMinPieceM)
        c.primitives.push_back({v, 0.0, 0.0, sol->before_m / v});
      c.primitives.push_back(arc);
      c.primitives.push_back({v, 0.0, 0.0, sol->after_m / v});
      c.d_north = sol->d_north;
      c.d_east = sol->d_east;
      bool ok = true;
      for (const Primitive& p : c.primitives)
        ok = ok && !primitive_violation(p, alt);
      if (!ok)
        continue;
      c.duration_s = sum_duration(c.primitives);
      c.length_m = sum_ground(c.primitives);
      if (!best || c.length_m < best->length_m - 1e-9)
        best = std::move(c);
      break;
    }
  }
  return best;
}

std::optional<LatticeConnector> PrimitiveLibrary::goal_connector(
    unsigned heading, unsigned layer, unsigned speed, const Vec2& target, double target_heading,
    std::optional<double> heading_tolerance) const {
  const double v = airspeeds_.at(speed);
  const double w = turn_rate_radps(speed);
  const double tmin = options_.limits.min_primitive_s;
  const double lmin = v * tmin;
  const double tol = 1e-9 * spacing_m();
  const double alt = options_.reference_alt_msl_m + layer_altitude_m(layer);
  const double chi0 = heading_rad(heading);
  std::optional<LatticeConnector> best;
  auto consider = [&](std::vector<Primitive> prims) {
    for (const Primitive& p : prims) {
      if (primitive_violation(p, alt))
        return;
    }
    LatticeConnector c;
    c.primitives = std::move(prims);
    c.duration_s = sum_duration(c.primitives);
    c.length_m = sum_ground(c.primitives);
    if (!best || c.length_m < best->length_m - 1e-9)
      best = std::move(c);
  };
  // Straight on: the target lies ahead on the heading.
  const Vec2 u0(std::cos(chi0), std::sin(chi0));
  const double ahead = target.dot(u0);
  const double side = u0.x() * target.y() - u0.y() * target.x();
  const bool heading_ok =
      !heading_tolerance || std::abs(wrap_pi(chi0 - target_heading)) <= *heading_tolerance + 1e-12;
  if (heading_ok && std::abs(side) <= tol && ahead >= lmin - tol)
    consider({{v, 0.0, 0.0, ahead / v}});
  if (!(w > 0.0))
    return best;
  // One arc to an end heading: the goal heading, and (with a tolerance) its two ends and the
  // bearing of the target, each with straights before and after.
  std::vector<double> ends;
  if (heading_tolerance) {
    ends = {target_heading, target_heading - *heading_tolerance,
            target_heading + *heading_tolerance};
  } else {
    ends = {target_heading};
  }
  ends.push_back(std::atan2(target.y(), target.x()));
  for (double chi1 : ends) {
    if (heading_tolerance && std::abs(wrap_pi(chi1 - target_heading)) > *heading_tolerance + 1e-12)
      continue;
    const double dchi = wrap_pi(chi1 - chi0);
    if (std::abs(dchi) < 1e-9)
      continue;
    for (double rate : {w, std::abs(dchi) / tmin}) {
      const double wm = std::min(w, rate);
      const Primitive arc{v, 0.0, std::copysign(wm, dchi), std::abs(dchi) / wm};
      const Vec3 d = primitive_displacement(arc, chi0, arc.duration_s);
      const auto ab = solve_pieces(target, d.head<2>(), chi0, chi0 + dchi);
      if (!ab)
        continue;
      const auto a = piece(ab->first, lmin, true, tol);
      const auto b = piece(ab->second, lmin, true, tol);
      if (!a || !b)
        continue;
      std::vector<Primitive> prims;
      if (*a > 0.0)
        prims.push_back({v, 0.0, 0.0, *a / v});
      prims.push_back(arc);
      if (*b > 0.0)
        prims.push_back({v, 0.0, 0.0, *b / v});
      consider(std::move(prims));
    }
  }
  return best;
}

double PrimitiveLibrary::heading_rad(unsigned k) const {
  if (k >= headings_rad_.size())
    throw InputError("heading index " + std::to_string(k) + " out of range (" +
                     std::to_string(headings_rad_.size()) + " headings)");
  return headings_rad_[k];
}

std::pair<int, int> PrimitiveLibrary::heading_offset(unsigned k) const {
  (void)heading_rad(k);
  return offsets_[k];
}

unsigned PrimitiveLibrary::nearest_heading(double heading) const {
  require_finite(heading, "heading_rad");
  unsigned best = 0;
  double best_d = std::numeric_limits<double>::infinity();
  for (unsigned k = 0; k < headings_rad_.size(); ++k) {
    const double d = std::abs(wrap_pi(heading - headings_rad_[k]));
    if (d < best_d) {
      best_d = d;
      best = k;
    }
  }
  return best;
}

std::optional<unsigned> PrimitiveLibrary::heading_index(double heading, double tol) const {
  if (!std::isfinite(heading))
    return std::nullopt;
  const unsigned k = nearest_heading(heading);
  if (std::abs(wrap_pi(heading - headings_rad_[k])) <= tol)
    return k;
  return std::nullopt;
}

double PrimitiveLibrary::layer_altitude_m(unsigned l) const {
  if (l >= layer_count())
    throw InputError("layer index " + std::to_string(l) + " out of range (" +
                     std::to_string(layer_count()) + " layers)");
  return options_.altitude_layers_m[l];
}

std::optional<unsigned> PrimitiveLibrary::layer_index(double altitude_m, double tol) const {
  for (unsigned l = 0; l < layer_count(); ++l) {
    if (std::abs(altitude_m - options_.altitude_layers_m[l]) <= tol)
      return l;
  }
  return std::nullopt;
}

std::span<const std::size_t> PrimitiveLibrary::moves_from(unsigned heading, unsigned layer,
                                                          unsigned speed) const {
  if (heading >= heading_count() || layer >= layer_count() || speed >= speed_count()) {
    throw InputError("moves_from: heading " + std::to_string(heading) + " / layer " +
                     std::to_string(layer) + " / airspeed " + std::to_string(speed) +
                     " out of range");
  }
  return by_start_[(static_cast<std::size_t>(speed) * layer_count() + layer) * heading_count() +
                   heading];
}

std::string PrimitiveLibrary::table() const {
  std::ostringstream o;
  o << "primitive library: " << moves_.size() << " moves, " << heading_count() << " headings, "
    << layer_count() << " layers, spacing " << fmt(spacing_m()) << " m, airspeeds";
  for (double v : airspeeds_)
    o << ' ' << fmt(v);
  o << " m/s\n";
  char line[200];
  std::snprintf(line, sizeof line, "%-10s %6s %7s %6s %6s %5s %4s %8s %8s %9s\n", "kind", "V_mps",
                "dchi_deg", "d_n", "d_e", "layer", "segs", "time_s", "length_m", "margin_W");
  o << line;
  for (unsigned sp = 0; sp < speed_count(); ++sp) {
    for (std::size_t l = 0; l < std::min<std::size_t>(2, layer_count()); ++l) {
      for (std::size_t i : moves_from(0, static_cast<unsigned>(l), sp)) {
        const LatticeMove& m = moves_[i];
        if (l > 0 && m.kind != MoveKind::descent)
          continue;
        const double dchi = wrap_pi(headings_rad_[m.end_heading] - headings_rad_[m.start_heading]);
        std::snprintf(line, sizeof line,
                      "%-10s %6.2f %7.2f %6d %6d %2u->%-2u %3zu %8.3f %8.3f %9.1f\n",
                      std::string(to_string(m.kind)).c_str(), m.airspeed_mps, dchi * kDeg,
                      m.d_north, m.d_east, m.start_layer, m.end_layer, m.primitives.size(),
                      m.duration_s, m.ground_length_m, m.min_power_margin_w);
        o << line;
      }
    }
  }
  o << "(moves from heading 0 in layer 0 at each airspeed, and descents from layer 1; the rest "
       "are rotations)\n";
  if (!notes_.empty())
    o << notes_.size() << " moves left out (see notes)\n";
  return o.str();
}

std::string PrimitiveLibrary::to_yaml() const {
  std::ostringstream o;
  o << "primitive_library:\n";
  o << "  headings: " << heading_count() << "\n";
  o << "  heading_deg: [";
  for (std::size_t k = 0; k < headings_rad_.size(); ++k)
    o << (k ? ", " : "") << fmt(headings_rad_[k] * kDeg);
  o << "]\n  lattice_spacing_m: " << fmt(spacing_m()) << "\n  altitude_layers_m: [";
  for (std::size_t l = 0; l < layer_count(); ++l)
    o << (l ? ", " : "") << fmt(options_.altitude_layers_m[l]);
  o << "]\n  airspeeds_mps: [";
  for (std::size_t i = 0; i < airspeeds_.size(); ++i)
    o << (i ? ", " : "") << fmt(airspeeds_[i]);
  o << "]\n  airspeed_band_mps: [" << fmt(band_lo_) << ", " << fmt(band_hi_) << "]\n  moves:\n";
  for (const auto& m : moves_) {
    o << "    - {kind: " << to_string(m.kind) << ", start_heading: " << m.start_heading
      << ", end_heading: " << m.end_heading << ", start_layer: " << m.start_layer
      << ", end_layer: " << m.end_layer << ", start_speed: " << m.start_speed
      << ", end_speed: " << m.end_speed << ", d_north: " << m.d_north << ", d_east: " << m.d_east
      << ", airspeed_mps: " << fmt(m.airspeed_mps) << ", duration_s: " << fmt(m.duration_s)
      << ", ground_length_m: " << fmt(m.ground_length_m) << ",\n       primitives: [";
    for (std::size_t i = 0; i < m.primitives.size(); ++i) {
      const Primitive& p = m.primitives[i];
      o << (i ? ", " : "") << "{airspeed_mps: " << fmt(p.airspeed_mps)
        << ", climb_rate_mps: " << fmt(p.climb_rate_mps)
        << ", turn_rate_radps: " << fmt(p.turn_rate_radps) << ", duration_s: " << fmt(p.duration_s)
        << "}";
    }
    o << "]}\n";
  }
  o << "  notes: [";
  for (std::size_t i = 0; i < notes_.size(); ++i)
    o << (i ? ", " : "") << yaml_quote(notes_[i]);
  o << "]\n";
  return o.str();
}

}  // namespace riskplan
