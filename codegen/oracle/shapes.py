"""Shape checks of the oracle's inputs: a (6,) vector, or a scalar / (6,) diagonal."""

from __future__ import annotations

import numpy as np


def as_diag6(name: str, value) -> np.ndarray:
    arr = np.asarray(value, dtype=float)
    if arr.ndim == 0:
        arr = np.full(6, float(arr))
    if arr.shape != (6,):
        raise ValueError(f"{name} must be a scalar or a (6,) diagonal, got shape {arr.shape}")
    return arr


def as_vec6(name: str, value) -> np.ndarray:
    arr = np.asarray(value, dtype=float)
    if arr.shape not in ((6,), (6, 1), (1, 6)):
        raise ValueError(f"{name} has shape {arr.shape}, expected (6,)")
    return arr.reshape(6)
