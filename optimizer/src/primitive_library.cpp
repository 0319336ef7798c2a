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

// The largest level turn rate in [0, hi] that is feasible, by bisection (feasibility falls with
// the turn rate: load factor, lift coefficient and induced power all grow with it).
double max_turn_rate(double v, const Vehicle& vehicle, double alt_msl, double g, double hi) {
  auto ok = [&](double w) { return feasible({v, 0.0, w, 1.0}, vehicle, alt_msl, g); };
  if (ok(hi))
    return hi;
  double lo = 0.0;
  for (int i = 0; i < 60; ++i) {
    const double mid = 0.5 * (lo + hi);
    (ok(mid) ? lo : hi) = mid;
  }
  return lo;
}

struct TurnSolution {
  double before_m = 0.0;
  double after_m = 0.0;
  int d_north = 0;
  int d_east = 0;
};

// Straight lengths a, b >= 0 with a u0 + arc + b u1 on the lattice point that makes a + b
// smallest (ties: smallest |d_north|, then |d_east|, then lexicographic, for determinism).
std::optional<TurnSolution> solve_turn(const Vec2& arc, double chi0, double chi1, double spacing) {
  const Vec2 u0(std::cos(chi0), std::sin(chi0));
  const Vec2 u1(std::cos(chi1), std::sin(chi1));
  const double det = u0.x() * u1.y() - u0.y() * u1.x();
  if (std::abs(det) < 1e-12)
    return std::nullopt;
  const int box = static_cast<int>(std::ceil(arc.norm() / spacing)) + 12;
  std::optional<TurnSolution> best;
  double best_len = std::numeric_limits<double>::infinity();
  for (int n = -box; n <= box; ++n) {
    for (int e = -box; e <= box; ++e) {
      const Vec2 r = Vec2(n * spacing, e * spacing) - arc;
      const double a = (r.x() * u1.y() - r.y() * u1.x()) / det;
      const double b = (u0.x() * r.y() - u0.y() * r.x()) / det;
      const double tol = 1e-9 * spacing;
      if (a < -tol || b < -tol)
        continue;
      const double len = std::max(a, 0.0) + std::max(b, 0.0);
      if (len < best_len - 1e-9 * spacing) {
        best_len = len;
        best = TurnSolution{std::max(a, 0.0), std::max(b, 0.0), n, e};
      }
    }
  }
  return best;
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
  (void)quadrant_offsets(headings);
  require_positive(lattice_spacing_m, w + "lattice_spacing_m");
  if (max_heading_steps < 1 || 2 * max_heading_steps >= headings) {
    throw InputError(w + "max_heading_steps must be >= 1 and < headings / 2, got " +
                     std::to_string(max_heading_steps));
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
  require_positive(hover_turn_rate_radps, w + "hover_turn_rate_radps");
  require_finite(reference_alt_msl_m, w + "reference_alt_msl_m");
  require_positive(gravity_mps2, w + "gravity_mps2");
}

PrimitiveLibrary::PrimitiveLibrary(const Vehicle& vehicle, const PrimitiveLibraryOptions& options)
    : options_(options) {
  options_.validate();
  vehicle.validate();
  airspeeds_ = options_.airspeeds_mps;
  if (airspeeds_.empty())
    airspeeds_.push_back(vehicle.cruise_speed_mps);
  offsets_ = all_offsets(options_.headings);
  for (auto [n, e] : offsets_)
    headings_rad_.push_back(std::atan2(static_cast<double>(e), static_cast<double>(n)));

  const unsigned nh = options_.headings;
  const unsigned nl = layer_count();
  const double s = options_.lattice_spacing_m;
  const double g = options_.gravity_mps2;
  const double ref = options_.reference_alt_msl_m;
  by_start_.assign(static_cast<std::size_t>(nh) * nl, {});

  auto add = [&](LatticeMove m, double alt_msl) {
    double margin = std::numeric_limits<double>::infinity();
    for (std::size_t i = 0; i < m.primitives.size(); ++i) {
      std::string reason;
      double pm = 0.0;
      if (!feasible(m.primitives[i], vehicle, alt_msl, g, &reason, &pm)) {
        notes_.push_back(std::string(to_string(m.kind)) + " from heading " +
                         std::to_string(m.start_heading) + " layer " +
                         std::to_string(m.start_layer) + " at " + fmt(m.airspeed_mps) +
                         " m/s left out: " + reason);
        return;
      }
      margin = std::min(margin, pm);
    }
    m.duration_s = sum_duration(m.primitives);
    m.ground_length_m = sum_ground(m.primitives);
    m.min_power_margin_w = margin;
    for (const auto& p : m.primitives)
      top_ground_speed_ = std::max(top_ground_speed_, p.ground_speed_mps());
    by_start_[static_cast<std::size_t>(m.start_layer) * nh + m.start_heading].push_back(
        moves_.size());
    moves_.push_back(std::move(m));
  };

  const double top_alt = ref + options_.altitude_layers_m.back();
  for (std::size_t vi = 0; vi < airspeeds_.size(); ++vi) {
    const double v = airspeeds_[vi];
    const double w_max = max_turn_rate(v, vehicle, top_alt, g,
                                       options_.max_turn_rate_radps / options_.turn_rate_fraction);
    const double w = std::min(options_.turn_rate_fraction * w_max, options_.max_turn_rate_radps);
    if (!(w > 0.0))
      notes_.push_back("turns at " + fmt(v) + " m/s left out: not even level flight is feasible");
    for (unsigned l = 0; l < nl; ++l) {
      const double h = options_.altitude_layers_m[l];
      for (unsigned k = 0; k < nh; ++k) {
        const auto [on, oe] = offsets_[k];
        const double step_len = s * std::hypot(on, oe);
        LatticeMove base;
        base.start_heading = k;
        base.end_heading = k;
        base.start_layer = l;
        base.end_layer = l;
        base.airspeed_mps = v;

        LatticeMove st = base;
        st.kind = MoveKind::straight;
        st.d_north = on;
        st.d_east = oe;
        st.primitives = {{v, 0.0, 0.0, step_len / v}};
        add(st, ref + h);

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
              const Primitive arc{v, 0.0, dir * w, std::abs(dchi) / w};
              const Vec3 d = primitive_displacement(arc, chi0, arc.duration_s);
              const auto sol = solve_turn(d.head<2>(), chi0, chi0 + dchi, s);
              if (!sol) {
                notes_.push_back("turn from heading " + std::to_string(k) + " by " +
                                 std::to_string(dir * static_cast<int>(steps)) + " steps at " +
                                 fmt(v) + " m/s left out: no lattice point found");
              } else {
                if (sol->before_m > kMinPieceM)
                  t.primitives.push_back({v, 0.0, 0.0, sol->before_m / v});
                t.primitives.push_back(arc);
                if (sol->after_m > kMinPieceM)
                  t.primitives.push_back({v, 0.0, 0.0, sol->after_m / v});
                t.d_north = sol->d_north;
                t.d_east = sol->d_east;
                add(t, ref + h);
              }
            }
            if (vi == 0 && vehicle.type == VehicleType::rotorcraft && options_.hover_turns) {
              LatticeMove ht = base;
              ht.kind = MoveKind::hover_turn;
              ht.end_heading = k1;
              ht.airspeed_mps = 0.0;
              const double wh = options_.hover_turn_rate_radps;
              ht.primitives = {{0.0, 0.0, dir * wh, std::abs(dchi) / wh}};
              add(ht, ref + h);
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
          for (unsigned n = 1; n <= options_.max_climb_steps && !done; ++n) {
            const double len = n * step_len;
            const double gamma = std::atan2(dh, len);
            if (std::abs(gamma) > options_.max_flight_path_angle_rad)
              continue;
            const Primitive p{v, v * std::sin(gamma), 0.0, std::hypot(len, dh) / v};
            if (!feasible(p, vehicle, ref + std::max(h, h + dh), g, &why))
              continue;
            c.primitives = {p};
            c.d_north = static_cast<int>(n) * on;
            c.d_east = static_cast<int>(n) * oe;
            add(c, ref + std::max(h, h + dh));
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

  for (unsigned l = 0; l < nl; ++l) {
    for (unsigned k = 0; k < nh; ++k) {
      if (by_start_[static_cast<std::size_t>(l) * nh + k].empty()) {
        std::string why;
        for (const auto& n : notes_)
          why += "; " + n;
        throw InputError("primitive library for vehicle '" + vehicle.name +
                         "': no feasible move from heading " + std::to_string(k) + " in layer " +
                         std::to_string(l) + why);
      }
    }
  }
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

std::span<const std::size_t> PrimitiveLibrary::moves_from(unsigned heading, unsigned layer) const {
  if (heading >= heading_count() || layer >= layer_count()) {
    throw InputError("moves_from: heading " + std::to_string(heading) + " / layer " +
                     std::to_string(layer) + " out of range");
  }
  return by_start_[static_cast<std::size_t>(layer) * heading_count() + heading];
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
  for (std::size_t l = 0; l < std::min<std::size_t>(2, layer_count()); ++l) {
    for (std::size_t i : moves_from(0, static_cast<unsigned>(l))) {
      const LatticeMove& m = moves_[i];
      if (l > 0 && m.kind != MoveKind::descent)
        continue;
      const double dchi = wrap_pi(headings_rad_[m.end_heading] - headings_rad_[m.start_heading]);
      std::snprintf(line, sizeof line,
                    "%-10s %6.2f %7.2f %6d %6d %2u->%-2u %3zu %8.3f %8.3f %9.1f\n",
                    std::string(to_string(m.kind)).c_str(), m.airspeed_mps, dchi * kDeg, m.d_north,
                    m.d_east, m.start_layer, m.end_layer, m.primitives.size(), m.duration_s,
                    m.ground_length_m, m.min_power_margin_w);
      o << line;
    }
  }
  o << "(moves from heading 0 in layer 0, and descents from layer 1; the rest are rotations)\n";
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
  o << "]\n  moves:\n";
  for (const auto& m : moves_) {
    o << "    - {kind: " << to_string(m.kind) << ", start_heading: " << m.start_heading
      << ", end_heading: " << m.end_heading << ", start_layer: " << m.start_layer
      << ", end_layer: " << m.end_layer << ", d_north: " << m.d_north << ", d_east: " << m.d_east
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
