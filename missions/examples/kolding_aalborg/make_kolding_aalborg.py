#!/usr/bin/env python3
"""Writes the Kolding-Aalborg example of 004 (missions/examples/kolding_aalborg.yaml) and its
synthetic population layer (missions/examples/kolding_aalborg/population.asc).

The flight path is 004 Table 5 (table5_waypoints.csv next to this script): the original and the
modified path, 68 WGS84 waypoints each. 004 used a population map built from every Danish
address; that map is not public in a usable form, so this layer is SYNTHETIC: towns where 004
names them (Silkeborg under waypoints 37-41) and where real towns lie near the route (Kolding,
Vejle, Aalborg), small villages on the original path where the modified path turns
away from it (that is why 004 modified it there), a forest without people around waypoints 31-33
(004 3.3.3), and farms scattered over the countryside. Uses only the Python standard library and
a fixed seed, so running it again reproduces the committed files byte for byte:

    python3 missions/examples/kolding_aalborg/make_kolding_aalborg.py

Rasters are in the mission's local frame (metres east and north of the reference point, the
tangent plane of GeographicLib's LocalCartesian, which the mission loader uses for lat/lon too).
"""

import csv
import math
import os
import random

HERE = os.path.dirname(os.path.abspath(__file__))
MISSION = os.path.join(os.path.dirname(HERE), "kolding_aalborg.yaml")
POPULATION = os.path.join(HERE, "population.asc")

REF_LAT_DEG = 56.30  # reference point: the middle of the route
REF_LON_DEG = 9.64
CELL_M = 200.0       # population cell [m] (coarse to keep the file small)
MARGIN_M = 8000.0    # map margin around both paths [m]
SEED = 2019

# Towns: name, latitude, longitude, people, sigma of a Gaussian density [m]. Positions of the
# real towns are approximate; the people counts and shapes are made up.
TOWNS = [
    ("Kolding", 55.491, 9.472, 60000, 1500.0),
    ("Vejle", 55.709, 9.536, 55000, 1500.0),
    ("Silkeborg", 56.169, 9.545, 45000, 1100.0),  # 004: under waypoints 37-41
    ("Aalborg", 57.048, 9.919, 120000, 2500.0),
]
# Synthetic villages on the original path at the waypoints (1-based, fractional = between two)
# where 004's modified path leaves it by more than four sigma: people and sigma [m].
VILLAGES = [
    (16.0, 2500, 400.0),
    (26.5, 3000, 450.0),
    (35.5, 2000, 500.0),
    (44.0, 3000, 500.0),
    (48.0, 2500, 450.0),
    (56.0, 1500, 400.0),
    (63.5, 7000, 600.0),  # a suburb south-west of Aalborg
]
FOREST_WAYPOINTS = (31, 33)  # no people within FOREST_HALF_WIDTH_M of this stretch (both paths)
FOREST_HALF_WIDTH_M = 2500.0
FARM_PROBABILITY = 0.2       # share of countryside cells with a farm
FARM_PEOPLE = (2, 8)         # people per farm, uniform whole number: mean 5 -> 25 people/km^2

# WGS84
A = 6378137.0
F = 1.0 / 298.257223563
E2 = F * (2.0 - F)


def ecef(lat_deg, lon_deg, h=0.0):
    lat, lon = math.radians(lat_deg), math.radians(lon_deg)
    n = A / math.sqrt(1.0 - E2 * math.sin(lat) ** 2)
    return ((n + h) * math.cos(lat) * math.cos(lon), (n + h) * math.cos(lat) * math.sin(lon),
            (n * (1.0 - E2) + h) * math.sin(lat))


REF_ECEF = ecef(REF_LAT_DEG, REF_LON_DEG)


def local_ne(lat_deg, lon_deg):
    """(north, east) [m] in the tangent plane at the reference (as LocalCartesian)."""
    x, y, z = ecef(lat_deg, lon_deg)
    dx, dy, dz = x - REF_ECEF[0], y - REF_ECEF[1], z - REF_ECEF[2]
    lat, lon = math.radians(REF_LAT_DEG), math.radians(REF_LON_DEG)
    east = -math.sin(lon) * dx + math.cos(lon) * dy
    north = (-math.sin(lat) * math.cos(lon) * dx - math.sin(lat) * math.sin(lon) * dy +
             math.cos(lat) * dz)
    return north, east


def read_waypoints():
    with open(os.path.join(HERE, "table5_waypoints.csv")) as f:
        rows = [r for r in csv.reader(line for line in f if not line.startswith("#"))]
    header, data = rows[0], rows[1:]
    assert header[0] == "wp" and len(data) == 68, header
    original = [(float(r[1]), float(r[2]), float(r[3])) for r in data]
    modified = [(float(r[4]), float(r[5]), float(r[6])) for r in data]
    return original, modified


def at_waypoint(path_ne, wp):
    """Point at a fractional 1-based waypoint number along a path of (north, east)."""
    i = int(math.floor(wp)) - 1
    t = wp - math.floor(wp)
    if t == 0.0:
        return path_ne[i]
    a, b = path_ne[i], path_ne[i + 1]
    return (a[0] + t * (b[0] - a[0]), a[1] + t * (b[1] - a[1]))


def segment_distance(p, a, b):
    ax, ay, bx, by = a[0], a[1], b[0], b[1]
    dx, dy = bx - ax, by - ay
    L2 = dx * dx + dy * dy
    t = 0.0 if L2 == 0 else max(0.0, min(1.0, ((p[0] - ax) * dx + (p[1] - ay) * dy) / L2))
    return math.hypot(p[0] - (ax + t * dx), p[1] - (ay + t * dy))


