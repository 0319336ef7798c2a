#!/usr/bin/env python3
"""Writes the data of the coastal-town example mission (missions/examples/coastal_town.yaml).

A fictitious 1 km x 1 km coastal town on a 10 x 10 grid of 100 m cells, after the test case of
000 ("Results", Fig. 15): sea with nobody on it along the east side, sparse suburbs inland to the
west and south-west, a dense town centre by the harbour. Uses only the Python standard library;
the output is deterministic, so running it again reproduces the committed files byte for byte.

    python3 missions/examples/make_coastal_town.py          # writes missions/examples/data/

Files (all rasters in the mission's local frame: x = metres east, y = metres north of the
reference point, which is the south-west corner of the map):
    data/population.asc  people per hectare (= people per cell for 100 m cells)
    data/sheltering.asc  sheltering factor S of 001 Table 1 (0 sea, 2.5 sparse trees,
                         5 low buildings, 7.5 high buildings)
    data/terrain.asc     terrain height above the reference point [m]
    data/no_fly.geojson  a no-fly polygon (a hospital with a helipad) in WGS84 lon/lat
"""

import json
import math
import os

ROWS = 10
COLS = 10
CELL_M = 100.0
# Reference point (the map's south-west corner): near Otranto, Apulia, Italy, where the Adriatic
# coast runs north-south with the sea to the east. The town itself is fictitious.
REF_LAT_DEG = 40.1400
REF_LON_DEG = 18.4780

TOWN_CENTRE_NE = (500.0, 650.0)  # north, east [m]: the old town by the harbour
TOWN_PEAK_PPH = 60.0             # people per hectare added at the centre
TOWN_RADIUS_M = 220.0            # e-folding radius of the town's density
SUBURB_PPH = 3.0                 # background density of the sparse suburbs
TERRAIN_INLAND_M = 12.0          # terrain height at the western edge, rising from 0 at the coast
# A hospital with a helipad: a polygon 10 m inside the two cells north 700-800 m, east 300-500 m,
# so that rasterising it (any overlap) marks exactly those two cells.
NO_FLY_NE = [(710.0, 310.0), (710.0, 490.0), (790.0, 490.0), (790.0, 310.0)]


def coast_east_m(north_m):
    """Easting of the coast line at a northing: straight at 830 m with a bay around 800 m N."""
    return 830.0 - 120.0 * math.exp(-(((north_m - 800.0) / 150.0) ** 2))


def cell_centre(row, col):
    """(north, east) of a cell centre; row 0 is the northernmost row."""
    return (CELL_M * (ROWS - row - 0.5), CELL_M * (col + 0.5))


def is_sea(north_m, east_m):
    return east_m > coast_east_m(north_m)


def population_pph(north_m, east_m):
    if is_sea(north_m, east_m):
        return 0.0
    d = math.hypot(north_m - TOWN_CENTRE_NE[0], east_m - TOWN_CENTRE_NE[1])
    return round(SUBURB_PPH + TOWN_PEAK_PPH * math.exp(-((d / TOWN_RADIUS_M) ** 2)), 1)


def sheltering(north_m, east_m):
    density = population_pph(north_m, east_m)
    if is_sea(north_m, east_m):
        return 0.0
    if density < 10.0:
        return 2.5
    if density < 30.0:
        return 5.0
    return 7.5


def terrain_m(north_m, east_m):
    coast = coast_east_m(north_m)
    if east_m >= coast:
        return 0.0
    return round(TERRAIN_INLAND_M * (coast - east_m) / coast, 1)


def write_asc(path, value_of):
    lines = [
        f"ncols {COLS}",
        f"nrows {ROWS}",
        "xllcorner 0",
        "yllcorner 0",
        f"cellsize {CELL_M:g}",
    ]
    for row in range(ROWS):
        values = [value_of(*cell_centre(row, col)) for col in range(COLS)]
        lines.append(" ".join(f"{v:g}" for v in values))
    with open(path, "w", encoding="ascii", newline="\n") as out:
        out.write("\n".join(lines) + "\n")


def local_to_lonlat(north_m, east_m):
    """WGS84 lon/lat of a local point: radii of curvature at the reference latitude. Over 1 km
    the error of this first-order step is below 0.01 m, far below the 100 m cells."""
    a = 6378137.0
    f = 1.0 / 298.257223563
    e2 = f * (2.0 - f)
    phi = math.radians(REF_LAT_DEG)
    w = math.sqrt(1.0 - e2 * math.sin(phi) ** 2)
    meridian = a * (1.0 - e2) / w ** 3
    normal = a / w
    lat = REF_LAT_DEG + math.degrees(north_m / meridian)
    lon = REF_LON_DEG + math.degrees(east_m / (normal * math.cos(phi)))
    return [round(lon, 8), round(lat, 8)]


def write_no_fly(path):
    ring = [local_to_lonlat(n, e) for n, e in NO_FLY_NE]
    ring.append(ring[0])  # NO_FLY_NE runs east, north, west: counter-clockwise (RFC 7946)
    feature = {
        "type": "Feature",
        "properties": {"name": "hospital helipad"},
        "geometry": {"type": "Polygon", "coordinates": [ring]},
    }
    with open(path, "w", encoding="ascii", newline="\n") as out:
        json.dump({"type": "FeatureCollection", "features": [feature]}, out, indent=1)
        out.write("\n")


def main():
    data = os.path.join(os.path.dirname(os.path.abspath(__file__)), "data")
    os.makedirs(data, exist_ok=True)
    write_asc(os.path.join(data, "population.asc"), population_pph)
    write_asc(os.path.join(data, "sheltering.asc"), sheltering)
    write_asc(os.path.join(data, "terrain.asc"), terrain_m)
    write_no_fly(os.path.join(data, "no_fly.geojson"))


if __name__ == "__main__":
    main()
