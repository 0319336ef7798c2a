#!/usr/bin/env python3
"""Risk against flight altitude for every catalogue vehicle on the coastal town (000's test case):
riskplan.study over altitude_m with the DLA corridor, one line per vehicle and trajectory, with
the 1e-6 fatalities per flight hour of 001 section 5.2. Writes risk_vs_altitude.png.

Usage: PYTHONPATH=build/python /usr/bin/python3 examples/python/risk_vs_altitude.py [OUT_DIR]"""

import pathlib
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

import riskplan  # noqa: E402

ROOT = pathlib.Path(__file__).resolve().parents[2]


def main():
    out = pathlib.Path(sys.argv[1] if len(sys.argv) > 1 else ".")
    out.mkdir(parents=True, exist_ok=True)
    m = riskplan.load_mission(str(ROOT / "missions" / "examples" / "coastal_town.yaml"))
    altitudes = np.arange(30.0, 121.0, 10.0)
    table = riskplan.study(m, {"altitude_m": altitudes}, vehicles=riskplan.vehicle_names(),
                           methods=["dla"], trajectory="C", dataframe=False)
    total = (table["event"] == "total") & (table["error"] == "")
    fig, ax = plt.subplots(figsize=(8, 5))
    # Vehicles with the same descent parameters (e.g. a 003 variant) overlap: the line styles
    # and markers differ so that both stay visible.
    styles = ["-", "--", ":", "-."]
    markers = ["o", "s", "^", "v", "D", "x"]
    for k, vehicle in enumerate(riskplan.vehicle_names()):
        rows = total & (table["vehicle"] == vehicle)
        if rows.any():
            ax.plot(table["altitude_m"][rows], table["fatalities_per_flight_hour"][rows],
                    linestyle=styles[k % len(styles)], marker=markers[k % len(markers)],
                    label=vehicle)
    ax.axhline(1e-6, color="k", linestyle="--", linewidth=1, label="1e-6 per flight hour (001)")
    ax.set_yscale("log")
    ax.set_xlabel("flight altitude [m]")
    ax.set_ylabel("fatalities per flight hour")
    ax.set_title(f"{m.name}, trajectory C: DLA risk against altitude")
    ax.legend(fontsize=8)
    ax.grid(True, which="both", alpha=0.3)
    fig.tight_layout()
    path = out / "risk_vs_altitude.png"
    fig.savefig(path, dpi=120)
    skipped = int(((table["event"] == "total") & (table["error"] != "")).sum())
    print(f"wrote {path} ({int(total.sum())} points, {skipped} not evaluated)")


if __name__ == "__main__":
    main()
