#pragma once
// Whether a mission's trajectories can be flown: vehicle limits per primitive (000 eqs 5-7,
// corrected as in primitives/feasibility.hpp) and the mission's altitude limits above ground.

#include <string>
#include <vector>

#include "riskplan/missions/mission.hpp"
#include "riskplan/primitives/feasibility.hpp"

namespace riskplan {

/// Verdict for one trajectory of a mission.
struct TrajectoryCheck {
  std::string name;
  bool feasible = false;  ///< every primitive feasible and the track within the altitude limits
  double duration_s = 0.0;
  double length_m = 0.0;   ///< ground track length [m]
  double min_agl_m = 0.0;  ///< lowest height above terrain along the sampled track [m]
  double max_agl_m = 0.0;  ///< highest height above terrain along the sampled track [m]
  std::vector<PrimitiveFeasibility> primitives;
  std::vector<std::string> reasons;  ///< why it is infeasible, one line each; empty when feasible
};

/// Checks one trajectory against the mission's vehicle and altitude limits. The track is sampled
/// every quarter cell of the map. Throws InputError when the track leaves the map.
TrajectoryCheck check_trajectory(const Mission& mission, const NamedTrajectory& trajectory);

/// check_trajectory for every trajectory of the mission, in file order.
std::vector<TrajectoryCheck> check_mission(const Mission& mission);

}  // namespace riskplan
