"""Dynamic movement primitives, vectorised over degrees of freedom, in two formulations.

Transformation system, one per DoF, with ``tau`` the duration in seconds::

    tau z' = alpha_z (beta_z (g - y) - z) + c f(s)      tau y' = z

``formulation="modern"`` (default, Ijspeert et al. 2013): phase ``x = exp(-alpha_x s)``,
``f = x sum_i w_i psi_i / sum_i psi_i`` and ``c = 1``. ``formulation="thesis"``: the
thesis's second-order gating system (equations 3.4 to 3.11), ``f = v sum_i w_i psi_i /
sum_i psi_i`` with the gating term ``v`` and ``c = alpha_z``, which is the system whose
forcing target is the thesis's equation 3.9, ``f = tau^2 y''/alpha_z + tau y' - beta_z (g - y)``.
``s = t / tau`` is normalised time; the basis functions sit at fixed phases, so a DMP has
``n_basis`` weights per DoF whatever its duration and weight vectors of different motions
compare.

Goal-scaling policy (``scaling="amplitude"``, the default): at rollout the forcing term of
DoF ``d`` is multiplied by ``k_d = (g_d - y0_d) / (G_d - Y0_d)`` (new over demonstrated
amplitude) when the demonstrated amplitude is at least ``scale_tol`` of that DoF's
demonstrated range; otherwise ``k_d = 1`` and the demonstrated shape is kept unscaled while
the spring term carries it to the new goal. A demonstration whose goal (nearly) equals its
start therefore never divides by (nearly) zero: a 1 cm goal change moves the motion by
about 1 cm. ``scaling="none"`` always uses ``k = 1``.

Phase stopping: :meth:`DMP.start` returns a :class:`DMPRun` whose ``step(dt, y_actual)``
slows normalised time by ``1 / (1 + alpha_err |y_actual - y|^2)`` while a disturbance
holds the motion back, so the plan waits and resumes where it stopped.
"""

from __future__ import annotations

from typing import Any

import numpy as np
from sklearn.base import BaseEstimator

from ..learners import check_memory, one_blas_thread
from ._validate import as_trajectory
from .errors import MotionError, NotFittedError
from .fitting import derivatives, resample, solve_weights
from .phase import Phase, make_phase

__all__ = ["DMP", "DMPRun"]

_FORMULATIONS = ("modern", "thesis")
#: The constructor's parameters in the order ``to_dict`` writes them.
_PARAMETER_ORDER = ("n_basis", "formulation", "alpha_z", "beta_z", "method", "reg", "smoothing", "min_samples",
                    "scaling", "scale_tol", "overlap", "alpha_err", "phase_parameters")


def _expm(matrix: np.ndarray) -> np.ndarray:
    """Matrix exponential of a small matrix by scaling and squaring with a 14-term Taylor series."""
    norm = float(np.abs(matrix).sum(axis=1).max())
    squarings = max(0, int(np.ceil(np.log2(norm))) + 1) if norm > 0.5 else 0
    scaled = matrix / (2.0**squarings)
    result = np.eye(len(matrix))
    term = np.eye(len(matrix))
    for k in range(1, 15):
        term = term @ scaled / k
        result = result + term
    for _ in range(squarings):
        result = result @ result
    return result


def _is_number(value: Any) -> bool:
    """A real number (a bool or a string is not), NaN included: the range tests refuse NaN."""
    return isinstance(value, int | float | np.integer | np.floating) and not isinstance(value, bool)


