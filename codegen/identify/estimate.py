"""Batch least squares of the base parameters from logs (docs/identify.md, "How it estimates").

1. Thrust: the thrust asked of each thruster (codegen/identify/thrust.py), then the thruster's
   first-order lag (exact for commands held over a tick), summed into tau by the allocation
   matrix; the state's delay (ticks) moves the measurements back against the commands.
2. Smoothing: pose, velocity and tau through one zero-phase low-pass (4th-order Butterworth run
   forward and backward, cutoff ``cutoff`` Hz); the acceleration is the derivative of the smoothed
   velocity, so noise is never differentiated raw. Then 10 samples per cutoff period are kept.
3. The current (constant in NED) by variable projection: for a trial current the problem is
   linear, its residual minimised over the three speeds (Nelder-Mead), unless given.
4. Weighted least squares on the normal equations, each DOF's rows weighted by the inverse of its
   residual variance (a first pass), the parameters scaled by their sizes (control/bounds.py),
   with a tiny ridge RIDGE to keep the solve regular. A parameter is excited when its standard
   error is at most EXCITED of its size. Then every parameter is solved once more, pulled towards
   the prior with the weight of PRIOR_STD and inside the physical signs (lsq_linear); the
   excited ones take that estimate, the others are held at the prior.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np
from scipy import optimize, signal

from codegen.errors import InputError
from codegen.identify.logs import Log, rotations_to_body
from codegen.identify.regressor import Regressor

EXCITED = 0.01     # largest standard error of an excited parameter, as a share of its size
RIDGE = 1e-8       # ridge towards the prior, relative to the largest diagonal of the scaled normal matrix
ORDER = 4          # Butterworth order of the smoother
CUTOFF = 0.5       # Hz, default cutoff of the smoother (docs/identify.md: the measurement)
CURRENT_TOL = 5e-4  # m/s: the current's estimate stops when the simplex is this small
CURRENT_SAMPLES = 3000   # the current is estimated on at most this many samples
PRIOR_STD = 0.5    # the prior's standard deviation, as a share of each parameter's size
INFLATION = 2.0    # variance inflation of the smoothed, decimated residuals (10 samples per
                   # cutoff period, about 5 of them independent)


@dataclass
class Settings:
    thrust_lag: list[float]            # s per thruster
    delay: int = 0                     # control ticks of state delay in the log
    current: np.ndarray | None = None  # NED [m/s]; None: estimate it
    cutoff: float = CUTOFF             # Hz


@dataclass
class Identified:
    names: tuple[str, ...]
    prior: np.ndarray
    estimate: np.ndarray
    std_error: np.ndarray
    excited: np.ndarray                # bool per parameter
    size: np.ndarray
    rank: int                          # of the scaled normal matrix (tolerance 1e-9 of its largest)
    condition: float                   # condition number of the excited parameters' scaled matrix
    current: np.ndarray                # NED m/s, estimated or given
    current_estimated: bool
    samples: int
    duration: float
    residual_rms: np.ndarray           # per DOF, N or N m
    fit: float                         # 1 - |residual|^2 / |tau|^2, weighted
    warnings: list[str] = field(default_factory=list)
    clipped: list[str] = field(default_factory=list)
    series: dict = field(default_factory=dict, repr=False)   # t, tau, and the models' predictions

    def not_excited(self) -> list[str]:
        return [n for n, e in zip(self.names, self.excited) if not e]


def lagged_thrust(t: np.ndarray, t_cmd: np.ndarray, target: np.ndarray, lag) -> np.ndarray:
    """Thrust (N, m) at the times t: each thruster's first-order lag [s], from rest, of the
    thrust asked at the times t_cmd and held until the next (exact for a held command; a
    command at the same time as a sample acts after it, as a tick's does)."""
    dt = np.diff(t_cmd)
    # steps equal to a CSV's 9 digits of t: one decay for all (a tlog's jittered clock: each its own)
    uniform = dt.size == 0 or np.ptp(dt) <= 1e-3 * max(np.mean(dt), 1e-300)
    f = np.zeros_like(target)           # the lag's state as each command arrives
    for j, T in enumerate(lag):
        if not T > 0:
            continue
        if uniform:
            a = np.exp(-np.mean(dt) / T) if dt.size else 0.0
            f[1:, j] = signal.lfilter([1.0 - a], [1.0, -a], target[:, j])[:-1]
            continue
        a, u, x = np.exp(-dt / T), target[:, j], 0.0
        col = f[:, j]
        for k in range(dt.size):     # a jittered clock (a tlog): the recursion one step a time
            x = u[k] + (x - u[k]) * a[k]
            col[k + 1] = x
    k = np.searchsorted(t_cmd, t, side="left") - 1      # the last command before each sample
    out = np.zeros((len(t), target.shape[1]))
    ok = k >= 0
    kk = k[ok]
    for j, T in enumerate(lag):
        u = target[kk, j]
        decay = np.exp(-(t[ok] - t_cmd[kk]) / T) if T > 0 else 0.0
        out[ok, j] = u + (f[kk, j] - u) * decay
    return out


@dataclass
class Smoothed:
    t: np.ndarray          # s, the samples' log times (segments one after another)
    eta: np.ndarray
    nu: np.ndarray
    nu_dot: np.ndarray
    tau: np.ndarray
    R_T: np.ndarray


def smooth(log: Log, spec, settings: Settings) -> Smoothed:
    """Steps 1 and 2 for every segment, stacked."""
    parts = []
    B = spec.B_alloc
    for seg in log.segments:
        d = int(round(settings.delay * spec.control.period / seg.period))   # ticks -> samples
        f = lagged_thrust(seg.t, seg.t_cmd, seg.target, settings.thrust_lag)
        eta, nu = seg.eta[d:], seg.nu[d:]
        tau = f[:len(f) - d] @ B.T
        fs = 1.0 / seg.period
        if not settings.cutoff < 0.5 * fs:
            raise InputError(f"--cutoff: must be below half the log's sampling rate {fs:g} Hz "
                             f"(got {settings.cutoff:g})")
        sos = signal.butter(ORDER, settings.cutoff, fs=fs, output="sos")
        pad = min(len(eta) - 1, int(3 * fs / settings.cutoff))
        eta = eta.copy()
        eta[:, 3:] = np.unwrap(eta[:, 3:], axis=0)
        x = signal.sosfiltfilt(sos, np.hstack([eta, nu, tau]), axis=0, padlen=pad)
        nu_s = x[:, 6:12]
        nu_dot = np.gradient(nu_s, seg.period, axis=0)
        k = max(1, int(fs / (10.0 * settings.cutoff)))    # keep 10 samples per cutoff period
        trim = slice(pad // 2, len(x) - pad // 2, k)        # the ends, where the filter is padded
        parts.append((seg.t[d:][trim], x[trim, :6], nu_s[trim], nu_dot[trim], x[trim, 12:18]))
    t = np.concatenate([p[0] for p in parts])
    eta, nu, nu_dot, tau = (np.vstack(p) for p in list(zip(*parts))[1:])
    return Smoothed(t, eta, nu, nu_dot, tau, rotations_to_body(eta))


def _relative(s: Smoothed, current: np.ndarray):
    """(nu_r, nu_r_dot): the velocity relative to a current constant in NED."""
    v_c = s.R_T @ current
    nu_r = s.nu.copy()
    nu_r[:, :3] -= v_c
    nu_r_dot = s.nu_dot.copy()
    nu_r_dot[:, :3] += np.cross(s.nu[:, 3:], v_c)     # - d/dt (R^T v_c) = omega x v_c
    return nu_r, nu_r_dot


def identify(reg: Regressor, log: Log, spec, settings: Settings) -> Identified:
    s = smooth(log, spec, settings)
    n_b, scale = len(reg.names), reg.size
    lo, hi = ((b - reg.prior) / scale for b in _sign_bounds(reg))
    free = np.ones(n_b, bool)
    current = np.zeros(3) if settings.current is None else np.asarray(settings.current, float)
    # first pass: each DOF's residual variance, for the weights
    eq = _equations(reg, s, current, np.ones(6))
    r = eq.residual(eq.solve(free))
    weights = 1.0 / np.maximum(np.mean(r * r, axis=0), 1e-300)
    if settings.current is None:
        current = _current(reg, s, weights, current)
    eq = _equations(reg, s, current, weights)
    z = eq.solve(free)
    r = eq.residual(z)
    sigma2 = float(np.sum(r * r * weights)) / max(1, r.size - n_b) * INFLATION
    se = np.sqrt(np.maximum(np.diag(np.linalg.pinv(eq.H + eq.ridge * np.eye(n_b))), 0) * sigma2)
    excited = se <= EXCITED
    if not excited.any():
        raise InputError("the logs excite none of the parameters (every standard error is above "
                         f"{EXCITED:.1%} of the parameter's size): too short or too quiet a run; "
                         "fly the excitation run (uvac simulate --scenario excite)")
    # every parameter estimated, pulled towards the prior with its weight (the data rule the
    # excited ones); the others are then held at the prior, where the data leave them
    eq.ridge = sigma2 / PRIOR_STD ** 2
    z = np.where(excited, eq.solve(free, lo, hi), 0.0)
    r = eq.residual(z)
    estimate, psd_warning = _positive_mass(reg, reg.prior + z * scale)
    on_bound = [n for n, zi, a, b, e in zip(reg.names, z, lo, hi, excited)
                if e and (zi <= a or zi >= b)]
    idx = np.flatnonzero(excited)
    ev = np.linalg.eigvalsh(eq.H[np.ix_(idx, idx)])
    ev_all = np.linalg.eigvalsh(eq.H)
    return Identified(
        names=reg.names, prior=reg.prior, estimate=estimate, std_error=se * scale,
        excited=excited, size=scale, rank=int(np.sum(ev_all > 1e-9 * ev_all.max())),
        condition=float(np.sqrt(ev.max() / ev.min())), current=current,
        current_estimated=settings.current is None, samples=len(s.eta), duration=log.duration,
        residual_rms=np.sqrt(np.mean(r * r, axis=0)),
        fit=1.0 - float(np.sum(r * r * weights)) / float(np.sum(s.tau ** 2 * weights)),
        warnings=list(log.warnings) + ([psd_warning] if psd_warning else []), clipped=on_bound,
        series={"t": s.t, "tau": s.tau, "identified": s.tau - r, "prior": s.tau - eq.b})


@dataclass
class _Equations:
    """The normal equations of the scaled deviation z = (theta - prior) / size: A z ~ b with
    b = tau - Delta - Y prior, A = Y diag(size), each DOF's rows weighted."""

    Y: np.ndarray      # (N, 6, n_b), scaled
    b: np.ndarray      # (N, 6)
    H: np.ndarray      # A^T W A
    g: np.ndarray      # A^T W b
    ridge: float

    def solve(self, free, lo=None, hi=None) -> np.ndarray:
        """argmin |A z - b|_W^2 + ridge |z|^2 over the free entries (the others 0), in [lo, hi]."""
        z = np.zeros(len(self.g))
        idx = np.flatnonzero(free)
        Hf = self.H[np.ix_(idx, idx)] + self.ridge * np.eye(idx.size)
        if lo is None:
            z[idx] = np.linalg.solve(Hf, self.g[idx])
            return z
        L = np.linalg.cholesky(Hf)           # |L^T z - L^-1 g|^2 = z^T Hf z - 2 g^T z + const
        sol = optimize.lsq_linear(L.T, np.linalg.solve(L, self.g[idx]),
                                  bounds=(lo[idx], hi[idx]), method="bvls", tol=1e-12)
        z[idx] = sol.x
        return z

    def residual(self, z) -> np.ndarray:
        return self.b - self.Y @ z


def _equations(reg: Regressor, s: Smoothed, current, weights) -> _Equations:
    nu_r, nu_r_dot = _relative(s, current)
    nz, delta = reg.evaluate(s.eta, nu_r, nu_r_dot, s.nu)
    Y = reg.dense(nz)
    b = s.tau - delta - Y @ reg.prior
    Y *= reg.size
    A = Y.reshape(-1, Y.shape[2])                       # the rows of all samples (BLAS, not einsum)
    Aw = (Y * np.sqrt(weights)[None, :, None]).reshape(A.shape)
    H = Aw.T @ Aw
    g = Aw.T @ (b * np.sqrt(weights)).reshape(-1)
    return _Equations(Y, b, H, g, RIDGE * float(np.max(np.diag(H))))


def _current(reg: Regressor, s: Smoothed, weights, start) -> np.ndarray:
    """The current (NED) whose linear fit leaves the least weighted residual (variable
    projection; Nelder-Mead over the three speeds, on at most CURRENT_SAMPLES samples)."""
    k = max(1, len(s.eta) // CURRENT_SAMPLES)
    sub = Smoothed(s.t[::k], s.eta[::k], s.nu[::k], s.nu_dot[::k], s.tau[::k], s.R_T[::k])

    def cost(c):
        eq = _equations(reg, sub, c, weights)
        z = eq.solve(np.ones(len(eq.g), bool))
        r = eq.residual(z)
        return float(np.sum(r * r * weights))

    simplex = start + np.vstack([np.zeros(3), 0.1 * np.eye(3)])
    res = optimize.minimize(cost, start, method="Nelder-Mead",
                            options=dict(xatol=CURRENT_TOL, fatol=1e-9 * cost(start),
                                         initial_simplex=simplex))
    return res.x


def _sign_bounds(reg: Regressor):
    """The physical signs (docs/controller.md, "Projection"): the diagonal of M positive, damping
    >= 0; the rest free."""
    lo = np.full(len(reg.names), -np.inf)
    hi = np.full(len(reg.names), np.inf)
    for k, name in enumerate(reg.names):
        kind, _, idx = name.partition("_")
        if kind == "M" and idx[0] == idx[1]:
            lo[k] = 1e-6 * reg.size[k]
        elif kind == "DQ" or (kind == "DL" and (len(idx) == 1 or idx[0] == idx[1])):
            lo[k] = 0.0
    return lo, hi


def _positive_mass(reg: Regressor, estimate: np.ndarray) -> tuple[np.ndarray, str | None]:
    """M positive definite: its eigenvalues lifted to 1e-3 of its largest when not."""
    idx = {n: k for k, n in enumerate(reg.names)}
    M = np.zeros((6, 6))
    for i in range(6):
        for j in range(i, 6):
            M[i, j] = M[j, i] = estimate[idx[f"M_{i + 1}{j + 1}"]]
    w, V = np.linalg.eigh(M)
    floor = 1e-3 * w.max()
    if w.min() >= floor:
        return estimate, None
    M = (V * np.maximum(w, floor)) @ V.T
    out = estimate.copy()
    for i in range(6):
        for j in range(i, 6):
            out[idx[f"M_{i + 1}{j + 1}"]] = M[i, j]
    return out, (f"the estimated M was not positive definite (smallest eigenvalue {w.min():.3g}); "
                 f"its eigenvalues were lifted to {floor:.3g}")
