#!/usr/bin/env python3
"""The ground risk map of 001 for the city centre example, drawn with its colour bar (log scale,
fatalities per flight hour) in the mission frame, no-fly and obstacle cells (-1) in grey. Writes
risk_map.png.

Usage: PYTHONPATH=build/python /usr/bin/python3 examples/python/risk_map.py [OUT_DIR]"""

import pathlib
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.colors as colors  # noqa: E402
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

import riskplan  # noqa: E402

ROOT = pathlib.Path(__file__).resolve().parents[2]


def main():
    out = pathlib.Path(sys.argv[1] if len(sys.argv) > 1 else ".")
    out.mkdir(parents=True, exist_ok=True)
    m = riskplan.load_mission(str(ROOT / "missions" / "examples" / "city_center.yaml"))
    rm = riskplan.risk_map(m)
    risk = np.ma.masked_less_equal(rm.final_per_h, 0.0)  # -1: flight forbidden; 0: no one there
    positive = risk.compressed()
    fig, ax = plt.subplots(figsize=(8, 7))
    ax.imshow(np.where(rm.blocked > 0.5, 1.0, np.nan), extent=rm.extent, origin="upper",
              cmap=colors.ListedColormap(["0.6"]))
    image = ax.imshow(risk, extent=rm.extent, origin="upper", cmap="inferno",
                      norm=colors.LogNorm(vmin=max(positive.min(), positive.max() * 1e-6),
                                          vmax=positive.max()))
    bar = fig.colorbar(image, ax=ax, shrink=0.8)
    bar.set_label("fatalities per flight hour (001 eqs 12-13)")
    ax.set_xlabel("east of the reference [m]")
    ax.set_ylabel("north of the reference [m]")
    ax.set_title(f"{m.name}: risk map for {m.vehicle.name} at {rm.flight_altitude_m:g} m "
                 "(grey: no-fly or obstacle)")
    fig.tight_layout()
    path = out / "risk_map.png"
    fig.savefig(path, dpi=120)
    s = rm.summary["final"]
    print(f"wrote {path} ({rm.final_per_h.shape[0]} x {rm.final_per_h.shape[1]} cells, max "
          f"{s['max']:.3g} per flight hour, {100 * s['share_below_threshold']:.1f}% of flyable "
          "cells below the threshold)")


if __name__ == "__main__":
    main()
