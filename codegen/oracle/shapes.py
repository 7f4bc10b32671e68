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


def _key(value):
    if isinstance(value, np.ndarray):
        return (value.dtype.str, value.shape, value.tobytes())
    if isinstance(value, (list, tuple)):
        return tuple(_key(v) for v in value)
    return value


def _copied(value):
    # order "K": a copy in the memory layout of the original, so a later product sums in the
    # same order (a C-ordered copy of a transposed result moves the last digit)
    if isinstance(value, dict):
        return {k: v.copy(order="K") for k, v in value.items()}
    return value.copy(order="K")


def last_call(fn):
    """fn remembering its last arguments and result (arrays compared by value, the result handed
    out as a copy): the verifier asks control_step, control_law, regressor and adaptation about
    one sample one after another, and each needs the same sliding terms and regressor."""
    last = {}

    def wrapper(*args):
        key = _key(args)
        if last.get("key") != key:
            last["key"], last["value"] = key, fn(*args)
        return _copied(last["value"])

    wrapper.__doc__, wrapper.__name__, wrapper.__wrapped__ = fn.__doc__, fn.__name__, fn
    return wrapper
