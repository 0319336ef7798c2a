"""riskplan.evaluate (python/src/evaluate_bindings.cpp): results equal mission-planner evaluate
--json bit for bit, per trajectory and per primitive, for every method."""

import numpy as np
import pytest

import riskplan

COASTAL = "missions/examples/coastal_town.yaml"

# Options that keep the SIF's Monte Carlo table small enough for a test (the same for both sides).
SMALL_SIF = {"samples": 200}


def cli_args(method, options):
    args = ["evaluate", COASTAL, "--method", method, "--threads", "1", "--no-cache"]
    if "samples" in options:
        args += ["--samples", options["samples"]]
    if "fall" in options:
        args += ["--fall", options["fall"]]
    return args


@pytest.mark.parametrize("method,options", [("dla", {}), ("dla", {"fall": "ballistic"}),
                                            ("sif", SMALL_SIF), ("pof", {}), ("map", {})])
def test_results_equal_the_cli_json_bit_for_bit(coastal_town, cli, method, options):
    expected = cli(*cli_args(method, options))["trajectories"]
    results = riskplan.evaluate(coastal_town, method=method, threads=1, **options)
    assert [r.name for r in results] == [t["name"] for t in expected]
    for r, t in zip(results, expected):
        assert r.method == method
        assert r.fatalities_per_mission == t["fatalities_per_mission"]
        assert r.fatalities_per_flight_hour == t["fatalities_per_flight_hour"]
        assert r.duration_s == t["duration_s"]
        assert r.lost_mass == t["lost_mass"]
        assert r.lost_mass_worst == t["lost_mass_worst"]
        per_mission = [p["fatalities_per_mission"] for p in t["primitives"]]
        assert isinstance(r.primitive_fatalities_per_mission, np.ndarray)
        assert r.primitive_fatalities_per_mission.tolist() == per_mission
        assert r.primitive_fatalities_per_flight_hour.tolist() == [
            p["fatalities_per_flight_hour"] for p in t["primitives"]]
        assert r.events_per_flight_hour == t.get("events", {})


def test_thread_count_does_not_change_the_result(coastal_town):
    one = riskplan.evaluate(coastal_town, method="pof", threads=1)
    two = riskplan.evaluate(coastal_town, method="pof", threads=2)
    assert [r.fatalities_per_mission for r in one] == [r.fatalities_per_mission for r in two]


def test_one_trajectory_by_name_and_the_primitives_sum_to_the_total(coastal_town):
    (r,) = riskplan.evaluate(coastal_town, method="dla", trajectory="C")
    assert r.name == "C"
    assert r.primitive_fatalities_per_mission.sum() == pytest.approx(r.fatalities_per_mission,
                                                                     rel=1e-12)  # summation order
    assert "C" in repr(r) and "dla" in repr(r)


def test_unknown_trajectory_names_the_ones_there_are(coastal_town):
    with pytest.raises(riskplan.InputError) as caught:
        riskplan.evaluate(coastal_town, trajectory="Z")
    assert "no trajectory named 'Z'" in str(caught.value)
    assert "A, B, C" in str(caught.value)


def test_unknown_method_and_option_are_refused(coastal_town):
    with pytest.raises(riskplan.InputError) as caught:
        riskplan.evaluate(coastal_town, method="magic")
    assert "magic" in str(caught.value) and "dla" in str(caught.value)
    with pytest.raises(TypeError):
        riskplan.evaluate(coastal_town, method="dla", not_an_option=1)
    with pytest.raises(riskplan.InputError):
        riskplan.evaluate(coastal_town, method="dla", fall="sideways")


def test_progress_reaches_the_total_and_results_are_unchanged(coastal_town):
    seen = []
    with_progress = riskplan.evaluate(coastal_town, method="pof", trajectory="A", threads=1,
                                      progress=lambda d, t: seen.append((d, t)))
    plain = riskplan.evaluate(coastal_town, method="pof", trajectory="A", threads=1)
    assert with_progress[0].fatalities_per_mission == plain[0].fatalities_per_mission
    assert seen and seen[-1][0] == seen[-1][1]
    assert all(d <= t for d, t in seen)


def test_ctrl_c_stops_a_long_evaluation(coastal_town):
    import _thread

    # 004's 180 km flight, one trajectory (the POF's progress restarts with each trajectory):
    # about 0.5 s of POF on one thread, several of the binding's 0.1 s polls. Ctrl-C arrives at
    # the first progress report, a point that does not depend on timing (a timer did, and a
    # loaded machine could deliver it after the first trajectory had ended).
    long_flight = riskplan.load_mission("missions/examples/kolding_aalborg.yaml")
    seen = []

    def report(done, total):
        seen.append((done, total))
        if len(seen) == 1:
            _thread.interrupt_main()  # what Ctrl-C does

    with pytest.raises(KeyboardInterrupt):
        riskplan.evaluate(long_flight, method="pof", trajectory="original", threads=1,
                          progress=report)
    # Stopped inside the call: no progress after the interrupt, and that report was not the end.
    assert len(seen) == 1 and seen[0][0] < seen[0][1]
    # Usable again afterwards, with the same numbers.
    (r,) = riskplan.evaluate(coastal_town, method="dla", trajectory="A")
    assert r.fatalities_per_mission > 0


def test_cells_add_up_to_each_primitive(coastal_town):
    (r,) = riskplan.evaluate(coastal_town, method="dla", trajectory="C")
    cells = r.cells
    assert len(cells["row"]) > 0
    rows, cols = coastal_town.population_ppm2.shape
    assert cells["row"].min() >= 0 and cells["row"].max() < rows
    assert cells["col"].min() >= 0 and cells["col"].max() < cols
    per_primitive = np.bincount(cells["primitive"], weights=cells["fatalities_per_mission"],
                                minlength=len(r.primitive_fatalities_per_mission))
    # The cells split each primitive's risk (summation order only).
    np.testing.assert_allclose(per_primitive, r.primitive_fatalities_per_mission, rtol=1e-9)


def test_whole_flight_of_a_saved_replan_equals_the_cli(coastal_town, cli, tmp_path):
    # A re-planned mission holds the flight before its start (flown_before); the trajectory that
    # continues it (the planned route) gets the whole flight, as evaluate --json gives it.
    first = riskplan.plan(coastal_town, solver="none", threads=1)
    again = riskplan.replan(first.mission, "planned", 10.0, solver="none", threads=1)
    saved = tmp_path / "replanned.yaml"
    riskplan.save_mission(again.mission, str(saved))
    expected = {t["name"]: t["whole_flight"]
                for t in cli("evaluate", str(saved), "--threads", "1")["trajectories"]}
    results = riskplan.evaluate(riskplan.load_mission(str(saved)), threads=1)
    continuing = [r for r in results if r.whole_flight is not None]
    assert [r.name for r in continuing] == [n for n, w in expected.items() if w is not None]
    # The new route and the rest of the old one, which the re-plan keeps as a baseline.
    assert len(continuing) == 2
    for r in continuing:
        assert r.whole_flight == expected[r.name]
        assert r.whole_flight["flown_s"] == pytest.approx(10.0, abs=1e-9)
        assert r.whole_flight["fatalities_per_mission"] == pytest.approx(
            r.whole_flight["flown_fatalities_per_mission"] + r.fatalities_per_mission, rel=1e-12)
    assert all(r.whole_flight is None for r in riskplan.evaluate(coastal_town, threads=1))
