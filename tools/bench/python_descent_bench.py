#!/usr/bin/env python3
"""Ballistic descents per second from Python (issue 16), on one core: riskplan.ballistic_descent
over numpy arrays (the batched C++ model), the share of the call spent outside C++ (conversion,
broadcasting, allocation), and CasEx's numpy-vectorised closed form on the same inputs when CasEx
is importable (it is not a dependency: skipped otherwise). The scalar C++ rate and the batched C++
rate come from build/tools/bench/ballistic_batch_bench, run here when it exists. Inputs as
descent_bench: 64 vehicles over masses 0.5-25 kg, areas 0.02-0.2 m^2, C_D 0.5-1.2, altitudes
10-400 m, speeds 0-30 m/s, v_y -5..5 m/s. Medians of repeated runs; asserted nowhere.

Usage: PYTHONPATH=build/python /usr/bin/python3 tools/bench/python_descent_bench.py [n]"""

import os
import pathlib
import subprocess
import sys
import time

import numpy as np

import riskplan

ROOT = pathlib.Path(__file__).resolve().parents[2]


def inputs(n, seed=2024):
    rng = np.random.default_rng(seed)
    vm, va = rng.uniform(0.5, 25.0, 64), rng.uniform(0.02, 0.2, 64)
    vehicle = rng.integers(0, 64, n)
    return dict(mass_kg=vm[vehicle], frontal_area_m2=va[vehicle], drag_coef=rng.uniform(0.5, 1.2, n),
                altitude_m=rng.uniform(10.0, 400.0, n), vx_mps=rng.uniform(0.0, 30.0, n),
                vy_mps=rng.uniform(-5.0, 5.0, n), air_density_kgpm3=1.225, gravity_mps2=9.81)


def median(values):
    return sorted(values)[len(values) // 2]


def riskplan_rate(x, n, repeats=9):
    """Descents per CPU second of this thread (the C++ runs on it, the GIL released: the machine is
    shared, so wall time would count other processes' time slices), and the share of the call's
    wall time spent outside the C++ batch."""
    cpus, shares = [], []
    for _ in range(repeats):
        c0, t0 = time.thread_time(), time.perf_counter()
        d = riskplan.ballistic_descent(**x)
        wall = time.perf_counter() - t0
        cpus.append(time.thread_time() - c0)
        shares.append(1.0 - d["seconds"] / wall)
    return n / median(cpus), median(shares)


def casex_rate(x, n, repeats=5):
    try:
        import casex  # noqa: F401
        from casex import AircraftSpecs, ballistic_descent_models, enums
    except ImportError:
        return None
    model = ballistic_descent_models.BallisticDescent2ndOrderDragApproximation()
    # CasEx takes one aircraft per call: time the 64 vehicles' groups, same inputs.
    groups = []
    for mass, area in set(zip(x["mass_kg"].tolist(), x["frontal_area_m2"].tolist())):
        sel = (x["mass_kg"] == mass) & (x["frontal_area_m2"] == area)
        groups.append((mass, area, sel))
    times = []
    for _ in range(repeats):
        t0 = time.perf_counter()
        for mass, area, sel in groups:
            ac = AircraftSpecs(enums.AircraftType.FIXED_WING, 1.0, 1.0, mass)
            ac.set_ballistic_frontal_area(area)
            ac.set_ballistic_drag_coefficient(x["drag_coef"][sel])
            model.set_aircraft(ac)
            model.compute_ballistic_distance(x["altitude_m"][sel], x["vx_mps"][sel],
                                             x["vy_mps"][sel])
        times.append(time.perf_counter() - t0)
    return n / median(times)


def main():
    n = int(float(sys.argv[1])) if len(sys.argv) > 1 else 1_000_000
    if hasattr(os, "sched_setaffinity"):
        os.sched_setaffinity(0, {sorted(os.sched_getaffinity(0))[0]})  # one core
    x = inputs(n)
    rate, overhead = riskplan_rate(x, n)
    line = (f"python_descent_bench: {n} descents: riskplan.ballistic_descent {rate / 1e6:.1f} M/s "
            f"(one core, CPU time, median; Python overhead {100 * overhead:.1f}% of the call)")
    try:
        cx = casex_rate(x, n)
    except Exception as e:  # CasEx's API as this script expects it (1.2) may have moved
        cx, line = None, line + f"; CasEx importable but failed ({type(e).__name__}: {e})"
    if cx:
        line += f"; CasEx 2nd-order drag approximation {cx / 1e6:.1f} M/s, ratio {rate / cx:.2f}x"
    elif "CasEx" not in line:
        line += "; CasEx not importable: skipped"
    print(line)
    bench = ROOT / "build" / "tools" / "bench" / "ballistic_batch_bench"
    if bench.exists():
        print(subprocess.run([str(bench)], capture_output=True, text=True, check=True).stdout,
              end="")


if __name__ == "__main__":
    main()
