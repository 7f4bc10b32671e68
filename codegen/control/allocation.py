"""Thrust allocation (22): the constant matrices of the generated allocator, and the build-time
monotone inverse of each thrust curve.

B (6 x m) has columns [d_i; r_i x d_i]. Over the controlled DOFs S (rows of B), the minimum
W-norm solution of B_S f = tau_S is f = W^-1 B_S^T (B_S W^-1 B_S^T)^-1 tau_S (B_S^-1 if square).

The constrained allocation (``[allocation] method = "constrained"``, and every vehicle's
re-allocation around a failed thruster) solves the box QP

    min 1/2 ||W_tau^1/2 (B_S f - tau_S)||^2 + 1/2 eps f^T W f   s.t.  f_min <= f <= f_max,

i.e. min 1/2 f^T H f - (G tau_S)^T f with the generation-time constants H = B_S^T W_tau B_S + eps W
(positive definite for eps > 0) and G = B_S^T W_tau; eps = epsilon lambda_max(B_S^T W_tau B_S)
(epsilon the spec's relative weight). The solver is the loop's (c_runtime/src/uvac_loop.c).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

TABLE_POINTS = 193      # uniform thrust grid of the inverse table (cubic Hermite initial guess)
MAX_STEPS = 16          # safeguarded Newton steps the generator may choose for a curve
THRUST_BOUND = 1e-6     # N: |F(n(f)) - f| of the double build, every curve, the whole range
FLOAT_EPS = float(np.finfo(np.float32).eps)
CHECK_POINTS = 64       # thrusts per table interval at which the inverse is measured (+ nodes, 0)


@dataclass(frozen=True)
class Horner:
    """sum c_p n^p in Horner form as the generated C evaluates it: ``coefficients`` descending,
    in n^2 when every power shares one parity (``step2``; times n at the end when ``odd``)."""

    coefficients: tuple[float, ...]
    step2: bool
    odd: bool

    @classmethod
    def of(cls, powers, coefficients) -> "Horner":
        terms = {p: c for p, c in zip(powers, coefficients) if c != 0}
        if all(p % 2 == 1 for p in terms) or all(p % 2 == 0 for p in terms):
            odd = all(p % 2 == 1 for p in terms)
            q = {(p - odd) // 2: c for p, c in terms.items()}
            return cls(tuple(q.get(k, 0.0) for k in range(max(q), -1, -1)), True, odd)
        return cls(tuple(terms.get(k, 0.0) for k in range(max(terms), -1, -1)), False, False)

    def __call__(self, n, dtype=np.float64):
        """The C's evaluation in ``dtype`` (the float build's coefficients rounded to float)."""
        n = np.asarray(n, dtype=dtype)
        x = n * n if self.step2 else n
        acc = np.full_like(n, self.coefficients[0])
        for c in self.coefficients[1:]:
            acc = acc * x + dtype(c)
        return acc * n if self.odd else acc


@dataclass(frozen=True)
class InverseTable:
    """The inverse of one polynomial model F over its thrust range [f_lo, f_hi]: n at N uniform
    thrusts f_k = f_lo + k (f_hi - f_lo) / (N - 1) (bisection), the Hermite slopes dn/df there
    (limited to keep the interpolant monotone where F' vanishes), and the safeguarded Newton
    steps that reach ``bound`` (N) in double and float over the whole range."""

    model: str
    f_lo: float
    f_hi: float
    n: np.ndarray
    slope: np.ndarray   # dn/df at the nodes, times the spacing (Fritsch-Carlson limited)
    F: Horner
    dF: Horner
    steps: int
    bound: dict         # precision -> |F(n(f)) - f| it is guaranteed below [N]
    n_zero: float | None  # the command of zero thrust when 0 is inside (f_lo, f_hi), else None
    flat: tuple | None    # (p, c_p, reach) when F = c_p n^p + higher powers, p >= 2: F'(0) = 0
    error: dict         # precision -> the largest measured over the check grid [N]


@dataclass(frozen=True)
class Allocation:
    B: np.ndarray               # 6 x m
    dofs: tuple[int, ...]       # controlled DOF indices
    weights: np.ndarray         # m
    T: np.ndarray               # m x k: f = T tau_S
    square: bool
    tables: dict                # model name -> InverseTable (polynomial models)
    condition: float            # condition number of B_S
    method: str = "scale"       # "scale" | "constrained" (the spec's allocation.method)
    priority: np.ndarray = None  # k: W_tau over the controlled DOFs
    epsilon: float = 0.0        # absolute effort weight eps (the spec's epsilon times lambda_max)
    H: np.ndarray = None        # m x m: B_S^T W_tau B_S + eps P^T W P (P: onto null(B_S))
    G: np.ndarray = None        # m x k: B_S^T W_tau (the QP's linear term is G tau_S)
    K: np.ndarray = None        # m x k: H^-1 G, the QP's minimiser with every thruster free


def qp_tables(B_S: np.ndarray, priority: np.ndarray, weights: np.ndarray, epsilon: float):
    """(H, G, eps) of the box QP: H = B_S^T W_tau B_S + eps P^T W P, G = B_S^T W_tau with
    eps = epsilon lambda_max(B_S^T W_tau B_S) (W = diag(weights), W_tau = diag(priority)) and
    P = I - W^-1 B_S^T (B_S W^-1 B_S^T)^-1 B_S the W-oblique projector onto the null space of B_S:
    the effort term weighs only the thrusts that make no wrench, so a reachable wrench is met
    exactly by the minimum W-norm thrusts (22) (P = 0 for a square B_S)."""
    G = B_S.T * priority
    BtWB = G @ B_S
    eps = float(epsilon * np.linalg.eigvalsh(BtWB)[-1])
    w = np.asarray(weights, float)
    k, m = B_S.shape
    if k == m:
        P = np.zeros((m, m))
    else:
        W_inv_Bt = B_S.T / w[:, None]
        P = np.eye(m) - W_inv_Bt @ np.linalg.solve(B_S @ W_inv_Bt, B_S)
    H = BtWB + eps * (P.T * w) @ P
    return 0.5 * (H + H.T), G, eps


def allocation(spec) -> Allocation:
    B = np.asarray(spec.B_alloc, float)
    dofs = tuple(spec.controlled_dofs)
    B_S = B[list(dofs), :]
    k, m = B_S.shape
    W_inv = np.diag(1.0 / np.asarray(spec.allocation_weights, float))
    if k == m:
        T = np.linalg.inv(B_S)
    else:
        T = W_inv @ B_S.T @ np.linalg.inv(B_S @ W_inv @ B_S.T)
    # entries below 1e-12 of the largest are the rounding residue of exact zeros (a symmetric
    # thruster layout); zero, so that the generated product skips them
    T[np.abs(T) < 1e-12 * np.abs(T).max()] = 0.0
    sv = np.linalg.svd(B_S, compute_uv=False)
    tables = {}
    for model in {t.model.name: t.model for t in spec.thrusters}.values():
        if model.kind == "polynomial":
            # over the thrust limits only: near the ends of n_range the curve flattens and its
            # inverse steepens, which a linear table would guess badly
            users = [u for u in spec.thrusters if u.model.name == model.name]
            tables[model.name] = _inverse_table(model, min(u.thrust_min for u in users),
                                                max(u.thrust_max for u in users))
    weights = np.asarray(spec.allocation_weights, float)
    priority = (np.ones(6) if spec.allocation_priority is None
                else np.asarray(spec.allocation_priority, float))[list(dofs)]
    H, G, eps = qp_tables(B_S, priority, weights, spec.allocation_epsilon)
    return Allocation(B, dofs, weights, T, k == m, tables, float(sv[0] / sv[-1]),
                      spec.allocation_method, priority, eps, H, G, np.linalg.solve(H, G))


def _inverse_table(model, f_lo: float, f_hi: float) -> InverseTable:
    """Invert the strictly increasing F on [n_min, n_max] at uniform thrusts in [f_lo, f_hi]
    by bisection; choose the fewest safeguarded Newton steps that keep |F(n(f)) - f| within the
    bounds in both precisions (a SpecError naming the model when MAX_STEPS do not)."""
    from codegen.spec import SpecError

    targets = np.linspace(f_lo, f_hi, TABLE_POINTS)
    lo = np.full(TABLE_POINTS, model.n_min)
    hi = np.full(TABLE_POINTS, model.n_max)
    for _ in range(80):
        mid = 0.5 * (lo + hi)
        below = model.thrust(mid) < targets
        lo, hi = np.where(below, mid, lo), np.where(below, hi, mid)
    n = 0.5 * (lo + hi)
    spacing = (f_hi - f_lo) / (TABLE_POINTS - 1)
    F = Horner.of(model.powers, model.coefficients)
    dF = Horner.of(*zip(*[(p - 1, c * p) for p, c in zip(model.powers, model.coefficients) if p]))
    slope = _limited_slopes(n, model.derivative(n), spacing)
    n_zero = None
    if f_lo < 0.0 < f_hi:   # F(0) is the constant term: zero thrust at n = 0 exactly without it
        n_zero = 0.0 if model.thrust(0.0) == 0 else float(bisect_command(model, 0.0))
    terms = sorted((p, c) for p, c in zip(model.powers, model.coefficients) if c != 0)
    # within one spacing of zero thrust the lowest term's root is the guess
    flat = (*terms[0], spacing) if n_zero == 0.0 and terms[0][0] >= 2 else None
    if n_zero is not None:   # a node at zero thrust (to rounding) at its command exactly
        n[np.abs(targets) < 1e-9 * spacing] = n_zero
    f = _check_grid(f_lo, f_hi)
    exact = bisect_command(model, f)
    # float: the error of n's own rounding where F is steep, and of F's evaluation in float
    bound = {"double": THRUST_BOUND,
             "float": 8 * FLOAT_EPS * float(np.max(np.abs(model.derivative(exact)) * np.maximum(np.abs(exact), 1.0)
                                                   + np.abs(f)))}
    table = InverseTable(model.name, float(f_lo), float(f_hi), n, slope, F, dF, 0, bound, n_zero, flat, {})
    for steps in range(1, MAX_STEPS + 1):
        error = {p: float(np.max(np.abs(model.thrust(command_of(table, f, steps, dtype)) - f)))
                 for p, dtype in (("double", np.float64), ("float", np.float32))}
        if all(error[p] <= bound[p] for p in bound):
            return InverseTable(model.name, float(f_lo), float(f_hi), n, slope, F, dF, steps,
                                bound, n_zero, flat, error)
    raise SpecError(f"thrust_models.{model.name}: the command inversion cannot reach "
                    f"|F(n(f)) - f| <= {bound['double']:g} N (double) and {bound['float']:.2g} N "
                    f"(float) in {MAX_STEPS} Newton steps over [{f_lo:g}, {f_hi:g}] N (worst "
                    f"{error['double']:.2g} N, {error['float']:.2g} N): a curve too flat or too "
                    "curved for the loop; fit a smoother polynomial")


def _limited_slopes(n: np.ndarray, dF: np.ndarray, spacing: float) -> np.ndarray:
    """dn/df times the spacing at the nodes, limited to three times the neighbouring secants
    (Fritsch-Carlson): where F' vanishes (a pure cubic at n = 0) dn/df is infinite, and the
    Hermite guess must stay between its nodes."""
    secant = np.diff(n)
    with np.errstate(divide="ignore"):
        m = np.where(dF > 0, spacing / np.where(dF > 0, dF, 1.0), np.inf)
    limit = 3 * np.minimum(np.r_[secant, secant[-1]], np.r_[secant[0], secant])
    return np.minimum(m, limit)


def _check_grid(f_lo: float, f_hi: float) -> np.ndarray:
    """CHECK_POINTS thrusts in every table interval, its nodes, 0 and thrusts beside 0 (four per
    decade from 1e-14 N to the spacing, each sign: where F' may vanish)."""
    k = np.arange((TABLE_POINTS - 1) * CHECK_POINTS + 1) / CHECK_POINTS
    near = np.geomspace(1e-14, max((f_hi - f_lo) / (TABLE_POINTS - 1), 1e-13), 97)
    tiny = np.r_[0.0, near, -near]
    f = np.r_[f_lo + k * (f_hi - f_lo) / (TABLE_POINTS - 1), tiny]
    return f[(f >= f_lo) & (f <= f_hi)]


def bisect_command(model, f) -> np.ndarray:
    """The command n in [n_min, n_max] with F(n) = f, by bisection to the last bit (f within the
    model's thrust range)."""
    f = np.asarray(f, dtype=float)
    lo, hi = np.full(f.shape, model.n_min), np.full(f.shape, model.n_max)
    for _ in range(80):
        mid = 0.5 * (lo + hi)
        below = model.thrust(mid) < f
        lo, hi = np.where(below, mid, lo), np.where(below, hi, mid)
    return 0.5 * (lo + hi)


def command_of(table: InverseTable, f, steps: int, dtype=np.float64) -> np.ndarray:
    """The generated thrust_to_command of one model, in numpy with the C's order of operations
    (``dtype`` float32 for the float build): the table's interval [n_k, n_k+1] holding f, the
    monotone Hermite guess in it, then ``steps`` Newton steps that stay inside the bracket the
    residuals leave (a step out of it, or F' = 0, bisects; a zero residual closes it at n)."""
    c = lambda v: dtype(v)  # noqa: E731
    N = len(table.n)
    nodes, slopes = table.n.astype(dtype), table.slope.astype(dtype)
    f = np.asarray(f, dtype=dtype)
    x = (f - c(table.f_lo)) * c((N - 1) / (table.f_hi - table.f_lo))
    x = np.minimum(np.maximum(x, c(0)), c(N - 1))
    i = np.minimum(x.astype(int), N - 2)
    t = x - i.astype(dtype)
    p0, m0, m1 = nodes[i], slopes[i], slopes[i + 1]
    lo, hi = p0, nodes[i + 1]
    d = hi - p0
    n = p0 + t * (m0 + t * (c(3) * d - c(2) * m0 - m1 + t * (m0 + m1 - c(2) * d)))
    if table.n_zero is not None:   # zero thrust's command closes the bracket on f's side
        z = c(table.n_zero)
        hi, lo = np.where(f < 0, np.minimum(hi, z), hi), np.where(f < 0, lo, np.maximum(lo, z))
        if table.flat:   # beside the flat point: the root of its lowest term, c_p n^p = f
            with np.errstate(all="ignore"):
                g = np.power(np.abs(f) / c(table.flat[1]), c(1.0 / table.flat[0]))
            n = np.where(np.abs(f) < c(table.flat[2]), np.where(f < 0, -g, g), n)
        n = np.where(n > lo, n, lo)
        n = np.where(n < hi, n, hi)
    with np.errstate(all="ignore"):
        for _ in range(steps):
            r = table.F(n, dtype) - f
            hi, lo = np.where(r >= 0, n, hi), np.where(r <= 0, n, lo)   # r = 0: [n, n]
            step = n - r / table.dF(n, dtype)
            n = np.where((step >= lo) & (step <= hi), step, c(0.5) * (lo + hi))
    return n.astype(np.float64)
