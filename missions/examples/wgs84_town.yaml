# A population raster in WGS84 longitude/latitude (EPSG:4326), as WorldPop or GHSL publish them,
# read as it is: the GeoTIFF declares its CRS, so riskplan reprojects it onto a mission grid of
# 40 m cells in the mission frame with GDAL (people-conserving, densities through the true cell
# areas) and `check` says how many of its people fall outside the map. wgs84_town/local_twin.yaml
# is the same mission with the same population written in the local frame (`crs: local`); both
# give the same risk. wgs84_town/make_wgs84_town.py writes the data. Keys: missions/README.md.
format: riskplan-mission/1
name: WGS84 town
reference: {lat_deg: 55.709, lon_deg: 9.536, alt_m: 0}
vehicle: Talon
layers:
  # No crs key: every raster is read in the CRS its file declares. Without cell_m the grid would
  # take the source's cell size (53 m here).
  grid: {cell_m: 40}
  population: {file: wgs84_town/population_4326.tif, units: people_per_hectare}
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
