"""riskplan.risk_map (python/src/map_bindings.cpp): the 001 map as numpy arrays with its
georeference, equal to mission-planner map --json's summary."""

import numpy as np

import riskplan


def test_map_summary_equals_the_cli(coastal_town, cli, tmp_path):
    expected = cli("map", "missions/examples/coastal_town.yaml", "--out", tmp_path, "--no-png",
                   "--threads", "1")
    rm = riskplan.risk_map(coastal_town, threads=1)
    s = rm.summary
    assert s["final"]["max"] == expected["final"]["max"]
    assert s["final"]["mean"] == expected["final"]["mean"]
    assert s["final"]["share_below_threshold"] == expected["final"]["share_below_threshold"]
    for event, stats in expected["events"].items():
        assert s["events"][event]["max"] == stats["max"]
    assert rm.flight_altitude_m == expected["flight_altitude_m"]
    assert rm.final_per_h.shape == (expected["rows"], expected["cols"])


def test_map_arrays_are_georeferenced_and_blocked_cells_are_minus_one(coastal_town):
    rm = riskplan.risk_map(coastal_town)
    assert rm.geotransform == coastal_town.geotransform
    assert rm.crs == coastal_town.crs
    final = rm.final_per_h
    blocked = rm.blocked > 0.5
    assert np.all(final[blocked] == -1.0)
    assert np.all(final[~blocked] >= 0.0)
    total = sum(rm.events.values())
    np.testing.assert_allclose(rm.total_per_h, total, rtol=1e-12)  # eq 13 sums the events
    west, east, south, north = rm.extent
    assert east - west == rm.cell_m * final.shape[1]
    assert north - south == rm.cell_m * final.shape[0]


def test_map_progress_counts_the_four_event_maps(coastal_town):
    seen = []
    rm = riskplan.risk_map(coastal_town, threads=1, progress=lambda d, t: seen.append((d, t)))
    assert seen[-1] == (4, 4)
    assert rm.final_per_h.shape == coastal_town.population_ppm2.shape
