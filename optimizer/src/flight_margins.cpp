#include "riskplan/optimizer/flight_margins.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "riskplan/core/error.hpp"
#include "riskplan/primitives/feasibility.hpp"

namespace riskplan {
namespace {

constexpr double kDeg = 180.0 / 3.14159265358979323846;

double bank_deg(const Primitive& p, double g) {
  return std::atan(p.airspeed_mps * p.turn_rate_radps / g) * kDeg;
}

void tighten(double& margin, double value) {
  margin = std::min(margin, value);
}

void tighten(std::optional<double>& margin, double value) {
  margin = margin ? std::min(*margin, value) : value;
}

}  // namespace

FlightMargins flight_margins(const Trajectory& t, const Vehicle& vehicle,
                             const FlightLimits& limits, double vmin, double vmax,
                             double reference_alt_msl_m, double g) {
  limits.validate();
  if (t.size() == 0)
    throw InputError("flight margins: the trajectory has no primitives");
  constexpr double kInf = std::numeric_limits<double>::infinity();
  FlightMargins m;
  m.min_airspeed_mps = vmin;
  m.max_airspeed_mps = vmax;
  m.airspeed_low_margin_mps = kInf;
  m.airspeed_high_margin_mps = kInf;
  m.power_margin_w = kInf;
  m.duration_margin_s = kInf;
  const bool fixed = vehicle.type == VehicleType::fixed_wing;
  const auto feas = check_feasibility(t, vehicle, reference_alt_msl_m, g);
  const double usable_w = (1.0 - limits.power_reserve_fraction) * vehicle.max_power_w;
  const auto& ps = t.primitives();
  for (std::size_t i = 0; i < ps.size(); ++i) {
    const Primitive& p = ps[i];
    if (p.airspeed_mps > 0.0)
      tighten(m.airspeed_low_margin_mps, p.airspeed_mps - vmin);
    tighten(m.airspeed_high_margin_mps, vmax - p.airspeed_mps);
    tighten(m.power_margin_w, usable_w - feas[i].power_required_w);
    tighten(m.duration_margin_s, p.duration_s - limits.min_primitive_s);
    if (fixed)
      tighten(m.bank_margin_deg, limits.max_bank_deg - std::abs(bank_deg(p, g)));
    const double prev_bank = i == 0 ? 0.0 : bank_deg(ps[i - 1], g);
    const double prev_d = i == 0 ? p.duration_s : ps[i - 1].duration_s;
    tighten(m.roll_margin_deg,
            limits.max_roll_rate_deg_s * roll_transition_s(prev_d, p.duration_s) -
                std::abs(bank_deg(p, g) - prev_bank));
    if (i > 0) {
      tighten(m.accel_margin_mps, limits.max_accel_mps2 * std::min(prev_d, p.duration_s) -
                                      std::abs(p.airspeed_mps - ps[i - 1].airspeed_mps));
    }
  }
  // Relative margins name the tightest limit; rounding (kLimitRoundingRelative of the limit)
  // counts as within.
  struct Entry {
    const char* name;
    std::optional<double> margin;
    double scale;
  };
  const Entry entries[] = {
      {"min_airspeed_mps", m.airspeed_low_margin_mps, std::max(vmin, 1.0)},
      {"max_airspeed_mps", m.airspeed_high_margin_mps, std::max(vmax, 1.0)},
      {"power_reserve_fraction", m.power_margin_w, vehicle.max_power_w},
      {"max_bank_deg", m.bank_margin_deg, limits.max_bank_deg},
      {"max_roll_rate_deg_s", m.roll_margin_deg, limits.max_roll_rate_deg_s},
      {"max_accel_mps2", m.accel_margin_mps, limits.max_accel_mps2},
      {"min_primitive_s", m.duration_margin_s, limits.min_primitive_s},
  };
  m.within = true;
  double tightest = kInf;
  for (const Entry& e : entries) {
    if (!e.margin)
      continue;
    const double rel = *e.margin / e.scale;
    if (rel < -kLimitRoundingRelative)
      m.within = false;
    if (rel < tightest) {
      tightest = rel;
      m.tightest = e.name;
    }
  }
  return m;
}

}  // namespace riskplan