def path_distance(p, path):
    return min(segment_distance(p, path[i], path[i + 1]) for i in range(len(path) - 1))


def main():
    original, modified = read_waypoints()
    orig_ne = [local_ne(lat, lon) for lat, lon, _ in original]
    mod_ne = [local_ne(lat, lon) for lat, lon, _ in modified]
    everything = orig_ne + mod_ne
    south = math.floor((min(p[0] for p in everything) - MARGIN_M) / CELL_M) * CELL_M
    north = math.ceil((max(p[0] for p in everything) + MARGIN_M) / CELL_M) * CELL_M
    west = math.floor((min(p[1] for p in everything) - MARGIN_M) / CELL_M) * CELL_M
    east = math.ceil((max(p[1] for p in everything) + MARGIN_M) / CELL_M) * CELL_M
    rows, cols = int(round((north - south) / CELL_M)), int(round((east - west) / CELL_M))

    blobs = [(local_ne(lat, lon), people, sigma) for _, lat, lon, people, sigma in TOWNS]
    for wp, people, sigma in VILLAGES:
        centre = at_waypoint(orig_ne, wp)
        # The modified path must pass well clear of every village (that is what it was made for).
        assert path_distance(centre, mod_ne) > 4.0 * sigma, (wp, path_distance(centre, mod_ne))
        blobs.append((centre, people, sigma))
    forest = orig_ne[FOREST_WAYPOINTS[0] - 1:FOREST_WAYPOINTS[1]]
    rng = random.Random(SEED)
    area = CELL_M * CELL_M
    lines = []
    total = 0
    for r in range(rows):
        n = north - (r + 0.5) * CELL_M
        values = []
        for c in range(cols):
            e = west + (c + 0.5) * CELL_M
            people = 0.0
            for (bn, be), count, sigma in blobs:
                d2 = (n - bn) ** 2 + (e - be) ** 2
                if d2 < (6.0 * sigma) ** 2:
                    people += count * area / (2.0 * math.pi * sigma * sigma) * math.exp(
                        -0.5 * d2 / (sigma * sigma))
            in_forest = path_distance((n, e), forest) < FOREST_HALF_WIDTH_M
            farm_draw = rng.random()
            farm_people = rng.randint(*FARM_PEOPLE)
            if not in_forest and farm_draw < FARM_PROBABILITY:
                people += farm_people
            if in_forest:
                people = 0.0
            count = int(round(people))
            total += count
            values.append(str(count))
        lines.append(" ".join(values))
    with open(POPULATION, "w") as f:
        f.write(f"ncols {cols}\nnrows {rows}\nxllcorner {west:.0f}\nyllcorner {south:.0f}\n"
                f"cellsize {CELL_M:.0f}\n")
        f.write("\n".join(lines) + "\n")
    write_mission(original, modified)
    print(f"{POPULATION}: {rows} x {cols} cells of {CELL_M:.0f} m, {total} people")


def waypoint_lines(path):
    return "\n".join(
        f"      - {{lat_deg: {lat:.12f}, lon_deg: {lon:.12f}, altitude_m: {agl:g}}}"
        for lat, lon, agl in path)


def write_mission(original, modified):
    # 004 Table 3: wind towards psi = 0.44 rad (ccw from east), i.e. compass 64.8 deg, so it
    # blows from 244.8 deg; sigma 0.17 rad = 9.74 deg.
    psi, sigma = 0.44, 0.17
    from_deg = (90.0 - math.degrees(psi) + 180.0) % 360.0
    text = f"""# The Kolding-Aalborg flight of 004 (section 3): a Penguin C flying about 180 km BVLOS from
# north of Kolding to west of Aalborg, Denmark, along the original and the modified path of 004
# Table 5 (68 waypoints each, altitudes AGL). Parameters: 004 Tables 2-4 (vehicle "Penguin C" of
# the catalogue; wind and event rates below). The population layer is SYNTHETIC (see
# kolding_aalborg/README.md): towns where 004 names them, villages where the modified path turns
# away from the original, farms elsewhere. Written by kolding_aalborg/make_kolding_aalborg.py.
format: riskplan-mission/1
name: Kolding-Aalborg (004)
reference: {{lat_deg: {REF_LAT_DEG}, lon_deg: {REF_LON_DEG}, alt_m: 0}}
vehicle: Penguin C
layers:
  crs: local
  population: {{file: kolding_aalborg/population.asc, units: people_per_cell}}
# 004 Table 3: speed N(7, 3) m/s, direction N(0.44, 0.17) rad towards (psi, ccw from east).
wind: {{from_deg: {from_deg:.4f}, from_std_deg: {math.degrees(sigma):.4f}, speed_mps: 7, speed_std_mps: 3}}
# 004 Table 4: 1/125, 1/150, 1/100 and 1/200 events per flight hour.
failure_rates_per_h: {{ballistic: 0.008, glide: 0.0066666666666667, parachute: 0.01, flyaway: 0.005}}
start: {{lat_deg: {original[0][0]:.12f}, lon_deg: {original[0][1]:.12f}, altitude_m: {original[0][2]:g}, heading_deg: 275}}
altitude_limits: {{min_agl_m: 0, max_agl_m: 150}}
seed: 4
trajectories:
  - name: original
    waypoints:
{waypoint_lines(original)}
    airspeed_mps: 21
    turn_rate_deg_s: 20
  - name: modified
    waypoints:
{waypoint_lines(modified)}
    airspeed_mps: 21
    turn_rate_deg_s: 20
"""
    with open(MISSION, "w") as f:
        f.write(text)


if __name__ == "__main__":
    main()
