"""Missions and vehicles in Python (python/src/mission_bindings.cpp): load, layers as numpy with
their georeference, trajectories, missions built in code, save and load again."""

import numpy as np
import pytest

import riskplan


def test_loaded_mission_has_its_trajectories_layers_and_georeference(coastal_town):
    m = coastal_town
    assert m.name == "Coastal town"
    assert m.trajectory_names[:3] == ["A", "B", "C"]
    pop = m.population_ppm2
    assert pop.shape == (10, 10) and pop.dtype == np.float64
    west, cell, zero1, north, zero2, minus_cell = m.geotransform
    assert (cell, zero1, zero2, minus_cell) == (100.0, 0.0, 0.0, -100.0)
    assert (west, north) == (0.0, 1000.0)
    assert "Azimuthal" in m.crs or "aeqd" in m.proj
    assert m.vehicle.name == "Talon" and m.vehicle.mass_kg > 0
    assert "Coastal town" in repr(m)


def test_catalogue_vehicles_load_and_describe_themselves():
    names = riskplan.vehicle_names()
    assert "Talon" in names and len(names) >= 3
    for name in names:
        v = riskplan.vehicle(name)
        assert v.name == name
        d = v.to_dict()
        assert d["mass_kg"] == v.mass_kg and d["type"] in ("fixed_wing", "rotorcraft")
        assert name in repr(v)


def test_trajectory_as_arrays_and_with_vehicle_makes_a_copy(coastal_town):
    t = coastal_town.trajectory("A")
    assert t["primitives"].shape[1] == 4
    assert t["duration_s"] == pytest.approx(t["primitives"][:, 3].sum(), rel=1e-12)
    other = coastal_town.with_vehicle(riskplan.vehicle_names()[-1])
    assert other.vehicle.name == riskplan.vehicle_names()[-1]
    assert coastal_town.vehicle.name == "Talon"


def built():
    pop = np.full((20, 30), 1e-3)
    pop[5:10, 10:20] = 5e-3
    return riskplan.build_mission("built", reference=(40.0, 18.0, 0.0), vehicle="Talon",
                                  population_ppm2=pop, cell_m=10.0, north_m=200.0, west_m=0.0,
                                  start=(100.0, 20.0, -50.0, np.pi / 2), ballistic_per_h=1e-4)


def test_built_mission_evaluates_and_risk_scales_with_density():
    m = built()
    m.add_trajectory("east", np.array([[20.0, 0.0, 0.0, 10.0]]))
    (r,) = riskplan.evaluate(m, method="dla")
    assert r.fatalities_per_mission > 0
    pop = m.population_ppm2 * 2.0
    twice = riskplan.build_mission("built", reference=(40.0, 18.0, 0.0), vehicle="Talon",
                                   population_ppm2=pop, cell_m=10.0, north_m=200.0, west_m=0.0,
                                   start=(100.0, 20.0, -50.0, np.pi / 2), ballistic_per_h=1e-4)
    twice.add_trajectory("east", np.array([[20.0, 0.0, 0.0, 10.0]]))
    (r2,) = riskplan.evaluate(twice, method="dla")
    assert r2.fatalities_per_mission == pytest.approx(2 * r.fatalities_per_mission, rel=1e-12)


def test_trajectory_off_the_map_and_wrong_layer_shape_are_refused():
    m = built()
    with pytest.raises(riskplan.InputError) as caught:
        m.add_trajectory("far", np.array([[20.0, 0.0, 0.0, 100.0]]))
    assert "leaves the map" in str(caught.value)
    with pytest.raises(riskplan.InputError):
        riskplan.build_mission("x", reference=(40.0, 18.0, 0.0), vehicle="Talon",
                               population_ppm2=np.ones((4, 4)), cell_m=10.0, north_m=0.0,
                               west_m=0.0, start=(-5.0, 5.0, -50.0, 0.0),
                               sheltering=np.ones((3, 4)))


def test_saved_mission_loads_again_with_the_same_risk(coastal_town, tmp_path):
    out = tmp_path / "copy.yaml"
    riskplan.save_mission(coastal_town, str(out))
    again = riskplan.load_mission(str(out))
    assert again.trajectory_names == coastal_town.trajectory_names
    a = riskplan.evaluate(coastal_town, method="dla")
    b = riskplan.evaluate(again, method="dla")
    assert [r.fatalities_per_mission for r in a] == [r.fatalities_per_mission for r in b]


def test_save_refuses_to_overwrite_an_input(coastal_town):
    with pytest.raises(riskplan.InputError):
        riskplan.save_mission(coastal_town, coastal_town.file)


def test_ground_track_and_samples_follow_the_closed_form(coastal_town):
    t = coastal_town.trajectory("A")
    track = riskplan.ground_track(t["start"], t["primitives"], step_m=10.0)
    assert track.shape[1] == 2
    steps = np.hypot(*np.diff(track, axis=0).T)
    assert steps.sum() == pytest.approx(t["length_m"], rel=1e-3)  # chords of the arcs: shorter
    states = riskplan.sample_trajectory(t["start"], t["primitives"], step_s=1.0)
    assert states["time_s"][-1] == pytest.approx(t["duration_s"], abs=1e-9)
    assert states["north_m"][0] == t["start"][0] and states["east_m"][0] == t["start"][1]
    # A straight first primitive: 1 s covers airspeed x cos(gamma) metres.
    v, climb = t["primitives"][0, 0], t["primitives"][0, 1]
    moved = np.hypot(states["north_m"][1] - states["north_m"][0],
                     states["east_m"][1] - states["east_m"][0])
    if t["primitives"][0, 2] == 0.0:
        assert moved == pytest.approx(np.sqrt(v * v - climb * climb), rel=1e-9)
