"""riskplan.study (python/src/study_bindings.cpp): the rows of mission-planner study --json as
numpy columns."""

import numpy as np
import pytest

import riskplan


def test_study_rows_equal_the_cli(coastal_town, cli):
    expected = cli("study", "missions/examples/coastal_town.yaml", "--vary",
                   "altitude_m=30:90:30", "--vehicle", "Talon", "--vehicle", "Disco",
                   "--method", "dla,pof", "--threads", "1")["rows"]
    cols = riskplan.study(coastal_town, {"altitude_m": [30.0, 60.0, 90.0]},
                          vehicles=["Talon", "Disco"], methods=["dla", "pof"], threads=1,
                          dataframe=False)
    assert isinstance(cols, dict)
    assert len(cols["vehicle"]) == len(expected)
    for i, row in enumerate(expected):
        assert cols["vehicle"][i] == row["vehicle"]
        assert cols["trajectory"][i] == row["trajectory"]
        assert cols["method"][i] == row["method"]
        assert cols["event"][i] == row["event"]
        assert cols["altitude_m"][i] == row["altitude_m"]
        assert cols["fatalities_per_flight_hour"][i] == row["fatalities_per_flight_hour"]
        assert cols["fatalities_per_mission"][i] == row["fatalities_per_mission"]
        assert bool(cols["feasible"][i]) == row["feasible"]
        assert cols["error"][i] == row["error"]


def test_cli_strings_and_dicts_give_the_same_study(coastal_town):
    a = riskplan.study(coastal_town, "airspeed_mps=15,20", trajectory="A", dataframe=False)
    b = riskplan.study(coastal_town, {"airspeed_mps": np.array([15.0, 20.0])}, trajectory="A",
                       dataframe=False)
    np.testing.assert_array_equal(a["fatalities_per_mission"], b["fatalities_per_mission"])
    totals = a["event"] == "total"
    assert totals.sum() == 2
    assert list(a["airspeed_mps"][totals]) == [15.0, 20.0]


def test_dataframe_when_pandas_imports(coastal_town):
    pandas = pytest.importorskip("pandas")
    frame = riskplan.study(coastal_town, {"altitude_m": [40.0]}, trajectory="A")
    assert isinstance(frame, pandas.DataFrame)


def test_bad_vary_is_refused_with_the_cli_message(coastal_town):
    with pytest.raises(riskplan.InputError) as caught:
        riskplan.study(coastal_town, {"height": [1.0]})
    assert "unknown parameter 'height'" in str(caught.value)
    with pytest.raises(riskplan.InputError):
        riskplan.study(coastal_town, {"altitude_m": [-5.0]})


def test_progress_counts_up_and_an_exception_from_it_stops_the_study(coastal_town):
    seen = []
    riskplan.study(coastal_town, {"altitude_m": [30.0, 60.0, 90.0]}, vehicles=["Talon", "Disco"],
                   trajectory="A", dataframe=False, progress=lambda d, t: seen.append((d, t)))
    assert seen[-1] == (6, 6)
    assert [d for d, _ in seen] == sorted(d for d, _ in seen)

    calls = []

    def interrupt(done, total):
        calls.append(done)
        raise KeyboardInterrupt

    with pytest.raises(KeyboardInterrupt):
        riskplan.study(coastal_town, {"altitude_m": [30.0, 60.0, 90.0]}, trajectory="A",
                       progress=interrupt)
    assert len(calls) == 1  # no progress after the interrupt


def test_ctrl_c_during_a_long_study_stops_it_early(coastal_town):
    import _thread
    import threading

    seen = []
    timer = threading.Timer(0.05, _thread.interrupt_main)  # what Ctrl-C does
    timer.start()
    try:
        with pytest.raises(KeyboardInterrupt):
            riskplan.study(coastal_town, {"altitude_m": np.arange(30.0, 120.0, 1.0)},
                           vehicles=riskplan.vehicle_names(), methods=["dla", "pof"], threads=1,
                           dataframe=False, progress=lambda d, t: seen.append((d, t)))
    finally:
        timer.cancel()
    total = 90 * len(riskplan.vehicle_names())
    assert not seen or seen[-1][0] < total  # stopped before the end
    # The module is usable again afterwards.
    assert len(riskplan.study(coastal_town, {"altitude_m": [50.0]}, trajectory="A",
                              dataframe=False)["event"]) > 0


def test_map_and_wind_study_equals_the_cli_on_other_thread_counts(coastal_town, cli):
    expected = cli("study", "missions/examples/coastal_town.yaml", "--vary", "altitude_m=40,80",
                   "--vary", "wind_speed_mps=0,6", "--method", "map,dla", "--trajectory", "B",
                   "--threads", "2")["rows"]
    cols = riskplan.study(coastal_town, ["altitude_m=40,80", "wind_speed_mps=0,6"],
                          methods=["map", "dla"], trajectory="B", threads=1, dataframe=False)
    assert len(cols["event"]) == len(expected)
    for i, row in enumerate(expected):
        assert (cols["method"][i], cols["event"][i]) == (row["method"], row["event"])
        assert (cols["altitude_m"][i], cols["wind_speed_mps"][i]) == (row["altitude_m"],
                                                                       row["wind_speed_mps"])
        assert cols["fatalities_per_mission"][i] == row["fatalities_per_mission"]
