"""DMPs: reproduction, generalisation, degenerate goals, phase stopping, serialisation, input errors."""

from __future__ import annotations

import json

import numpy as np
import pytest

from petri_imitation.motion import DMP, MotionError, NotFittedError
from petri_imitation.motion.phase import SecondOrderPhase


def _demo(samples: int = 400) -> tuple[np.ndarray, float]:
    t = np.linspace(0.0, 1.0, samples)
    s = t**3 * (10 - 15 * t + 6 * t**2)
    y = np.column_stack([200.0 * s, 80.0 * np.sin(np.pi * s), 30.0 * s + 20.0 * np.sin(2 * np.pi * s)])
    return y, float(t[1])


@pytest.mark.parametrize("formulation", ["modern", "thesis"])
@pytest.mark.parametrize("method", ["ridge", "lwr"])
def test_reproduces_the_demonstration(formulation: str, method: str) -> None:
    y, dt = _demo()
    dmp = DMP(n_basis=30, formulation=formulation, method=method).fit(y, dt)
    assert dmp.weights_.shape == (3, 30)
    out = dmp.rollout()
    assert out.shape == y.shape
    # mm, on a 200 mm motion; the thesis's gating term is zero at the start, so its forcing
    # cannot shape the first instants and it reproduces less closely than the modern form
    limits = {("modern", "ridge"): 0.5, ("modern", "lwr"): 2.0, ("thesis", "ridge"): 8.0, ("thesis", "lwr"): 20.0}
    assert np.abs(out - y).max() < limits[(formulation, method)]


def test_moved_goal_keeps_the_shape_exactly_scaled() -> None:
    """With the amplitude policy, a new goal scales each DoF's motion about the start (a linear system)."""
    y, dt = _demo()
    dmp = DMP(n_basis=20).fit(y, dt)
    base = dmp.rollout()
    goal = dmp.goal_ + np.array([40.0, 0.0, -10.0])
    moved = dmp.rollout(goal=goal)
    k = (goal - dmp.y0_) / (dmp.goal_ - dmp.y0_)
    expected = dmp.y0_ + k * (base - dmp.y0_)
    assert np.abs(moved - expected).max() < 1e-6 * np.abs(base).max()
    assert np.abs(moved[-1] - goal).max() < 1.0  # arrives within 1 mm


def test_goal_equal_to_start_stays_bounded() -> None:
    """A loop (goal == start): moving the goal by 10 mm moves the motion by about 10 mm, no blow-up."""
    t = np.linspace(0.0, 1.0, 300)
    loop = np.column_stack([100.0 * np.sin(2 * np.pi * t), 50.0 * (1 - np.cos(2 * np.pi * t))])
    dmp = DMP(n_basis=20).fit(loop, float(t[1]))
    out = dmp.rollout(goal=dmp.goal_ + np.array([10.0, 0.0]))
    assert np.abs(out - loop).max() < 15.0
    assert np.isfinite(out).all()
    # a goal 1e-9 mm away from the start is the same case, not a division by almost zero
    near = loop.copy()
    near[-1, 0] += 1e-9
    out2 = DMP(n_basis=20).fit(near, float(t[1])).rollout(goal=near[-1] + 10.0)
    assert np.abs(out2).max() < 200.0


def test_new_duration_and_step() -> None:
    y, dt = _demo()
    dmp = DMP(n_basis=20).fit(y, dt)
    slow = dmp.rollout(duration=2.0, dt=0.01)
    assert slow.shape == (201, 3)
    base = dmp.rollout(dt=0.005)
    assert np.abs(slow - base).max() < 1.0  # the same path at half the speed: sample i is at the same phase


def test_short_recording_at_camera_rate_is_resampled() -> None:
    y, _ = _demo(13)  # 13 frames at 6 fps
    dmp = DMP(n_basis=5, formulation="thesis").fit(y, 1.0 / 6.0)
    assert dmp.weights_.shape == (3, 5)
    assert dmp.rollout().shape == (13, 3)


