#pragma once
// Failure rates of the four descent events (001 section 3, 004 Table 3).

namespace riskplan {

/// Failure rate of each descent event [events per flight hour], each >= 0.
struct FailureRates {
  double ballistic_per_h = 0.0;  ///< loss of lift/power: ballistic fall (003, 004 2.2.1)
  double glide_per_h = 0.0;      ///< loss of control with lift: uncontrolled glide (004 2.2.2)
  double parachute_per_h = 0.0;  ///< flight termination with parachute (004 2.2.3)
  double flyaway_per_h = 0.0;    ///< loss of command link: flyaway (004 2.2.4)

  double total_per_h() const {
    return ballistic_per_h + glide_per_h + parachute_per_h + flyaway_per_h;
  }
  bool operator==(const FailureRates&) const = default;
};

}  // namespace riskplan
