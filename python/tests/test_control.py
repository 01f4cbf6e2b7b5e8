"""One MPC problem from Python: strata.MpcProblem and strata.solve."""

import math

import numpy as np
import pytest

import strata


def straight_reference(x0, speed, horizon, dt):
    """y(t_k+1) .. y(t_k+H) along the heading (φ from +y towards +x) at `speed`."""
    x, y, phi = x0
    steps = np.arange(1, horizon + 1) * speed * dt
    return np.column_stack([x + steps * math.sin(phi), y + steps * math.cos(phi), np.full(horizon, phi)])


@pytest.fixture(scope="module")
def kitchen():
    return strata.kitchen()


def test_the_native_solver_follows_a_free_reference(kitchen):
    x0 = kitchen.robot_start
    probe = strata.MpcProblem(scenario=kitchen, x0=x0)
    h, dt = probe.horizon, probe.dt_s
    ref = straight_reference(x0, 0.3, h, dt)
    problem = strata.MpcProblem(scenario=kitchen, x0=x0, reference=ref)
    assert problem.validate() == ""
    r = strata.solve(problem)
    assert r.ok and r.status in ("optimal", "feasible") and not r.used_fallback
    assert r.inputs.shape == (h, 2) and r.states.shape == (h + 1, 3)
    assert np.allclose(r.states[0], x0)
    (v_lo, v_hi), (w_lo, w_hi) = problem.input_bounds
    assert np.all((r.inputs[:, 0] >= v_lo - 1e-12) & (r.inputs[:, 0] <= v_hi + 1e-12))
    assert np.all((r.inputs[:, 1] >= w_lo - 1e-12) & (r.inputs[:, 1] <= w_hi + 1e-12))
    # It follows: the end of the prediction is near the end of the reference.
    assert np.linalg.norm(r.states[-1, :2] - ref[-1, :2]) < 0.05
    assert r.cause["kind"] == "none" and r.max_violation <= 1e-9


def test_a_person_on_the_way_is_kept_outside_its_forbidden_circle(kitchen):
    x0 = kitchen.robot_start
    probe = strata.MpcProblem(scenario=kitchen, x0=x0)
    h, dt = probe.horizon, probe.dt_s
    ref = straight_reference(x0, 1.0, h, dt)
    person_at = ref[-1, :2]  # standing where the reference ends
    radius = 0.25
    positions = np.repeat(person_at[None, :], h + 1, axis=0)
    problem = strata.MpcProblem(scenario=kitchen, x0=x0, reference=ref, persons=[(radius, positions)])
    assert problem.num_persons == 1
    free = strata.solve(strata.MpcProblem(scenario=kitchen, x0=x0, reference=ref))
    r = strata.solve(problem, solver="native")
    assert r.ok
    needed = problem.robot_radius_m + radius + problem.person_margin_m
    clearance = np.linalg.norm(r.states[1:, :2] - person_at, axis=1)
    assert clearance.min() >= needed - 1e-6
    # Without the person the robot would have driven into the circle: the constraint binds.
    assert np.linalg.norm(free.states[1:, :2] - person_at, axis=1).min() < needed
    assert r.cost > free.cost


def test_every_registered_solver_answers(kitchen):
    x0 = kitchen.robot_start
    h = strata.MpcProblem(scenario=kitchen, x0=x0).horizon
    ref = straight_reference(x0, 0.3, h, 0.1)
    assert "native" in strata.mpc_solvers()
    for name in strata.mpc_solvers():
        r = strata.solve(strata.MpcProblem(scenario=kitchen, x0=x0, reference=ref), solver=name)
        assert r.inputs.shape == (h, 2), name
        assert r.ok, (name, r.status, r.message)


def test_bad_problems_are_refused_with_the_braking_fallback(kitchen):
    problem = strata.MpcProblem(scenario=kitchen, x0=(float("nan"), 0.0, 0.0))
    r = strata.solve(problem)
    assert r.status == "invalid_problem" and r.used_fallback and r.message
    assert np.all(r.inputs[:, 0] == 0.0)
    with pytest.raises(strata.InputError):
        strata.solve(strata.MpcProblem(scenario=kitchen, x0=kitchen.robot_start), solver="guess")
    with pytest.raises(ValueError, match="reference"):
        strata.MpcProblem(scenario=kitchen, x0=kitchen.robot_start, reference=np.zeros((3, 3)))
    with pytest.raises(ValueError, match="positions"):
        strata.MpcProblem(scenario=kitchen, x0=kitchen.robot_start, persons=[(0.25, np.zeros((2, 2)))])


def test_settings_reach_the_problem(kitchen):
    p = strata.MpcProblem(scenario=kitchen, x0=kitchen.robot_start, settings={"control.horizon": 15})
    assert p.horizon == 15 and p.reference.shape == (15, 3)
