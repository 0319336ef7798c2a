# Crossing the city centre example (city_center.yaml: the same synthetic layers, read from
# city_center/) from the south-west to the north-east, for the lattice planner (issue 6). The
# straight line runs along the lattice heading atan2(2, 1) = 63.43 deg through the dense centre
# (just north of the map centre) and across both no-fly squares: A (200 m, around north 0,
# east -250) and B (160 m, around north 250, east 300). `mission-planner plan` should find a
# route around the squares and the centre; the `straight` trajectory is the baseline it is
# compared against (it crosses the no-fly squares, which `check` reports).
# Keys are described in missions/README.md.
format: riskplan-mission/1
name: City crossing
reference: {lat_deg: 45.0703, lon_deg: 7.6869, alt_m: 0}
vehicle: Talon
layers:
  crs: local
  population: {file: city_center/population.asc, units: people_per_hectare}
  sheltering: {file: city_center/sheltering.asc}
  obstacles: {file: city_center/obstacles.asc}
  no_fly: {file: city_center/no_fly.asc}
# 001 Fig. 17: wind speed N(5, 1) m/s from -0.52 rad (330 deg).
wind: {from_deg: 330, from_std_deg: 10, speed_mps: 5, speed_std_mps: 1}
# 001 Table 3: 1/200, 1/200, 1/100 and 1/250 events per flight hour.
failure_rates_per_h: {ballistic: 0.005, glide: 0.005, parachute: 0.01, flyaway: 0.004}
# Start and goal 3.58 km apart on the line north = (east + 250) / 2; both on the 20 m lattice
# from the start (the goal is 80 x 20 m north and 160 x 20 m east of it), heading along it.
start: {north_m: -800, east_m: -1850, altitude_m: 50, heading_deg: 63.43494882292201}
goal: {north_m: 800, east_m: 1350, altitude_m: 50, heading_deg: 63.43494882292201,
       heading_tolerance_deg: 90, position_tolerance_m: 30, altitude_tolerance_m: 5}
altitude_limits: {min_agl_m: 30, max_agl_m: 120}
risk_map: {altitude_m: {mean: 50, std: 5}, cell_m: 10, threshold_per_h: 1.0e-6}
# The lattice: the Talon's cruise speed, two layers (100 m clears the tallest tower, 89 m, by the
# 10 m clearance), the 16 headings of small integer offsets, 20 m steps (two map cells). A second
# of flight weighs 1e-7 fatalities, about a tenth of the straight line's risk per second: the DLA
# lattice route then flies 5.1 km in 282 s (straight: 3.6 km, 199 s) for 4.8 times less DLA risk
# (3.6e-5 against 1.7e-4 per mission); lambda_per_s: 0 gives the minimum-risk route (7.0 km).
planning:
  airspeeds_mps: [18]
  altitude_layers_m: [50, 100]
  headings: 16
  lattice_spacing_m: 20
  lambda_per_s: 1.0e-7
  terrain_clearance_m: 10
seed: 7
trajectories:
  # The straight line from start to goal (3578 m, about 199 s at 18 m/s).
  - name: straight
    waypoints:
      - {north_m: -800, east_m: -1850, altitude_m: 50}
      - {north_m: 800, east_m: 1350, altitude_m: 50}
    airspeed_mps: 18
  # A hand-made detour, the legal start-to-goal baseline `plan` compares with: east along north
  # -800 m, south of the dense centre and of both no-fly squares, then north-east to the goal,
  # east of square B and of the towers (`check` finds no violation).
  - name: south_detour
    waypoints:
      - {north_m: -800, east_m: -1850, altitude_m: 50}
      - {north_m: -800, east_m: 700, altitude_m: 50}
      - {north_m: 800, east_m: 1350, altitude_m: 50}
    airspeed_mps: 18
    turn_rate_deg_s: 10
