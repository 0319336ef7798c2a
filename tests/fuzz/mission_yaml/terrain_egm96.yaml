# The coastal-town test case of 000 ("Results", Fig. 15): a 1 km x 1 km area on a 10 x 10 grid of
# 100 m cells, population from under 5 to over 50 people per hectare, and three trajectories flown
# by a Talon at 20 m/s and 50 m: A over the sparse suburbs, B across the density gradient and C
# over the dense town centre. The data are fictitious; README.md in this folder says how they
# were made (make_coastal_town.py). Keys are described in missions/README.md.
format: riskplan-mission/1
name: Coastal town
# South-west corner of the map, near Otranto (Apulia, Italy); the sea is to the east.
reference: {lat_deg: 40.14, lon_deg: 18.478, alt_m: 40}
vehicle: Talon
layers:
  crs: local
  population: {file: data/population.asc, units: people_per_hectare}
  sheltering: {file: data/sheltering.asc}
  terrain: {file: data/terrain.asc, vertical_datum: egm96}
  no_fly: {file: data/no_fly.geojson}
# Sea breeze: onshore, from the east.
wind: {from_deg: 90, from_std_deg: 15, speed_mps: 5, speed_std_mps: 1.5}
# 001 Table 3: 1/200, 1/200, 1/100 and 1/250 events per flight hour.
failure_rates_per_h: {ballistic: 0.005, glide: 0.005, parachute: 0.01, flyaway: 0.004}
start: {north_m: 100, east_m: 120, altitude_m: 50, heading_deg: 0}
goal: {north_m: 900, east_m: 600, altitude_m: 50, heading_deg: 90, heading_tolerance_deg: 30,
       position_tolerance_m: 25, altitude_tolerance_m: 5}
altitude_limits: {min_agl_m: 30, max_agl_m: 120}
seed: 42
trajectories:
  # The three routes last about 40 s each (800 m at 20 m/s), so that they rank the same per
  # mission as per flight hour.
  # A: south along the western suburbs (3 people/ha), then a left turn to the east (3-4 people/ha).
  - name: A
    start: {north_m: 850, east_m: 50, altitude_m: 50, heading_deg: 180}
    primitives:
      - {airspeed_mps: 20, climb_rate_mps: 0, turn_rate_deg_s: 0, duration_s: 25}
      - {airspeed_mps: 20, climb_rate_mps: 0, turn_rate_deg_s: -6, duration_s: 15}
  # B: from the sparse south-west (3 people/ha) across the gradient to the edge of the town
  # (about 34 people/ha).
  - name: B
    waypoints:
      - {north_m: 100, east_m: 10, altitude_m: 50}
      - {north_m: 230, east_m: 430, altitude_m: 50}
      - {north_m: 310, east_m: 760, altitude_m: 50}
    airspeed_mps: 20
    turn_rate_deg_s: 11.5
  # C: north through the town centre (8-60 people/ha), with a gentle right turn at the end.
  - name: C
    start: {north_m: 100, east_m: 620, altitude_m: 50, heading_deg: 0}
    primitives:
      - {airspeed_mps: 20, climb_rate_mps: 0, turn_rate_deg_s: 0, duration_s: 32}
      - {airspeed_mps: 20, climb_rate_mps: 0, turn_rate_deg_s: 3, duration_s: 8}
  # around_hospital: a hand-made route from the planning start to the goal (not in 000), the
  # legal start-to-goal baseline `plan` compares with (the straight line crosses the hospital's
  # no-fly cells and ends heading 31 deg, outside the goal's 90 +- 30 deg): north along the
  # western suburbs at east 120 m, then east along north 900 m, 100 m north of the helipad.
  - name: around_hospital
    waypoints:
      - {north_m: 100, east_m: 120, altitude_m: 50}
      - {north_m: 900, east_m: 120, altitude_m: 50}
      - {north_m: 900, east_m: 600, altitude_m: 50}
    airspeed_mps: 20
    turn_rate_deg_s: 11.5
