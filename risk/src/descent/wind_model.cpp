#include "riskplan/risk/descent/wind_model.hpp"

#include <algorithm>
#include <cmath>
#include <string>

#include "riskplan/core/error.hpp"
#include "riskplan/risk/descent/quadrature.hpp"

namespace riskplan {

void WindDirectionHistogram::validate() const {
  if (weights.empty())
    throw InputError("wind direction histogram has no sectors");
  double total = 0.0;
  for (std::size_t i = 0; i < weights.size(); ++i) {
    require_non_negative(weights[i], "wind direction histogram sector " + std::to_string(i));
    total += weights[i];
  }
  if (!(total > 0.0))
    throw InputError("wind direction histogram weights are all zero");
}

WindModel::WindModel(const Distribution& speed_mps, const Distribution& from_rad)
    : speed_(speed_mps), from_(from_rad) {
  speed_.validate("wind speed_mps");
  from_.validate("wind from_rad");
}

WindModel::WindModel(const Distribution& speed_mps, const WindDirectionHistogram& from_histogram)
    : speed_(speed_mps), histogram_(from_histogram) {
  speed_.validate("wind speed_mps");
  histogram_->validate();
}

WindModel WindModel::from_wind(const Wind& wind) {
  wind.validate();
  const Distribution speed = wind.speed_std_mps > 0.0
                                 ? Distribution::normal(wind.speed_mps, wind.speed_std_mps)
                                 : Distribution::fixed(wind.speed_mps);
  const Distribution from = wind.from_std_rad > 0.0
                                ? Distribution::normal(wind.from_rad, wind.from_std_rad)
                                : Distribution::fixed(wind.from_rad);
  return WindModel(speed, from);
}

bool WindModel::is_calm() const {
  return speed_.kind == Distribution::Kind::fixed && speed_.a == 0.0;
}

namespace {

double sector_width(const WindDirectionHistogram& h) {
  return 2.0 * kPi / static_cast<double>(h.weights.size());
}

}  // namespace

Vec2 WindModel::mean_velocity_ne() const {
  double from = from_.mean();
  if (histogram_) {
    double s = 0.0, c = 0.0;
    const double width = sector_width(*histogram_);
    for (std::size_t i = 0; i < histogram_->weights.size(); ++i) {
      s += histogram_->weights[i] * std::sin(width * i);
      c += histogram_->weights[i] * std::cos(width * i);
    }
    if (std::hypot(s, c) < 1e-12)
      return Vec2::Zero();
    from = std::atan2(s, c);
  } else if (from_.kind == Distribution::Kind::uniform && from_.b - from_.a >= 2.0 * kPi) {
    return Vec2::Zero();
  }
  return wind_velocity_ne(from, speed_.mean());
}

std::optional<Vec2> WindModel::sample(Rng& rng) const {
  const double speed = speed_.sample(rng);
  double from = 0.0;
  if (histogram_) {
    double total = 0.0;
    for (double w : histogram_->weights)
      total += w;
    double u = rng.uniform() * total;
    std::size_t sector = 0;
    while (sector + 1 < histogram_->weights.size() && u >= histogram_->weights[sector]) {
      u -= histogram_->weights[sector];
      ++sector;
    }
    const double width = sector_width(*histogram_);
    from = width * (static_cast<double>(sector) + rng.uniform() - 0.5);
  } else {
    from = from_.sample(rng);
  }
  if (speed < 0.0)
    return std::nullopt;
  return wind_velocity_ne(from, speed);
}

WindNodes WindModel::nodes(std::size_t n_speed, std::size_t n_direction) const {
  if (n_speed == 0 || n_direction == 0)
    throw InputError("wind quadrature needs >= 1 node per axis");
  const ConditionedNodes speeds = quadrature_nodes_above(speed_, n_speed, 0.0);
  if (speeds.nodes.empty()) {
    throw InputError("wind speed distribution " + speed_.to_string() +
                     " has no probability at non-negative speeds");
  }
  std::vector<WeightedValue> directions;
  if (histogram_) {
    const auto& w = histogram_->weights;
    double total = 0.0;
    for (double x : w)
      total += x;
    const std::size_t per_sector = std::max<std::size_t>(1, n_direction / w.size());
    const double width = sector_width(*histogram_);
    for (std::size_t i = 0; i < w.size(); ++i) {
      if (w[i] == 0.0)
        continue;
      for (std::size_t k = 0; k < per_sector; ++k) {
        const double offset = (static_cast<double>(k) + 0.5) / per_sector - 0.5;
        directions.push_back({width * (static_cast<double>(i) + offset),
                              w[i] / total / static_cast<double>(per_sector)});
      }
    }
  } else {
    directions = quadrature_nodes(from_, n_direction);
  }
  WindNodes out;
  out.rejected_weight = speeds.rejected;
  for (const auto& s : speeds.nodes) {
    for (const auto& d : directions) {
      out.nodes.push_back({wind_velocity_ne(d.value, s.value), s.weight * d.weight});
    }
  }
  return out;
}

double WindModel::speed_span(std::size_t n) const {
  const ConditionedNodes speeds = quadrature_nodes_above(speed_, n, 0.0);
  return speeds.nodes.empty() ? 0.0 : speeds.nodes.back().value - speeds.nodes.front().value;
}

double WindModel::direction_span(std::size_t n) const {
  if (histogram_)
    return 2.0 * kPi;
  return std::min(2.0 * kPi, quadrature_span(from_, n));
}

double WindModel::max_speed(std::size_t n) const {
  const ConditionedNodes speeds = quadrature_nodes_above(speed_, n, 0.0);
  return speeds.nodes.empty() ? 0.0 : speeds.nodes.back().value;
}

}  // namespace riskplan
