#include "riskplan/primitives/primitive.hpp"

#include <cmath>
#include <sstream>

#include "riskplan/core/error.hpp"

namespace riskplan {
namespace {

std::string format(double value) {
  std::ostringstream out;
  out.precision(17);
  out << value;
  return out.str();
}

// Cheap guard for the accessors, which are called in inner loops and so do not build the full
// validate() message; it still refuses anything that would turn into NaN.
void require_flyable(const Primitive& p) {
  if (!std::isfinite(p.airspeed_mps) || !(std::abs(p.climb_rate_mps) <= p.airspeed_mps)) {
    throw InputError("primitive with airspeed_mps " + format(p.airspeed_mps) +
                     " and climb_rate_mps " + format(p.climb_rate_mps) +
                     " has no flight path angle (need finite V >= |hdot|)");
  }
}

}  // namespace

void Primitive::validate(const std::string& where) const {
  require_non_negative(airspeed_mps, where + ": airspeed_mps");
  require_finite(climb_rate_mps, where + ": climb_rate_mps");
  require_finite(turn_rate_radps, where + ": turn_rate_radps");
  require_positive(duration_s, where + ": duration_s");
  if (std::abs(climb_rate_mps) > airspeed_mps) {
    throw InputError(where + ": |climb_rate_mps| " + format(climb_rate_mps) +
                     " exceeds airspeed_mps " + format(airspeed_mps) +
                     (airspeed_mps == 0.0 ? " (hover needs climb_rate_mps = 0)" : ""));
  }
}

double Primitive::flight_path_angle_rad() const {
  require_flyable(*this);
  if (airspeed_mps == 0.0)
    return 0.0;
  // |hdot| <= V makes the rounded quotient lie in [-1, 1], so asin is always defined.
  return std::asin(climb_rate_mps / airspeed_mps);
}

double Primitive::ground_speed_mps() const {
  require_flyable(*this);
  // V cos(asin(hdot/V)) = sqrt((V - hdot)(V + hdot)); the factored form keeps full relative
  // precision near vertical flight, where V^2 - hdot^2 would cancel.
  return std::sqrt((airspeed_mps - climb_rate_mps) * (airspeed_mps + climb_rate_mps));
}

}  // namespace riskplan