def test_thesis_gating_system() -> None:
    phase = SecondOrderPhase(alpha_v=6.0)
    s = np.linspace(0.0, 1.0, 11)
    x, v = phase.x(s), phase.gate(s)
    assert x[0] == 1.0 and v[0] == 0.0
    # tau v' = alpha_v (beta_v (0 - x) - v) and tau x' = v, in normalised time
    ds = 1e-6
    dx = (phase.x(s + ds) - phase.x(s - ds)) / (2 * ds)
    dv = (phase.gate(s + ds) - phase.gate(s - ds)) / (2 * ds)
    assert np.allclose(dx, v, atol=1e-5)
    assert np.allclose(dv, 6.0 * (1.5 * (0 - x) - v), atol=1e-4)


def test_thesis_forcing_target_is_equation_3_9() -> None:
    y, dt = _demo()
    dmp = DMP(n_basis=5, formulation="thesis", smoothing=0.0, min_samples=0).fit(y, dt)
    pos, vel = y, np.gradient(y, dt, axis=0)
    acc = np.gradient(vel, dt, axis=0)
    tau = dmp.duration_
    expected = tau**2 * acc / dmp.alpha_z + tau * vel - dmp.beta * (dmp.goal_ - pos)
    assert np.allclose(dmp._forcing_targets(pos, vel, acc, tau), expected)


def test_phase_stops_while_the_motion_is_held() -> None:
    y, dt = _demo()
    dmp = DMP(n_basis=20, alpha_err=1.0).fit(y, dt)
    run = dmp.start()
    held_at = dmp.y0_.copy()
    for _ in range(100):  # 1 s held at the start by a disturbance
        run.step(0.01, y_actual=held_at)
    assert run.s < 0.2  # unheld, the phase would be at 1.0 by now
    for _ in range(300):
        run.step(0.01, y_actual=run.y)
    assert np.abs(run.y - dmp.goal_).max() < 2.0


def test_json_round_trip() -> None:
    y, dt = _demo()
    dmp = DMP(n_basis=7, formulation="thesis").fit(y, dt)
    data = json.loads(json.dumps(dmp.to_dict()))
    assert {"formulation", "n_basis", "weights", "y0", "goal", "duration", "parameters"} <= set(data)
    copy = DMP.from_dict(data)
    assert np.array_equal(copy.rollout(), dmp.rollout())
    del data["weights"]
    with pytest.raises(MotionError, match="weights"):
        DMP.from_dict(data)


def test_bad_inputs_are_named() -> None:
    with pytest.raises(NotFittedError):
        DMP().rollout()
    with pytest.raises(MotionError, match="non-finite"):
        DMP().fit(np.array([[0.0], [np.nan], [1.0]]), 0.1)
    with pytest.raises(MotionError, match="dt"):
        DMP().fit(np.zeros((10, 2)), -1.0)
    with pytest.raises(MotionError, match="formulation"):
        DMP(formulation="other").fit(np.zeros((10, 2)), 0.1)
    dmp = DMP(n_basis=3).fit(np.linspace(0, 1, 20)[:, None], 0.1)
    with pytest.raises(MotionError, match="goal"):
        dmp.rollout(goal=[1.0, 2.0])


def test_constant_demonstration_gives_zero_weights_and_stays_put() -> None:
    dmp = DMP(n_basis=4).fit(np.full((30, 2), 5.0), 0.1)
    assert np.allclose(dmp.weights_, 0.0)
    assert np.allclose(dmp.rollout(), 5.0)


def test_fit_runs_on_one_blas_thread(monkeypatch):
    """Its products are small: a BLAS thread pool costs more than it saves (analysis/bench_dmp_threads.py)."""
    from threadpoolctl import threadpool_info

    from petri_imitation.motion import dmp as dmp_module

    seen: list[int] = []
    real = dmp_module.solve_weights

    def spy(*args, **kwargs):
        seen.extend(i["num_threads"] for i in threadpool_info() if i["user_api"] == "blas")
        return real(*args, **kwargs)

    monkeypatch.setattr(dmp_module, "solve_weights", spy)
    t = np.linspace(0.0, 1.0, 200)
    DMP(n_basis=20).fit(np.c_[t, t**2, np.sin(t)], 0.005)
    assert seen and set(seen) == {1}
