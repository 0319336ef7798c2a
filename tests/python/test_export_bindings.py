"""riskplan.export_trajectory (python/src/export_bindings.cpp): the files mission-planner export
writes, byte for byte, and its refusals."""

import json

import pytest

import riskplan


@pytest.mark.parametrize("fmt,method", [("geojson", "dla"), ("csv", None), ("plan", None)])
def test_export_equals_the_cli_file(coastal_town, cli, tmp_path, fmt, method):
    ours, theirs = tmp_path / f"ours.{fmt}", tmp_path / f"cli.{fmt}"
    args = ["export", "missions/examples/coastal_town.yaml", theirs, "--trajectory",
            "around_hospital", "--to", fmt]
    if method:
        args += ["--method", method]
    expected = cli(*args)
    out = riskplan.export_trajectory(coastal_town, "around_hospital", fmt, str(ours),
                                     method=method)
    assert out["waypoints"] == expected["waypoints"]
    assert ours.read_bytes() == theirs.read_bytes()
    if fmt == "geojson":
        features = json.loads(ours.read_text())["features"]
        assert any(f["properties"].get("kind") == "route" for f in features)
        assert out["fatalities_per_mission"] == expected["fatalities_per_mission"]


def test_route_through_a_no_fly_zone_is_refused_unless_allowed(coastal_town, tmp_path):
    # The straight-line plan of the coastal town crosses the hospital helipad (plan --json).
    m = coastal_town.copy()
    import numpy as np
    start = m.start
    north, east = 700.0 - start[0], 480.0 - start[1]
    heading = np.arctan2(east, north)
    m.add_trajectory("through", np.array([[20.0, 0.0, 0.0, np.hypot(north, east) / 20.0 + 2.0]]),
                     start=(start[0], start[1], start[2], heading))
    with pytest.raises(riskplan.InputError) as caught:
        riskplan.export_trajectory(m, "through", "geojson", str(tmp_path / "x.geojson"))
    assert "no-fly" in str(caught.value)
    out = riskplan.export_trajectory(m, "through", "geojson", str(tmp_path / "x.geojson"),
                                     allow_violations=True)
    assert out["violations"] and (tmp_path / "x.geojson").exists()
