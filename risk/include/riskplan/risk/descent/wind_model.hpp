#pragma once
// The uncertain wind of 003 IV-A and 004 2.3 as a distribution of the horizontal air velocity:
// speed and direction independent, direction normal, uniform or an empirical histogram (003
// Fig. 6). Directions are meteorological (where the wind comes FROM, clockwise from north, as in
// mission files); core/wind.hpp's wind_velocity_ne is the one conversion to a velocity, so a wind
// from the north moves impacts south.

#include <cstddef>
#include <optional>
#include <vector>

#include "riskplan/core/random.hpp"
#include "riskplan/core/types.hpp"
#include "riskplan/core/wind.hpp"

namespace riskplan {

/// Relative frequency of the wind direction in equal sectors (003 Fig. 6). Sector i covers
/// from-directions [(i - 1/2), (i + 1/2)] * 2 pi / n, clockwise from north.
struct WindDirectionHistogram {
  std::vector<double> weights;  ///< >= 0, finite, at least one > 0
  /// Throws InputError naming the sector for a bad weight or an empty/all-zero histogram.
  void validate() const;
};

/// A velocity with its probability weight.
struct WindNode {
  Vec2 velocity_ne = Vec2::Zero();  ///< air velocity (north, east) [m/s]
  double weight = 0.0;
};

/// Quadrature nodes of a WindModel; weights of the kept nodes sum to 1 (conditioned on a
/// non-negative speed), rejected_weight is the probability of a negative speed draw.
struct WindNodes {
  std::vector<WindNode> nodes;
  double rejected_weight = 0.0;
};

/// Distribution of the wind velocity. The default is calm air.
class WindModel {
 public:
  /// Calm air.
  WindModel() = default;
  /// Speed [m/s] and from-direction [rad] distributions. Throws InputError when invalid.
  WindModel(const Distribution& speed_mps, const Distribution& from_rad);
  /// Speed distribution and an empirical direction histogram. Throws InputError when invalid.
  WindModel(const Distribution& speed_mps, const WindDirectionHistogram& from_histogram);
  /// Normal speed and direction from a mission Wind (a zero standard deviation is fixed).
  static WindModel from_wind(const Wind& wind);

  const Distribution& speed() const { return speed_; }
  const Distribution& from_direction() const { return from_; }
  const std::optional<WindDirectionHistogram>& histogram() const { return histogram_; }
  /// True when the speed is exactly zero.
  bool is_calm() const;
  /// Mean speed along the mean (circular mean for a histogram) direction [m/s]; (0, 0) for a
  /// uniform direction. Used where a model takes one wind (004 eq 3).
  Vec2 mean_velocity_ne() const;
  /// One draw, or std::nullopt when the speed draw is negative (the caller counts rejections).
  std::optional<Vec2> sample(Rng& rng) const;
  /// n_speed x n_direction quadrature nodes (a fixed speed or direction gets one node; a
  /// histogram gets at least one node per non-empty sector). Throws InputError for a zero count.
  WindNodes nodes(std::size_t n_speed, std::size_t n_direction) const;
  /// Spread of the speed nodes and of the direction nodes [m/s, rad] for n nodes each (0 when
  /// fixed), and the largest node speed: what a kernel needs to choose node counts and extents.
  double speed_span(std::size_t n) const;
  double direction_span(std::size_t n) const;
  double max_speed(std::size_t n) const;

 private:
  Distribution speed_ = Distribution::fixed(0.0);
  Distribution from_ = Distribution::fixed(0.0);
  std::optional<WindDirectionHistogram> histogram_;
};

/// Where the wind carries a falling body in `drop_time_s` [m] (north, east): velocity x time.
/// The single place wind enters an impact point (003 eq 29, 004 eq 6).
inline Vec2 wind_drift_ne(const Vec2& wind_velocity_ne, double drop_time_s) {
  return wind_velocity_ne * drop_time_s;
}

}  // namespace riskplan
