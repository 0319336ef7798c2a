"""riskplan.plan (python/src/plan_bindings.cpp): the route equals mission-planner plan --json's,
with the CLI's defaults."""

import pytest

import riskplan


@pytest.mark.parametrize("solver", ["nlopt", "none"])
def test_planned_route_equals_the_cli(coastal_town, cli, solver):
    expected = cli("plan", "missions/examples/coastal_town.yaml", "--solver", solver,
                   "--threads", "1")
    p = riskplan.plan(coastal_town, solver=solver, threads=1)
    assert p.status == expected["status"] == "planned"
    planned = expected["planned"]
    assert p.fatalities_per_mission == planned["fatalities_per_mission"]
    assert p.fatalities_per_flight_hour == planned["fatalities_per_flight_hour"]
    assert p.duration_s == planned["duration_s"]
    assert p.feasible == planned["feasible"]
    rows = [[q["airspeed_mps"], q["climb_rate_mps"], q["turn_rate_radps"], q["duration_s"]]
            for q in planned["primitives"]]
    assert p.primitives.tolist() == rows
    assert p.lattice["expanded"] == expected["lattice"]["expanded"]
    assert p.nlp["status"] == expected["nlp"]["status"]
    if solver != "none":
        assert p.nlp["rounds"] == expected["nlp"]["rounds"]
        assert p.nlp["round_log"] == expected["nlp"]["round_log"]


def test_planned_mission_holds_the_route_and_scores_the_same(coastal_town):
    p = riskplan.plan(coastal_town, solver="none")
    assert p.mission.trajectory_names[0] == "planned"
    (r,) = riskplan.evaluate(p.mission, trajectory="planned")
    assert r.fatalities_per_mission == p.fatalities_per_mission
    assert "planned" in repr(p)


def test_mission_without_goal_and_conflicting_options_are_refused(coastal_town):
    with pytest.raises(riskplan.InputError):
        riskplan.plan(coastal_town, lambda_per_s=0.0, risk_budget_per_h=1e-4)
    import numpy as np
    m = riskplan.build_mission("nogoal", reference=(40.0, 18.0, 0.0), vehicle="Talon",
                               population_ppm2=np.full((10, 10), 1e-3), cell_m=10.0,
                               north_m=100.0, west_m=0.0, start=(50.0, 50.0, -50.0, 0.0))
    with pytest.raises(riskplan.InputError) as caught:
        riskplan.plan(m)
    assert "goal" in str(caught.value)



def test_ctrl_c_stops_a_plan_and_the_module_plans_again(coastal_town):
    # The city crossing's plan with the NLP takes seconds; Ctrl-C 0.3 s in raises
    # KeyboardInterrupt (the planner stops at its next checkpoint: every 4096 lattice expansions
    # and before each NLP round, tests/optimizer/plan_pipeline_test.cpp), and the module works
    # afterwards.
    import _thread
    import pathlib
    import threading

    root = pathlib.Path(__file__).resolve().parents[2]
    city = riskplan.load_mission(str(root / "missions/examples/city_crossing.yaml"))
    timer = threading.Timer(0.3, _thread.interrupt_main)  # what Ctrl-C does
    timer.start()
    try:
        with pytest.raises(KeyboardInterrupt):
            riskplan.plan(city, solver="nlopt", threads=1)
    finally:
        timer.cancel()
    assert riskplan.plan(coastal_town, solver="none").status == "planned"


