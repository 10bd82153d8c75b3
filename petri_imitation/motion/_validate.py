"""Input checks shared by the motion learners: arrays of finite floats with the expected shape."""

from __future__ import annotations

from typing import Any

import numpy as np

from .errors import MotionError

__all__ = ["as_trajectory", "as_features", "as_square"]


class _NotNumericError(MotionError, TypeError):
    """Input holding something that is not a number (also a ``TypeError``, as numpy's own)."""


def _finite_float(data: Any, name: str) -> np.ndarray:
    if hasattr(data, "tocsr") or hasattr(data, "todense"):  # scipy.sparse, without importing it
        raise MotionError(f"{name}: sparse input is not supported; give a dense array (X.toarray())")
    try:
        raw = np.asarray(data)
    except (TypeError, ValueError) as exc:
        raise MotionError(f"{name} is not an array: {exc}") from None
    if np.iscomplexobj(raw):
        raise MotionError(f"{name}: Complex data not supported (got complex values)")
    try:
        array = np.asarray(raw, dtype=np.float64)
    except TypeError as exc:
        raise _NotNumericError(f"{name} must be numeric: {exc}") from None
    except ValueError as exc:
        raise MotionError(f"{name} must be numeric: {exc}") from None
    if not np.all(np.isfinite(array)):
        bad = np.argwhere(~np.isfinite(array))[0]
        raise MotionError(f"{name} holds a non-finite value (NaN or inf) at index {tuple(int(i) for i in bad)}")
    return array


def as_trajectory(y: Any, name: str = "y", min_samples: int = 2) -> np.ndarray:
    """``y`` as a float64 array of shape (samples, dofs); a 1-D input is one DoF."""
    array = _finite_float(y, name)
    if array.ndim == 1:
        array = array[:, None]
    if array.ndim != 2:
        raise MotionError(f"{name} must have shape (samples, dofs), got {array.shape}")
    if array.shape[0] < min_samples:
        raise MotionError(f"{name} needs at least {min_samples} samples, got {array.shape[0]}")
    if array.shape[1] < 1:
        raise MotionError(f"{name} needs at least one degree of freedom")
    return array


def as_features(X: Any, name: str = "X") -> np.ndarray:
    """``X`` as a float64 array of shape (n_samples, n_features) with at least one sample and one feature.

    As in scikit-learn, a 1-D array is refused (is it one sample or one feature?), and so is
    complex data.
    """
    array = _finite_float(X, name)
    if array.ndim == 1:
        raise MotionError(f"{name} must be 2-D (n_samples, n_features), got a 1-D array of shape {array.shape}: "
                          "Reshape your data with X.reshape(-1, 1) for one feature or X.reshape(1, -1) for one sample")
    if array.ndim != 2:
        raise MotionError(f"{name} must have shape (n_samples, n_features), got {array.shape}")
    if array.shape[0] < 1:
        raise MotionError(f"{name} holds 0 sample(s) (shape={array.shape}) while a minimum of 1 is required.")
    if array.shape[1] < 1:
        raise MotionError(f"{name} holds 0 feature(s) (shape={array.shape}) while a minimum of 1 is required.")
    return array


def as_square(S: Any, name: str = "S") -> np.ndarray:
    """``S`` as a float64 square matrix (a similarity or distance matrix)."""
    array = _finite_float(S, name)
    if array.ndim != 2 or array.shape[0] != array.shape[1] or array.shape[0] < 1:
        raise MotionError(f"{name} must be a square (n, n) matrix with n >= 1, got shape {array.shape}")
    return array
