# A city centre the size of 001's Turin example (section 2, Fig. 3: about 4.05 km x 3.52 km) for
# the risk map of 001: synthetic population (a Gaussian mixture over a random background, as 002
# 3.2.5), city blocks with a few towers above the flight altitude, sheltering 7.5 on buildings and
# 2.5 elsewhere (001 2.4) and two no-fly squares. The data are synthetic, not Turin's:
# city_center/README.md says how they were made (city_center/make_city_center.py).
# Keys are described in missions/README.md.
format: riskplan-mission/1
name: City centre
# The centre of the map; placed at Turin's coordinates only for a realistic latitude.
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
# West and east of the dense centre; no-fly square A lies on the straight line between them. The
# goal lies 625 m inside the east border: the POF glide footprint of a 50 m flight reaches a few
# hundred metres ahead, and planning refuses impacts off the map (planning.max_lost_mass_fraction).
start: {north_m: 0, east_m: -1800, altitude_m: 50, heading_deg: 90}
goal: {north_m: 0, east_m: 1400, altitude_m: 50, heading_deg: 90, heading_tolerance_deg: 45,
       position_tolerance_m: 50, altitude_tolerance_m: 5}
altitude_limits: {min_agl_m: 30, max_agl_m: 120}
# 001 Fig. 17: flight altitude N(50, 5) m; 1e-6 per flight hour is 001's acceptable level.
risk_map: {altitude_m: {mean: 50, std: 5}, cell_m: 10, threshold_per_h: 1.0e-6}
seed: 7
trajectories:
  # Straight east through the centre and across no-fly square A (178 s at 18 m/s: 3204 m).
  - name: straight
    start: {north_m: 0, east_m: -1800, altitude_m: 50, heading_deg: 90}
    primitives:
      - {airspeed_mps: 18, climb_rate_mps: 0, turn_rate_deg_s: 0, duration_s: 178}
  # Around the south of the centre, clear of both squares and of the towers (north of the line).
  - name: south_bypass
    waypoints:
      - {north_m: 0, east_m: -1800, altitude_m: 50}
      - {north_m: -600, east_m: -900, altitude_m: 50}
      - {north_m: -600, east_m: 600, altitude_m: 50}
      - {north_m: 0, east_m: 1400, altitude_m: 50}
    airspeed_mps: 18
    turn_rate_deg_s: 10
