# The wgs84_town example (../wgs84_town.yaml) with its population in the local frame: the same
# density on 40 m cells in metres east/north of the reference (`crs: local`), written by
# make_wgs84_town.py. It gives the same risk as the EPSG:4326 GeoTIFF (tested to 1 %).
format: riskplan-mission/1
name: WGS84 town (local twin)
reference: {lat_deg: 55.709, lon_deg: 9.536, alt_m: 0}
vehicle: Talon
layers:
  crs: local
  population: {file: population_local.asc, units: people_per_hectare}
wind: {from_deg: 270, from_std_deg: 15, speed_mps: 5, speed_std_mps: 1}
failure_rates_per_h: {ballistic: 0.005, glide: 0.005, parachute: 0.01, flyaway: 0.004}
start: {north_m: -1000, east_m: -1000, altitude_m: 60, heading_deg: 45}
altitude_limits: {min_agl_m: 30, max_agl_m: 120}
seed: 11
trajectories:
  # Diagonal across the map, past the edge of the bigger town (60 people/ha at north 200, east
  # -300).
  - name: across
    waypoints:
      - {north_m: -1000, east_m: -1000, altitude_m: 60}
      - {north_m: 1000, east_m: 1000, altitude_m: 60}
    airspeed_mps: 20
  # Through both town centres.
  - name: towns
    waypoints:
      - {north_m: 200, east_m: -1200, altitude_m: 60}
      - {north_m: 200, east_m: -300, altitude_m: 60}
      - {north_m: -500, east_m: 600, altitude_m: 60}
      - {north_m: -1100, east_m: 1100, altitude_m: 60}
    airspeed_mps: 20
    turn_rate_deg_s: 10
