"""Similarity matrices for affinity propagation and the preference rules of Frey and Dueck.

``negative_squared_euclidean`` (the thesis's and Frey and Dueck's default) is computed in
one (n, n) array, in place; ``correlation_similarity`` is the thesis's equation 3.12,
``w_a . w_b / (|w_a| |w_b|)``. A preference is a number, an array of ``n`` numbers,
``"median"`` or ``"minimum"`` of the off-diagonal similarities, or a quantile of them
written ``"quantile:0.25"`` or ``("quantile", 0.25)``.
"""

from __future__ import annotations

from typing import Any

import numpy as np

from .errors import MotionError

__all__ = ["negative_squared_euclidean", "correlation_similarity", "off_diagonal", "resolve_preference"]


def negative_squared_euclidean(X: np.ndarray) -> np.ndarray:
    """``-|x_i - x_j|^2`` for rows of ``X`` (shape (n, d)), shape (n, n), zero diagonal, float64."""
    X = np.asarray(X, dtype=np.float64)
    norms = np.einsum("ij,ij->i", X, X)
    S = X @ X.T
    S *= -2.0
    S += norms[:, None]
    S += norms[None, :]
    np.maximum(S, 0.0, out=S)
    np.fill_diagonal(S, 0.0)
    np.negative(S, out=S)
    return S


def correlation_similarity(X: np.ndarray) -> np.ndarray:
    """Cosine correlation of rows of ``X`` (equation 3.12), shape (n, n); a zero row correlates 0."""
    X = np.asarray(X, dtype=np.float64)
    norms = np.linalg.norm(X, axis=1)
    safe = np.where(norms > 0, norms, 1.0)
    unit = X / safe[:, None]
    S = unit @ unit.T
    np.clip(S, -1.0, 1.0, out=S)
    zero = norms == 0
    S[zero, :] = 0.0
    S[:, zero] = 0.0
    return np.asarray(S)


def off_diagonal(S: np.ndarray) -> np.ndarray:
    """The ``n (n - 1)`` off-diagonal entries of square ``S``, flat."""
    n = S.shape[0]
    return np.asarray(S.reshape(-1)[:-1].reshape(n - 1, n + 1)[:, 1:].reshape(-1))


def _quantile_of(spec: Any) -> float | None:
    if isinstance(spec, str) and spec.startswith("quantile:"):
        text = spec.split(":", 1)[1]
        try:
            return float(text)
        except ValueError:
            raise MotionError(f"preference {spec!r}: {text!r} is not a number") from None
    if isinstance(spec, tuple) and len(spec) == 2 and spec[0] == "quantile":
        return float(spec[1])
    return None


def resolve_preference(S: np.ndarray, spec: Any) -> np.ndarray | float:
    """The preference value(s) ``spec`` stands for over similarities ``S`` (shape (n, n)).

    ``None`` means ``"median"``. With ``n == 1`` the statistics fall back to 0.
    """
    n = S.shape[0]
    if spec is None:
        spec = "median"
    quantile = _quantile_of(spec)
    if isinstance(spec, str) and quantile is None:
        if spec not in ("median", "minimum"):
            raise MotionError(f"preference must be a number, 'median', 'minimum' or 'quantile:q', got {spec!r}")
        quantile = 0.5 if spec == "median" else 0.0
    if quantile is not None:
        if not 0.0 <= quantile <= 1.0:
            raise MotionError(f"preference quantile must lie in [0, 1], got {quantile}")
        if n == 1:
            return 0.0
        off = off_diagonal(S)
        own = not np.may_share_memory(off, S)  # a copy of ours (the cheap bounds test): sort it in place
        return float(np.quantile(off, quantile, overwrite_input=own))
    value = np.asarray(spec, dtype=np.float64)
    if value.ndim == 0:
        if not np.isfinite(value):
            raise MotionError(f"preference must be finite, got {spec!r}")
        return float(value)
    if value.shape != (n,) or not np.all(np.isfinite(value)):
        raise MotionError(f"preference array must hold {n} finite numbers, got shape {value.shape}")
    return value