def test_replan_equals_the_cli_from_state(cli, tmp_path):
    # Plan the city crossing, save the planned mission, and re-plan 60 s along the route: the
    # module and `mission-planner plan --from-state planned@60` give the same route, bit for bit.
    import pathlib

    root = pathlib.Path(__file__).resolve().parents[2]
    city = riskplan.load_mission(str(root / "missions/examples/city_crossing.yaml"))
    first = riskplan.plan(city, solver="none", threads=1)
    saved = tmp_path / "planned.yaml"
    riskplan.save_mission(first.mission, str(saved))
    # The CLI reads the saved file, so the module re-plans the same file's mission.
    again = riskplan.replan(riskplan.load_mission(str(saved)), "planned", 60.0, solver="none",
                            threads=1)
    expected = cli("plan", str(saved), "--solver", "none", "--threads", "1",
                   "--from-state", "planned@60")
    assert again.status == expected["status"] == "planned"
    assert again.fatalities_per_mission == expected["planned"]["fatalities_per_mission"]
    assert again.duration_s == expected["planned"]["duration_s"]
    assert again.start[0] == expected["from_state"]["north_m"]
    assert "planned from 60 s" in again.mission.trajectory_names
    # The re-planned mission holds the 60 s flown, and a per-mission budget covers the whole
    # flight, as in the CLI: the route gets what the flown part left of it.
    assert first.mission.flown_before is None
    assert again.mission.flown_before["duration_s"] == pytest.approx(60.0, abs=1e-9)
    assert again.mission.flown_before["start"] == first.mission.start
    flown = expected["whole_flight"]["flown_fatalities_per_mission"]
    budget = flown + 2.0 * first.fatalities_per_mission  # room for the rest of the flight
    within = riskplan.replan(riskplan.load_mission(str(saved)), "planned", 60.0, solver="none",
                             threads=1, risk_budget_per_mission=budget)
    expected_within = cli("plan", str(saved), "--solver", "none", "--threads", "1",
                          "--from-state", "planned@60", "--risk-budget-per-mission", str(budget))
    assert within.fatalities_per_mission == expected_within["planned"]["fatalities_per_mission"]
    left = expected_within["whole_flight"]["risk_budget_per_mission_left"]
    assert left == pytest.approx(budget - flown, rel=1e-12)
    assert within.fatalities_per_mission <= left
    with pytest.raises(riskplan.InputError, match="no trajectory named"):
        riskplan.replan(first.mission, "nope", 1.0, solver="none")
    # repair_first=True is --repair-first: the same route, and the NLP block says which start won
    # and whether the new lattice route was refined; without a solver it is refused.
    quick = riskplan.replan(riskplan.load_mission(str(saved)), "planned", 60.0, solver="nlopt",
                            nlp_iterations=20, threads=1, repair_first=True)
    expected = cli("plan", str(saved), "--solver", "nlopt", "--nlp-iterations", "20",
                   "--threads", "1", "--from-state", "planned@60", "--repair-first")
    assert quick.fatalities_per_mission == expected["planned"]["fatalities_per_mission"]
    assert quick.nlp["started_from"] == expected["nlp"]["started_from"]
    assert quick.nlp["reference_route"] == (expected["reference_route"] or "")
    assert quick.nlp["lattice_route_refined"] == expected["nlp"]["lattice_route_refined"]
    assert quick.lattice["status"] == expected["lattice"]["status"] == "found"
    with pytest.raises(riskplan.InputError, match="repair_first"):
        riskplan.replan(first.mission, "planned", 60.0, solver="none", repair_first=True)


def test_a_plan_of_a_planned_mission_renames_the_earlier_route_as_the_cli(coastal_town, tmp_path):
    # The answer's mission holds the new route as "planned"; the earlier one is renamed, as the
    # CLI renames it, so that the mission saves to a file that loads again (re-plans chain).
    first = riskplan.plan(coastal_town, solver="none", threads=1)
    again = riskplan.replan(first.mission, "planned", 10.0, solver="none", threads=1)
    names = again.mission.trajectory_names
    assert names.count("planned") == 1
    assert "planned (earlier)" in names
    saved = tmp_path / "chained.yaml"
    riskplan.save_mission(again.mission, str(saved))
    assert riskplan.load_mission(str(saved)).trajectory_names == names
    third = riskplan.plan(again.mission, solver="none", threads=1)
    assert third.mission.trajectory_names.count("planned") == 1
    assert "planned (earlier) (2)" in third.mission.trajectory_names
