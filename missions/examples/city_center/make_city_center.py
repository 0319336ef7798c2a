#!/usr/bin/env python3
"""Writes the synthetic layers of missions/examples/city_center.yaml (see README.md here).

Python 3 standard library only; deterministic (one seeded random.Random). Run from anywhere:
    python3 missions/examples/city_center/make_city_center.py
"""

import math
import os
import random

HERE = os.path.dirname(os.path.abspath(__file__))
CELL = 10.0                  # m
COLS, ROWS = 405, 352        # 4.05 km east-west x 3.52 km north-south (001's Turin area)
WEST, SOUTH = -2025.0, -1760.0  # the mission's reference point is the centre of the map
SEED = 2020

rng = random.Random(SEED)


def centre(r, c):
    """(north, east) of the centre of row r (0 = north) and column c (0 = west)."""
    return SOUTH + (ROWS - r - 0.5) * CELL, WEST + (c + 0.5) * CELL


# --- Population: a Gaussian mixture over a random background (002 3.2.5) -------------------------
# Background: every cell a uniform random value in [10, 30] people per hectare. Dense areas: one
# city centre just north of the map centre and six districts at uniformly drawn centres, each a
# bivariate normal bump with its own amplitude and covariance.
bumps = [(100.0, 0.0, 260.0, 550.0, 700.0, 0.3)]  # north, east, amplitude [p/ha], sn, se, rho
for _ in range(6):
    bumps.append((rng.uniform(SOUTH + 300, -SOUTH - 300), rng.uniform(WEST + 300, -WEST - 300),
                  rng.uniform(60.0, 160.0), rng.uniform(150.0, 400.0), rng.uniform(150.0, 400.0),
                  rng.uniform(-0.5, 0.5)))


def mixture(n, e):
    total = 0.0
    for bn, be, amp, sn, se, rho in bumps:
        x, y = (n - bn) / sn, (e - be) / se
        q = (x * x - 2 * rho * x * y + y * y) / (1 - rho * rho)
        total += amp * math.exp(-0.5 * q)
    return total


population = [[0.0] * COLS for _ in range(ROWS)]
for r in range(ROWS):
    for c in range(COLS):
        n, e = centre(r, c)
        population[r][c] = round(rng.uniform(10.0, 30.0) + mixture(n, e), 1)

# --- No-fly zones: two open squares (001 Fig. 3: the two main squares) --------------------------
# Square A (200 m) sits on the straight line from start to goal, square B (160 m) north-east of it.
squares = [(0.0, -250.0, 100.0), (250.0, 300.0, 80.0)]  # north, east, half side [m]


def in_square(n, e):
    return any(abs(n - sn) < h and abs(e - se) < h for sn, se, h in squares)


# --- Obstacles: city blocks and a few towers -----------------------------------------------------
# Streets every 110 m east-west and 90 m north-south (20 m wide) leave blocks of 90 m x 70 m. A
# block is built with a probability that grows with its density (0.3 + density / 300, at most
# 0.95); a built block is one building of uniform height 6-12 m plus up to 20 m more in dense
# areas, with a 30 m x 30 m courtyard in its middle. Squares stay open. Towers (55-95 m, above the
# 50 m flight altitude, so 001 eq 12 marks them) stand on ten blocks north of the straight route.
obstacles = [[0.0] * COLS for _ in range(ROWS)]
block_height = {}
for r in range(ROWS):
    for c in range(COLS):
        n, e = centre(r, c)
        be, bn = math.floor((e - WEST) / 110.0), math.floor((n - SOUTH) / 90.0)
        fe, fn = (e - WEST) - 110.0 * be, (n - SOUTH) - 90.0 * bn
        if fe < 20.0 or fn < 20.0 or in_square(n, e):
            continue  # street or square
        if (be, bn) not in block_height:
            d = mixture(WEST + 110.0 * be + 65.0, SOUTH + 90.0 * bn + 55.0)
            built = rng.random() < min(0.95, 0.3 + d / 300.0)
            block_height[(be, bn)] = (round(rng.uniform(6.0, 12.0) + 20.0 * min(1.0, d / 250.0))
                                      if built else 0.0)
        if 50.0 < fe < 80.0 and 40.0 < fn < 70.0:
            continue  # courtyard
        obstacles[r][c] = block_height[(be, bn)]

towers = []
while len(towers) < 10:
    n, e = rng.uniform(200.0, 1200.0), rng.uniform(-1200.0, 1200.0)
    if not in_square(n, e) and all(math.hypot(n - tn, e - te) > 150.0 for tn, te, _ in towers):
        towers.append((n, e, float(round(rng.uniform(55.0, 95.0)))))
for tn, te, th in towers:
    for r in range(ROWS):
        for c in range(COLS):
            n, e = centre(r, c)
            if abs(n - tn) < 15.0 and abs(e - te) < 15.0:
                obstacles[r][c] = th

# --- Sheltering (001 2.4): 7.5 on buildings, 2.5 elsewhere ---------------------------------------
sheltering = [[7.5 if obstacles[r][c] > 0.0 else 2.5 for c in range(COLS)] for r in range(ROWS)]
no_fly = [[1.0 if in_square(*centre(r, c)) else 0.0 for c in range(COLS)] for r in range(ROWS)]


def fmt(v):
    text = f"{v:.1f}"
    return text[:-2] if text.endswith(".0") else text


def write_asc(name, grid):
    with open(os.path.join(HERE, name), "w", encoding="ascii") as f:
        f.write(f"ncols {COLS}\nnrows {ROWS}\nxllcorner {WEST:g}\nyllcorner {SOUTH:g}\n"
                f"cellsize {CELL:g}\n")
        for row in grid:
            f.write(" ".join(fmt(v) for v in row) + "\n")


write_asc("population.asc", population)
write_asc("obstacles.asc", obstacles)
write_asc("sheltering.asc", sheltering)
write_asc("no_fly.asc", no_fly)

people = sum(map(sum, population)) * CELL * CELL / 1e4
area_km2 = COLS * ROWS * CELL * CELL / 1e6
print(f"{COLS} x {ROWS} cells of {CELL:g} m; {people:.0f} people, mean "
      f"{people / area_km2:.0f} per km^2; max {max(map(max, population)):.1f} people/ha; "
      f"{sum(v > 0 for row in obstacles for v in row)} building cells, "
      f"{sum(v >= 50 for row in obstacles for v in row)} at 50 m or more; "
      f"{int(sum(map(sum, no_fly)))} no-fly cells")