class DMP(BaseEstimator):
    """A dynamic movement primitive over ``D`` DoFs with ``n_basis`` weights each.

    A scikit-learn estimator for its parameters (``get_params``, ``set_params``, ``clone``);
    ``fit(y, dt)`` learns one demonstration and its time step, so it is not a model of
    many samples (``check_estimator`` does not apply, see docs/motion.md).

    Parameters: ``n_basis`` basis functions per DoF; ``formulation`` ``"modern"`` or
    ``"thesis"``; ``alpha_z`` (1/s, scaled by ``tau``) and ``beta_z`` (default
    ``alpha_z / 4``, critically damped); ``method`` ``"ridge"`` or ``"lwr"`` with ridge
    ``reg``; ``smoothing`` the Savitzky-Golay window as a fraction of the motion;
    ``min_samples``: shorter recordings are resampled by a cubic spline to this many
    samples before fitting; ``scaling`` and ``scale_tol`` the goal-scaling policy above;
    ``overlap`` of neighbouring basis functions; ``alpha_err`` the phase-stopping gain
    (1 / units^2). Fitted attributes: ``weights_`` (D, n_basis), ``y0_`` and ``goal_`` (D,),
    ``duration_`` and ``dt_`` (s), ``velocity0_`` (D,), ``range_`` (D,).
    """

    def __init__(
        self,
        n_basis: int = 10,
        formulation: str = "modern",
        *,
        alpha_z: float = 25.0,
        beta_z: float | None = None,
        method: str = "ridge",
        reg: float = 1e-6,
        smoothing: float = 0.05,
        min_samples: int = 100,
        scaling: str = "amplitude",
        scale_tol: float = 0.1,
        overlap: float = 0.5,
        alpha_err: float = 0.0,
        phase_parameters: dict[str, float] | None = None,
    ) -> None:
        self.n_basis = n_basis
        self.formulation = formulation
        self.alpha_z = alpha_z
        self.beta_z = beta_z
        self.method = method
        self.reg = reg
        self.smoothing = smoothing
        self.min_samples = min_samples
        self.scaling = scaling
        self.scale_tol = scale_tol
        self.overlap = overlap
        self.alpha_err = alpha_err
        self.phase_parameters = phase_parameters

    # -- set-up -----------------------------------------------------------------------
    def _check_params(self) -> None:
        if self.formulation not in _FORMULATIONS:
            raise MotionError(f"formulation must be 'modern' or 'thesis', got {self.formulation!r}")
        if not isinstance(self.n_basis, int | np.integer) or self.n_basis < 1:
            raise MotionError(f"n_basis must be a positive integer, got {self.n_basis!r}")
        if self.scaling not in ("amplitude", "none"):
            raise MotionError(f"scaling must be 'amplitude' or 'none', got {self.scaling!r}")
        if not (_is_number(self.alpha_z) and 0 < self.alpha_z < np.inf):
            raise MotionError(f"alpha_z must be a positive finite number, got {self.alpha_z!r}")
        if self.beta_z is not None and not (_is_number(self.beta_z) and 0 < self.beta_z < np.inf):
            raise MotionError(f"beta_z must be None (alpha_z / 4) or a positive finite number, got {self.beta_z!r}")
        if not _is_number(self.overlap) or not 0 < self.overlap < 1:
            raise MotionError(f"overlap must lie in (0, 1), got {self.overlap!r}")
        for name, value, high in (("reg", self.reg, np.inf), ("smoothing", self.smoothing, 1.0),
                                  ("scale_tol", self.scale_tol, np.inf), ("alpha_err", self.alpha_err, np.inf)):
            if not (_is_number(value) and 0 <= value < np.inf and value <= high):
                bound = "[0, 1]" if high == 1.0 else "[0, inf)"
                raise MotionError(f"{name} must be a finite number in {bound}, got {value!r}")
        if isinstance(self.min_samples, bool) or not isinstance(self.min_samples, int | np.integer) \
                or self.min_samples < 0:
            raise MotionError(f"min_samples must be a whole number >= 0, got {self.min_samples!r}")

    @property
    def beta(self) -> float:
        """``beta_z`` in use (``alpha_z / 4`` unless given)."""
        return self.alpha_z / 4.0 if self.beta_z is None else float(self.beta_z)

    @property
    def phase(self) -> Phase:
        return make_phase(self.formulation, self.phase_parameters)

    @property
    def _coupling(self) -> float:
        return 1.0 if self.formulation == "modern" else float(self.alpha_z)

    # -- fitting -----------------------------------------------------------------------
    def fit(self, y: Any, dt: float) -> DMP:
        """Learn the weights from one demonstration ``y`` (shape (samples, dofs)) sampled every ``dt`` s.

        Runs on one BLAS thread (:func:`~petri_imitation.learners.one_blas_thread`): its products
        are small, and a thread pool costs more than it saves (``analysis/bench_dmp_threads.py``).
        """
        with one_blas_thread():
            return self._fit(y, dt)

    def _fit(self, y: Any, dt: float) -> DMP:
        self._check_params()
        if not (isinstance(dt, int | float | np.floating) and dt > 0):
            raise MotionError(f"dt must be a positive number of seconds, got {dt!r}")
        y = as_trajectory(y, "y", min_samples=3)
        self.dt_ = float(dt)
        self.duration_ = (len(y) - 1) * float(dt)
        step = float(dt)
        if len(y) < self.min_samples:
            y, step = resample(y, step, self.min_samples)
        n, dofs = len(y), y.shape[1]
        check_memory(8.0 * (3 * n * self.n_basis + 2 * self.n_basis**2 + n * (3 * dofs + 2)),
                     f"DMP.fit with {self.n_basis:,} basis functions on {n:,} samples of {dofs} DoF (the "
                     f"{n:,} x {self.n_basis:,} design and the {self.n_basis:,} x {self.n_basis:,} normal equations)",
                     "use fewer basis functions (n_basis: tens are usual)")
        pos, vel, acc = derivatives(y, step, self.smoothing)
        tau = self.duration_
        self.y0_, self.goal_ = pos[0].copy(), pos[-1].copy()
        self.velocity0_ = vel[0].copy()
        self.range_ = np.ptp(pos, axis=0)
        s = np.linspace(0.0, 1.0, len(pos))
        targets = self._forcing_targets(pos, vel, acc, tau)
        phase = self.phase
        centres, widths = phase.centres_widths(self.n_basis, self.overlap)
        psi = phase.activations(s, centres, widths)
        self.weights_ = solve_weights(psi, phase.gate(s), targets, self.method, self.reg)
        return self

    def _forcing_targets(self, pos: np.ndarray, vel: np.ndarray, acc: np.ndarray, tau: float) -> np.ndarray:
        spring = self.alpha_z * (self.beta * (self.goal_[None, :] - pos) - tau * vel)
        return np.asarray((tau * tau * acc - spring) / self._coupling)

    def _check_fitted(self) -> None:
        if not hasattr(self, "weights_"):
            raise NotFittedError("this DMP is not fitted yet: call fit(y, dt) or from_dict first")

    # -- rollout -----------------------------------------------------------------------
    def scale_factors(self, y0: np.ndarray, goal: np.ndarray) -> np.ndarray:
        """Per-DoF forcing scale ``k`` (shape (D,)) for a rollout from ``y0`` to ``goal`` (policy above)."""
        self._check_fitted()
        if self.scaling == "none":
            return np.ones_like(self.goal_)
        demo = self.goal_ - self.y0_
        enough = np.abs(demo) >= np.maximum(self.scale_tol * self.range_, 1e-12)
        safe = np.where(enough, demo, 1.0)
        return np.where(enough, (goal - y0) / safe, 1.0)

    def forcing(self, s: np.ndarray) -> np.ndarray:
        """Learned forcing term at normalised times ``s`` (shape (T,)), unscaled, shape (T, D)."""
        self._check_fitted()
        phase = self.phase
        centres, widths = phase.centres_widths(self.n_basis, self.overlap)
        return np.asarray(phase.basis(np.asarray(s, dtype=np.float64), centres, widths) @ self.weights_.T)

    def _endpoints(self, y0: Any, goal: Any) -> tuple[np.ndarray, np.ndarray]:
        dofs = self.weights_.shape[0]
        start = self.y0_ if y0 is None else np.asarray(y0, dtype=np.float64).reshape(-1)
        end = self.goal_ if goal is None else np.asarray(goal, dtype=np.float64).reshape(-1)
        for name, value in (("y0", start), ("goal", end)):
            if value.shape != (dofs,) or not np.all(np.isfinite(value)):
                raise MotionError(f"{name} must be {dofs} finite numbers, got {value.tolist()}")
        return start, end

    def rollout(
        self, y0: Any = None, goal: Any = None, duration: float | None = None, dt: float | None = None,
        *, max_memory_mb: float | None = None,
    ) -> np.ndarray:
        """Positions from ``y0`` to ``goal`` over ``duration`` s sampled every ``dt`` s, shape (samples, D).

        Defaults are the demonstration's start, goal, duration and step. The linear part is
        integrated exactly (matrix exponential) with the forcing held over sub-steps of at
        most ``duration / 400``. A roll-out whose arrays (the samples and the forcing at every
        sub-step, about ``(n_basis + 2 D + 1)`` floats per sub-step) would pass
        ``max_memory_mb`` (default 3/4 of the RAM) is refused before they exist.
        """
        self._check_fitted()
        start, end = self._endpoints(y0, goal)
        tau = self.duration_ if duration is None else float(duration)
        step = self.dt_ if dt is None else float(dt)
        if not (np.isfinite(tau) and np.isfinite(step) and tau > 0 and step > 0):
            raise MotionError(f"duration and dt must be positive seconds, got {tau} and {step}")
        samples = tau / step + 1
        sub_steps = max(1.0, np.ceil(step / (tau / 400.0))) * max(samples - 1, 0)
        dofs = start.size
        check_memory(8.0 * (sub_steps * (self.n_basis + 2 * dofs + 1) + samples * dofs),
                     f"DMP.rollout of {tau:g} s every {step:g} s ({samples:,.0f} samples of {dofs} DoF)",
                     "use a larger dt (samples = duration / dt + 1), or raise max_memory_mb", max_memory_mb)
        n_out = int(round(tau / step)) + 1
        sub = max(1, int(np.ceil(step / (tau / 400.0))))
        h = step / sub
        k = self.scale_factors(start, end)
        s_mid = (np.arange((n_out - 1) * sub) + 0.5) * h / tau
        force = self._coupling * self.forcing(s_mid) * k[None, :]
        phi, gamma = self._propagator(tau, h)
        state = np.vstack([start - end, tau * self.velocity0_ * k * self.duration_ / tau])
        out = np.empty((n_out, start.size))
        out[0] = start
        for i in range(n_out - 1):
            for j in range(sub):
                state = phi @ state + gamma[:, None] * force[i * sub + j][None, :]
            out[i + 1] = state[0] + end
        return out

    def _propagator(self, tau: float, h: float) -> tuple[np.ndarray, np.ndarray]:
        """Exact step ``h`` of ``d/dt [e, z] = A [e, z] + B f`` (``e = y - g``): ``Phi`` (2, 2) and ``Gamma`` (2,)."""
        a, b = self.alpha_z, self.beta
        block = np.zeros((3, 3))
        block[0, 1] = 1.0 / tau
        block[1, 0] = -a * b / tau
        block[1, 1] = -a / tau
        block[1, 2] = 1.0 / tau
        m = _expm(block * h)
        return m[:2, :2], m[:2, 2]

    def start(self, y0: Any = None, goal: Any = None, duration: float | None = None) -> DMPRun:
        """A step-by-step run from ``y0`` to ``goal`` that honours phase stopping."""
        self._check_fitted()
        begin, end = self._endpoints(y0, goal)
        return DMPRun(self, begin, end, self.duration_ if duration is None else float(duration))

    # -- features and storage ---------------------------------------------------------------
    def features(self) -> np.ndarray:
        """The weights as one feature vector, shape (D * n_basis,), DoF-major."""
        self._check_fitted()
        return np.asarray(self.weights_.ravel())

    def to_dict(self) -> dict[str, Any]:
        """A plain-JSON description: ``formulation``, ``n_basis``, ``weights`` (D lists of n_basis),
        ``y0``, ``goal``, ``duration`` (s), ``dt`` (s) and ``parameters`` (every other setting and
        the demonstration's ``velocity0`` and ``range``). :meth:`from_dict` restores an equal DMP."""
        self._check_fitted()
        params = self.get_params()
        parameters = {key: params[key] for key in _PARAMETER_ORDER if key not in ("n_basis", "formulation")}
        parameters.update(velocity0=self.velocity0_.tolist(), range=self.range_.tolist(), beta_z_used=self.beta)
        return {
            "type": "petri_imitation.motion.DMP",
            "version": 1,
            "formulation": self.formulation,
            "n_basis": int(self.n_basis),
            "weights": self.weights_.tolist(),
            "y0": self.y0_.tolist(),
            "goal": self.goal_.tolist(),
            "duration": float(self.duration_),
            "dt": float(self.dt_),
            "parameters": parameters,
        }

    @classmethod
    def from_dict(cls, data: dict[str, Any]) -> DMP:
        """The DMP described by ``data`` (from :meth:`to_dict`); :class:`MotionError` names a missing or bad field."""
        try:
            parameters = dict(data["parameters"])
            velocity0 = np.asarray(parameters.pop("velocity0"), dtype=np.float64)
            value_range = np.asarray(parameters.pop("range"), dtype=np.float64)
            parameters.pop("beta_z_used", None)
            dmp = cls(n_basis=int(data["n_basis"]), formulation=str(data["formulation"]), **parameters)
            dmp._check_params()
            weights = np.asarray(data["weights"], dtype=np.float64)
            y0, goal = np.asarray(data["y0"], dtype=np.float64), np.asarray(data["goal"], dtype=np.float64)
            duration, dt = float(data["duration"]), float(data["dt"])
        except (KeyError, TypeError, ValueError) as exc:
            raise MotionError(f"not a DMP description: {type(exc).__name__}: {exc}") from None
        dofs = weights.shape[0] if weights.ndim == 2 else -1
        if weights.ndim != 2 or weights.shape[1] != dmp.n_basis:
            raise MotionError(f"weights must have shape (dofs, {dmp.n_basis}), got {weights.shape}")
        for name, value in (("y0", y0), ("goal", goal), ("velocity0", velocity0), ("range", value_range)):
            if value.shape != (dofs,):
                raise MotionError(f"{name} must hold {dofs} numbers, got shape {value.shape}")
        if not (duration > 0 and dt > 0):
            raise MotionError(f"duration and dt must be positive, got {duration} and {dt}")
        dmp.weights_, dmp.y0_, dmp.goal_ = weights, y0, goal
        dmp.duration_, dmp.dt_, dmp.velocity0_, dmp.range_ = duration, dt, velocity0, value_range
        return dmp


