#include "riskplan/risk/evaluators/map_evaluator.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <string>

#include "riskplan/core/error.hpp"
#include "riskplan/core/format.hpp"

namespace riskplan {

void MapEvaluatorOptions::validate() const {
  require_positive(max_step_s, "map evaluator max_step_s");
}

RiskMapEvaluator::RiskMapEvaluator(const RiskMap& map, const MapEvaluatorOptions& options)
    : RiskMapEvaluator(map.total_per_h, map.blocked, options) {
  for (const EventMap& e : map.events) {
    events_.push_back(e.risk_per_h);
    rates_per_h_.push_back(e.rate_per_h);
    // A map assembled without lost-mass grids knows no lost mass, as one built from a total.
    if (e.lost_mass.empty()) {
      lost_.emplace_back(total_.geometry(), 0.0);
      continue;
    }
    if (!e.lost_mass.geometry().same_as(total_.geometry())) {
      throw InputError("lost-mass grid of the " + std::string(to_string(e.event)) + " map " +
                       e.lost_mass.geometry().describe() + " does not match the risk map " +
                       total_.geometry().describe());
    }
    lost_.push_back(e.lost_mass);
  }
}

RiskMapEvaluator::RiskMapEvaluator(Grid<double> total_per_h, std::optional<Grid<double>> blocked,
                                   const MapEvaluatorOptions& options)
    : total_(std::move(total_per_h)), options_(options) {
  options_.validate();
  total_.geometry().validate();
  for (std::size_t i = 0; i < total_.size(); ++i) {
    const double v = total_.values()[i];
    if (!std::isfinite(v) || v < 0.0) {
      throw InputError("risk map for the map evaluator: cell (" +
                       std::to_string(i / total_.cols()) + ", " +
                       std::to_string(i % total_.cols()) + ") holds " + format_exact(v) +
                       "; it needs the unmasked map (finite, >= 0), not the -1 marks of eq 12");
    }
  }
  if (blocked) {
    if (!blocked->geometry().same_as(total_.geometry())) {
      throw InputError("blocked mask " + blocked->geometry().describe() +
                       " does not match the risk map " + total_.geometry().describe());
    }
    blocked_ = std::move(*blocked);
  } else {
    blocked_ = Grid<double>(total_.geometry(), 0.0);
  }
}

RiskResult RiskMapEvaluator::evaluate(const Trajectory& trajectory, const RiskScene&) const {
  return evaluate(trajectory);
}

RiskResult RiskMapEvaluator::evaluate(const Trajectory& trajectory) const {
  const auto t0 = std::chrono::steady_clock::now();
  RiskResult out;
  out.method = name();
  out.duration_s = trajectory.duration_s();
  const GridGeometry& g = total_.geometry();
  std::vector<double> event_sums(events_.size(), 0.0);
  std::vector<double> lost_sums(events_.size(), 0.0);  // lost mass x time [s]
  double rate_total = 0.0;
  for (double r : rates_per_h_)
    rate_total += r;
  std::size_t samples = 0, blocked = 0;
  for (std::size_t k = 0; k < trajectory.size(); ++k) {
    const Primitive& p = trajectory.primitives()[k];
    PrimitiveRisk pr;
    pr.index = k;
    pr.duration_s = p.duration_s;
    // Midpoint rule on n equal steps: exact for a map that is constant along the primitive.
    const double ground_speed = std::sqrt(
        std::max(0.0, p.airspeed_mps * p.airspeed_mps - p.climb_rate_mps * p.climb_rate_mps));
    double step = options_.max_step_s;
    if (ground_speed > 0.0)
      step = std::min(step, 0.25 * g.cell_m / ground_speed);
    const auto n = static_cast<std::size_t>(std::max(1.0, std::ceil(p.duration_s / step)));
    const double dt = p.duration_s / static_cast<double>(n);
    double sum = 0.0, lost = 0.0;
    for (std::size_t i = 0; i < n; ++i) {
      const State s = trajectory.state_in_primitive(k, (static_cast<double>(i) + 0.5) * dt);
      const auto cell = g.cell_of(s.position_ne());
      if (!cell) {
        throw InputError("trajectory leaves the risk map at t = " + format_exact(s.time_s) +
                         " s (north " + std::to_string(s.position_ne().x()) + " m, east " +
                         std::to_string(s.position_ne().y()) + " m); map " + g.describe());
      }
      sum += total_[*cell] * dt / 3600.0;
      for (std::size_t e = 0; e < events_.size(); ++e) {
        event_sums[e] += events_[e][*cell] * dt / 3600.0;
        lost_sums[e] += lost_[e][*cell] * dt;
        if (rate_total > 0.0)
          lost += rates_per_h_[e] / rate_total * lost_[e][*cell] * dt;
      }
      ++samples;
      if (blocked_[*cell] > 0.5)
        ++blocked;
    }
    pr.fatalities_per_mission = sum;
    pr.fatalities_per_flight_hour = p.duration_s > 0.0 ? sum * 3600.0 / p.duration_s : 0.0;
    pr.lost_mass = p.duration_s > 0.0 ? lost / p.duration_s : 0.0;
    out.lost_mass += lost;
    out.fatalities_per_mission += sum;
    out.primitives.push_back(std::move(pr));
  }
  const double hours = out.duration_s / 3600.0;
  out.fatalities_per_flight_hour = hours > 0.0 ? out.fatalities_per_mission / hours : 0.0;
  for (std::size_t e = 0; e < events_.size(); ++e) {
    const std::string name(to_string(kMapEvents[e]));
    out.events_per_flight_hour[name] = hours > 0.0 ? event_sums[e] / hours : 0.0;
    out.lost_mass_by_event[name] = out.duration_s > 0.0 ? lost_sums[e] / out.duration_s : 0.0;
  }
  out.lost_mass = out.duration_s > 0.0 ? out.lost_mass / out.duration_s : 0.0;
  out.report = std::to_string(samples) + " map samples, " + std::to_string(blocked) +
               " of them in cells where 001 eq 12 forbids flight (no-fly or obstacle)";
  out.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return out;
}

}  // namespace riskplan
