"""riskplan.ballistic_descent (python/src/descent_bindings.cpp over risk/descent/ballistic_batch.hpp):
broadcasting, agreement with the scalar model (the CLI's descent ballistic) and refusals."""

import numpy as np
import pytest

import riskplan


def test_issue_example_shapes_and_broadcasting():
    n = 1000
    rng = np.random.default_rng(7)
    h = rng.uniform(10.0, 400.0, n)
    vx = rng.uniform(0.0, 30.0, n)
    vy = rng.uniform(-5.0, 5.0, n)
    d = riskplan.ballistic_descent(mass_kg=3.75, frontal_area_m2=0.1, drag_coef=np.full(n, 0.9),
                                   altitude_m=h, vx_mps=vx, vy_mps=vy, air_density_kgpm3=1.225,
                                   gravity_mps2=9.81)
    for key in ("distance_m", "time_s", "impact_speed_mps"):
        assert d[key].shape == (n,)
        assert np.all(np.isfinite(d[key]))
    grid = riskplan.ballistic_descent(3.75, 0.1, 0.9, h[:5, None], vx[None, :4], 1.0)
    assert grid["distance_m"].shape == (5, 4)
    assert grid["distance_m"][2, 3] == riskplan.ballistic_descent(3.75, 0.1, 0.9, h[2], vx[3],
                                                                  1.0)["distance_m"][()]


def test_strided_and_contiguous_inputs_give_the_same_numbers():
    h = np.linspace(5.0, 300.0, 400)
    a = riskplan.ballistic_descent(2.0, 0.05, 0.8, h[::2], 20.0, 0.0)
    b = riskplan.ballistic_descent(2.0, 0.05, 0.8, np.ascontiguousarray(h[::2]), 20.0, 0.0)
    np.testing.assert_array_equal(a["distance_m"], b["distance_m"])


def test_drag_free_limit_is_the_parabola():
    h = np.array([10.0, 100.0])
    d = riskplan.ballistic_descent(1.0, 0.1, 0.0, h, 15.0, 0.0, gravity_mps2=9.81)
    t = np.sqrt(2 * h / 9.81)
    np.testing.assert_allclose(d["time_s"], t, rtol=1e-12)  # closed form, rounding only
    np.testing.assert_allclose(d["distance_m"], 15.0 * t, rtol=1e-12)


def test_matches_the_ode_it_tabulates_within_the_table_error():
    # A fine explicit integration of m v' = m g - c|v|v as the reference (RK4, dt = 1e-4 s).
    m, area, cd, rho, g = 3.75, 0.1, 0.9, 1.225, 9.81
    c = 0.5 * rho * cd * area
    for h0, vx0, vy0 in [(100.0, 20.0, 0.0), (50.0, 10.0, -3.0), (300.0, 25.0, 2.0)]:
        y = np.array([0.0, 0.0, vx0, vy0])  # x, fallen, vx, vy (down)

        def f(s):
            speed = np.hypot(s[2], s[3])
            return np.array([s[2], s[3], -c / m * speed * s[2], g - c / m * speed * s[3]])

        dt, t = 1e-4, 0.0
        while y[1] < h0:
            k1 = f(y); k2 = f(y + dt / 2 * k1); k3 = f(y + dt / 2 * k2); k4 = f(y + dt * k3)
            prev = y
            y = y + dt / 6 * (k1 + 2 * k2 + 2 * k3 + k4)
            t += dt
        frac = (h0 - prev[1]) / (y[1] - prev[1])
        x_ref = prev[0] + frac * (y[0] - prev[0])
        d = riskplan.ballistic_descent(m, area, cd, h0, vx0, vy0, rho, g)
        # ballistic.hpp: the table is a few tenths of a percent from the ODE.
        assert d["distance_m"][()] == pytest.approx(x_ref, rel=5e-3)


def test_cli_descent_at_the_mean_equals_the_batch(cli):
    for h, vx, vy in [(100.0, 20.0, 0.0), (3.0, 28.0, -4.0), (2000.0, 5.0, 1.0)]:
        out = cli("descent", "ballistic", "--mass-kg", 3.75, "--frontal-area-m2", 0.1,
                  "--drag-coef", 0.9, "--altitude-m", h, "--vx-mps", vx, "--vy-mps", vy,
                  "--samples", 0)
        d = riskplan.ballistic_descent(3.75, 0.1, 0.9, h, vx, vy, velocities=True)
        assert d["distance_m"][()] == out["distance_m"]
        assert d["time_s"][()] == out["time_s"]
        assert d["impact_speed_mps"][()] == out["impact_speed_mps"]
        assert d["impact_vy_mps"][()] == out["impact_vy_mps"]


def test_bad_inputs_name_quantity_and_index():
    with pytest.raises(riskplan.InputError) as caught:
        riskplan.ballistic_descent(3.75, 0.1, 0.9, np.array([10.0, -1.0]), 20.0, 0.0)
    assert "altitude_m[1]" in str(caught.value)
    with pytest.raises(riskplan.InputError):
        riskplan.ballistic_descent(0.0, 0.1, 0.9, 10.0, 20.0, 0.0)
    with pytest.raises(ValueError):
        riskplan.ballistic_descent(3.75, 0.1, 0.9, np.array([np.nan]), 20.0, 0.0)
