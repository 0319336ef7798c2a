#include "riskplan/primitives/primitive.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <string>

#include "riskplan/core/error.hpp"
#include "riskplan/core/types.hpp"

namespace riskplan {
namespace {

// Runs validate() and returns the InputError message ("" if it did not throw).
std::string validation_message(const Primitive& p, const std::string& where = "primitive") {
  try {
    p.validate(where);
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

TEST(Primitive, ValidateAcceptsStraightTurnClimbHoverAndVerticalClimb) {
  EXPECT_NO_THROW((Primitive{20.0, 0.0, 0.0, 10.0}.validate()));
  EXPECT_NO_THROW((Primitive{20.0, 0.0, -0.3, 10.0}.validate()));
  EXPECT_NO_THROW((Primitive{20.0, -5.0, 0.3, 10.0}.validate()));
  EXPECT_NO_THROW((Primitive{0.0, 0.0, 0.5, 10.0}.validate()));  // hover, rotating
  EXPECT_NO_THROW((Primitive{3.0, 3.0, 0.0, 10.0}.validate()));  // vertical climb
}

TEST(Primitive, ValidateNamesWhereAndFieldOfBadValue) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const std::string m1 = validation_message({nan, 0.0, 0.0, 1.0}, "primitive 3");
  EXPECT_NE(m1.find("primitive 3"), std::string::npos) << m1;
  EXPECT_NE(m1.find("airspeed_mps"), std::string::npos) << m1;
  EXPECT_NE(validation_message({-1.0, 0.0, 0.0, 1.0}).find("airspeed_mps"), std::string::npos);
  EXPECT_NE(validation_message({10.0, nan, 0.0, 1.0}).find("climb_rate_mps"), std::string::npos);
  const double inf = std::numeric_limits<double>::infinity();
  EXPECT_NE(validation_message({10.0, 0.0, inf, 1.0}).find("turn_rate_radps"), std::string::npos);
  EXPECT_NE(validation_message({10.0, 0.0, 0.0, 0.0}).find("duration_s"), std::string::npos);
  EXPECT_NE(validation_message({10.0, 0.0, 0.0, -2.0}).find("duration_s"), std::string::npos);
}

TEST(Primitive, ValidateRefusesClimbFasterThanAirspeedAndClimbingHover) {
  const std::string steep = validation_message({10.0, 10.5, 0.0, 1.0});
  EXPECT_NE(steep.find("climb_rate_mps"), std::string::npos) << steep;
  const std::string hover = validation_message({0.0, -1.0, 0.0, 1.0});
  EXPECT_NE(hover.find("hover"), std::string::npos) << hover;
}

TEST(Primitive, FlightPathAngleAndGroundSpeedFollowClimbRate) {
  const Primitive climb{20.0, 10.0, 0.0, 4.0};  // sin(gamma) = 0.5
  // Both are a couple of rounding steps from exact values of magnitude ~1 and ~17.
  EXPECT_NEAR(climb.flight_path_angle_rad(), deg_to_rad(30.0), 1e-15);
  EXPECT_NEAR(climb.ground_speed_mps(), 20.0 * std::sqrt(3.0) / 2.0, 1e-13);
  EXPECT_NEAR(climb.ground_length_m(), 80.0 * std::sqrt(3.0) / 2.0, 1e-12);
  EXPECT_DOUBLE_EQ(climb.path_length_m(), 80.0);
  const Primitive descent{20.0, -10.0, 0.25, 4.0};
  EXPECT_NEAR(descent.flight_path_angle_rad(), -deg_to_rad(30.0), 1e-15);
  EXPECT_DOUBLE_EQ(descent.heading_change_rad(), 1.0);
  const Primitive hover{0.0, 0.0, 0.3, 5.0};
  EXPECT_EQ(hover.flight_path_angle_rad(), 0.0);
  EXPECT_EQ(hover.ground_speed_mps(), 0.0);
  const Primitive vertical{4.0, -4.0, 0.0, 5.0};
  EXPECT_DOUBLE_EQ(vertical.flight_path_angle_rad(), -kPi / 2.0);
  EXPECT_EQ(vertical.ground_speed_mps(), 0.0);  // exactly, not cos(pi/2) ~ 6e-17
}

TEST(Primitive, GroundSpeedKeepsPrecisionNearVerticalFlight) {
  // V^2 - hdot^2 would lose about half the digits here; the exact value is
  // sqrt((V - hdot)(V + hdot)) = sqrt(1e-6 * (20 - 1e-6)).
  const Primitive p{10.0, 10.0 - 1e-6, 0.0, 1.0};
  const double exact = std::sqrt(1e-6 * (20.0 - 1e-6));
  // 10 - 1e-6 is not exactly representable: its rounding error (<= 9e-16) is a relative error
  // of ~1e-9 in V - hdot, so half of that in the square root.
  EXPECT_NEAR(p.ground_speed_mps() / exact, 1.0, 1e-9);
}

TEST(Primitive, AccessorsRefuseImpossibleClimbInsteadOfReturningNaN) {
  const Primitive p{5.0, 6.0, 0.0, 1.0};
  EXPECT_THROW(p.flight_path_angle_rad(), InputError);
  EXPECT_THROW(p.ground_speed_mps(), InputError);
  const Primitive q{std::numeric_limits<double>::quiet_NaN(), 0.0, 0.0, 1.0};
  EXPECT_THROW(q.ground_speed_mps(), InputError);
}

}  // namespace
}  // namespace riskplan
