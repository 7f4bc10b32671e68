"""The one classical Runge-Kutta step of the generator side: for CasADi symbols (the SIL plant's
generated plant_rk4, the reference on the sphere) and numpy arrays (the Python closed loops)
alike."""

from __future__ import annotations


def rk4(rate, x: tuple, h) -> tuple:
    """x(t + h) of x' = rate(*x) by one classical RK4 step; x a tuple of vectors, rate returns a
    tuple of their derivatives."""
    k1 = rate(*x)
    k2 = rate(*(xi + h / 2 * ki for xi, ki in zip(x, k1)))
    k3 = rate(*(xi + h / 2 * ki for xi, ki in zip(x, k2)))
    k4 = rate(*(xi + h * ki for xi, ki in zip(x, k3)))
    return tuple(xi + h / 6 * (a + 2 * b + 2 * c + d) for xi, a, b, c, d in zip(x, k1, k2, k3, k4))
