#!/usr/bin/env python3
"""Writes the layers of the wgs84_town example (Python 3 standard library, deterministic).

One synthetic population, people per hectare, given twice:

- population_4326.tif: a GeoTIFF in EPSG:4326 (WGS84 longitude/latitude), 0.0008 x 0.0005 deg
  cells (about 50 x 56 m here), as WorldPop or GHSL would publish it. The script writes the cell
  centres as an .xyz text file, then `gdal_translate` (Debian's gdal-bin, see tools/setup.sh)
  turns it into a DEFLATE-compressed Float32 GeoTIFF and the text file is removed.
- population_local.asc: the same population on 40 m cells in the mission's local frame (metres
  east/north of the reference, `crs: local`), for the test that both give the same risk.

The density is a function of the local position (north, east) [m]: a background of 5 people/ha
and two towns, 60 people/ha around (200, -300) with a 400 m spread and 30 people/ha around
(-500, 600) with a 250 m spread. A longitude/latitude is placed in the local frame with the
radii of curvature at the reference (meridian M, prime vertical N): north = M dlat, east =
N cos(lat0) dlon. Within 2 km of the reference that differs from the mission frame's azimuthal
equidistant projection by about d^2 tan(lat0) / (2 N) < 0.5 m, which changes the density by under
0.1 % (its spread is 250 m or more).

Run: python3 missions/examples/wgs84_town/make_wgs84_town.py
"""

import math
import os
import subprocess

HERE = os.path.dirname(os.path.abspath(__file__))
LAT0, LON0 = 55.709, 9.536  # Vejle, Denmark (the towns are fictitious)

# WGS84 radii of curvature at the reference latitude [m].
A = 6378137.0
F = 1.0 / 298.257223563
E2 = F * (2.0 - F)
_S2 = math.sin(math.radians(LAT0)) ** 2
M = A * (1.0 - E2) / (1.0 - E2 * _S2) ** 1.5
N = A / math.sqrt(1.0 - E2 * _S2)


def density_per_hectare(north, east):
    def town(peak, n0, e0, spread):
        return peak * math.exp(-((north - n0) ** 2 + (east - e0) ** 2) / (2.0 * spread ** 2))

    return 5.0 + town(60.0, 200.0, -300.0, 400.0) + town(30.0, -500.0, 600.0, 250.0)


def local_of(lat, lon):
    north = M * math.radians(lat - LAT0)
    east = N * math.cos(math.radians(LAT0)) * math.radians(lon - LON0)
    return north, east


def write_asc(path, cols, rows, xll, yll, cell, value_at):
    """value_at(row, col) with row 0 at the top (north)."""
    lines = [f"ncols {cols}", f"nrows {rows}", f"xllcorner {xll!r}", f"yllcorner {yll!r}",
             f"cellsize {cell!r}"]
    for r in range(rows):
        lines.append(" ".join(f"{value_at(r, c):.3f}" for c in range(cols)))
    with open(path, "w", encoding="ascii") as out:
        out.write("\n".join(lines) + "\n")


WGS84_PRJ = ('GEOGCS["WGS 84",DATUM["WGS_1984",SPHEROID["WGS 84",6378137,298.257223563]],'
             'PRIMEM["Greenwich",0],UNIT["degree",0.0174532925199433]]')


def write_wgs84_geotiff():
    # 0.072 deg of longitude (4.5 km) by 0.04 deg of latitude (4.45 km) around the reference.
    # ESRI grids need square cells, so the GeoTIFF is made from an .xyz of cell centres, which
    # may step differently in longitude and latitude.
    dlon, dlat = 0.0008, 0.0005
    cols, rows = 90, 80
    west, north = LON0 - cols * dlon / 2.0, LAT0 + rows * dlat / 2.0
    xyz = os.path.join(HERE, "population_4326.xyz")
    with open(xyz, "w", encoding="ascii") as out:
        for r in range(rows):
            lat = north - (r + 0.5) * dlat
            for c in range(cols):
                lon = west + (c + 0.5) * dlon
                out.write(f"{lon:.7f} {lat:.7f} {density_per_hectare(*local_of(lat, lon)):.4f}\n")
    tif = os.path.join(HERE, "population_4326.tif")
    subprocess.run(["gdal_translate", "-q", "-of", "GTiff", "-a_srs", "EPSG:4326", "-ot",
                    "Float32", "-co", "COMPRESS=DEFLATE", "-co", "PREDICTOR=3", xyz, tif],
                   check=True)
    os.remove(xyz)


def write_local_twin():
    cell = 40.0
    half = 1800.0  # the map covers north and east -1800..1800 m
    count = int(2 * half / cell)
    write_asc(os.path.join(HERE, "population_local.asc"), count, count, -half, -half, cell,
              lambda r, c: density_per_hectare(half - (r + 0.5) * cell, -half + (c + 0.5) * cell))


if __name__ == "__main__":
    write_wgs84_geotiff()
    write_local_twin()
