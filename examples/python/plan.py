#!/usr/bin/env python3
"""A minimum-risk route on the coastal town: riskplan.plan (lattice A* and the NLP, the CLI's
defaults) drawn over the population with the mission's own start-to-goal route, and each route's
risk. Writes plan.png.

Usage: PYTHONPATH=build/python /usr/bin/python3 examples/python/plan.py [OUT_DIR]"""

import pathlib
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

import riskplan  # noqa: E402

ROOT = pathlib.Path(__file__).resolve().parents[2]


def extent(m):
    west, cell, _, north, _, _ = m.geotransform
    rows, cols = m.population_ppm2.shape
    return (west, west + cell * cols, north - cell * rows, north)


def main():
    out = pathlib.Path(sys.argv[1] if len(sys.argv) > 1 else ".")
    out.mkdir(parents=True, exist_ok=True)
    m = riskplan.load_mission(str(ROOT / "missions" / "examples" / "coastal_town.yaml"))
    p = riskplan.plan(m, method="dla", solver="nlopt")
    print(p)
    fig, ax = plt.subplots(figsize=(7, 7))
    image = ax.imshow(m.population_ppm2 * 1e4, extent=extent(m), origin="upper", cmap="Greys")
    fig.colorbar(image, ax=ax, shrink=0.8).set_label("people per hectare")
    if m.no_fly is not None:
        ax.contour(np.flipud(m.no_fly), levels=[0.5], extent=extent(m), colors="blue")
    (base,) = riskplan.evaluate(m, method="dla", trajectory="around_hospital")
    t = m.trajectory("around_hospital")
    track = riskplan.ground_track(t["start"], t["primitives"])
    ax.plot(track[:, 1], track[:, 0], color="tab:orange", linewidth=2,
            label=f"around_hospital: {base.fatalities_per_mission:.3g} per mission")
    track = riskplan.ground_track(p.start, p.primitives)
    ax.plot(track[:, 1], track[:, 0], color="tab:green", linewidth=3,
            label=f"planned: {p.fatalities_per_mission:.3g} per mission"
            + ("" if p.status == "planned" else f" ({p.status})"))
    ax.plot(m.start[1], m.start[0], "ko")
    ax.plot(m.goal[1], m.goal[0], "k*", markersize=12)
    ax.set_xlabel("east of the reference [m]")
    ax.set_ylabel("north of the reference [m]")
    ax.set_title(f"{m.name}: planned route (DLA, NLopt)")
    ax.legend(loc="lower right", fontsize=8)
    fig.tight_layout()
    path = out / "plan.png"
    fig.savefig(path, dpi=120)
    print(f"wrote {path}")


if __name__ == "__main__":
    main()