class DMPRun:
    """One execution of a fitted DMP, advanced by :meth:`step`; ``s`` is normalised time."""

    def __init__(self, dmp: DMP, y0: np.ndarray, goal: np.ndarray, duration: float) -> None:
        if not duration > 0:
            raise MotionError(f"duration must be positive seconds, got {duration}")
        self.dmp, self.goal, self.duration = dmp, goal, duration
        self.k = dmp.scale_factors(y0, goal)
        self.s = 0.0
        self.state = np.vstack([y0 - goal, np.zeros_like(y0)])

    @property
    def y(self) -> np.ndarray:
        """Current desired position, shape (D,)."""
        return np.asarray(self.state[0] + self.goal)

    def step(self, dt: float, y_actual: Any = None) -> np.ndarray:
        """Advance by ``dt`` s; a measured ``y_actual`` far from the plan slows the phase. Returns ``y``."""
        slow = 1.0
        if y_actual is not None and self.dmp.alpha_err > 0:
            error = np.asarray(y_actual, dtype=np.float64).reshape(-1) - self.y
            slow = 1.0 / (1.0 + self.dmp.alpha_err * float(error @ error))
        h = dt * slow
        if h <= 0:
            return self.y
        phi, gamma = self.dmp._propagator(self.duration, h)
        s_mid = np.array([self.s + 0.5 * h / self.duration])
        force = self.dmp._coupling * self.dmp.forcing(s_mid)[0] * self.k
        self.state = phi @ self.state + gamma[:, None] * force[None, :]
        self.s += h / self.duration
        return self.y
