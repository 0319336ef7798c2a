format: riskplan-mission/1
name: minimal
reference: {lat_deg: 40.14, lon_deg: 18.48, alt_m: 0}
vehicle: Talon
layers:
  population: {file: data/population.asc, units: people_per_cell}
wind: {from_deg: 270, speed_mps: 5, speed_std_mps: 1}
failure_rates_per_h: {ballistic: 1e-3, glide: 1e-3, parachute: 0, flyaway: 1e-4}
start: {north_m: 500, east_m: 500, altitude_m: 60, heading_deg: 0}
goal: {north_m: 800, east_m: 500, altitude_m: 60}
memory: {max_gb: 1}
trajectories:
  - name: W
    airspeed_mps: 18
    waypoints:
      - {north_m: 500, east_m: 500, altitude_m: 60}
      - {north_m: 800, east_m: 500, altitude_m: 60}
  - name: P
    primitives:
      - {airspeed_mps: 18, duration_s: 5, turn_rate_deg_s: 3}
