"""Thrust authority: what the thrusters can deliver through the allocation the loop uses, and
what the reference model asks of them, before the first dive (``uvac check``, the manifest).

* **Pure wrench per DOF and sign**: the largest a with f = a T e_j inside every thruster's
  limits (T the loop's allocation over the controlled DOFs, saturation by uniform scaling).
* **Top speed per DOF and sign** from the damping at that force, d_Q v^2 + D_L v = F
  (rotational DOFs: the top rate).
* **Demand of the reference model (9)**: its exact steps (the generated discretisation) driven by
  a set-point program, and per DOF the force the feedforward of the law asks along it,
  M_ii a + D_L,ii v + d_Q,i |v| v, plus the hover force -(W - B) in heave and the restoring moment
  Z sin(angle) in roll and pitch (Z = z_g W - z_b B); the horizontal motion is turned into the
  body axes by the reference yaw, roll and pitch are taken small (an estimate: the Coriolis
  terms and the feedback are left out). Where it exceeds the authority, the scale of every omega
  that would fit is found by bisection.
* **Hover margin**: |W - B| against the vertical authority it needs, and the largest static tilt
  the roll and pitch authority can hold against the restoring moment.
* **One thruster failed**, each in turn: the controlled DOFs lost (e_k outside the range of the
  healthy columns of B_S the loop's rank test keeps, facts.RANK_TOLERANCE) and the pure wrench per
  DOF and sign left through the minimum W-norm allocation over the healthy thrusters (a lower
  bound of what the loop's box QP reaches, which may also use the null space).
* **Static load**: the wrench that holds the vehicle at rest, level, g(0) = (0, 0, -(W - B),
  -(y_g W - y_b B), x_g W - x_b B, 0), through the allocation of the controlled DOFs.

An error (``errors``: `uvac check` and `uvac generate` refuse the spec, exit 2) when the static
load takes any thruster beyond its limit: the vehicle cannot hold depth or level trim, whatever
the tuning. Warnings, not errors, for what a slower reference or a calmer mission avoids: a
demand above the authority; W - B above HOVER_SHARE of the vertical authority; a holdable tilt
below MIN_TILT; a static load in a DOF the loop does not control (the vehicle drifts in it).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

from codegen.control.allocation import allocation
from codegen.control.reference import reference_run
from codegen.errors import SpecError
from codegen.facts import DOF_NAMES, LOOP_CONFIG_DEFAULTS, RANK_TOLERANCE

GOVERNOR_SHARE = 0.5         # the governed set-point's steady speed: half the force a failure leaves
HOVER_SHARE = 0.5            # W - B may take at most half of the vertical authority
MIN_TILT = math.radians(30)  # the loop should hold at least this roll / pitch
UNITS = ("N", "N", "N", "N m", "N m", "N m")
SPEED_UNITS = ("m/s", "m/s", "m/s", "rad/s", "rad/s", "rad/s")
ACCEL_UNITS = ("m/s^2", "m/s^2", "m/s^2", "rad/s^2", "rad/s^2", "rad/s^2")


@dataclass
class Authority:
    """Per DOF (None where not controlled): the largest pure force/moment of each sign and the
    top speed it holds against damping; the hover margins; warnings."""

    positive: list
    negative: list
    top_positive: list
    top_negative: list
    hover_share: float | None   # |W - B| / the vertical authority it needs (None: heave free)
    max_tilt: list              # [roll, pitch] rad the thrusters can hold (pi/2: any)
    static_load: float          # largest thruster share of its limit holding g(0) (> 1: cannot)
    demands: dict = field(default_factory=dict)     # case -> [Demand per DOF]
    failures: list = field(default_factory=list)    # per thruster failed alone: Failure
    governor: tuple = (None, None)  # (speed, turn) each (top speed, DOF, thruster) or None
    warnings: list = field(default_factory=list)
    errors: list = field(default_factory=list)

    def refuse(self) -> "Authority":
        """Raise SpecError when the thrusters cannot hold the vehicle (``errors``)."""
        if self.errors:
            raise SpecError([f"thrust authority: {e}" for e in self.errors])
        return self

    def as_manifest(self) -> dict:
        return {"dofs": list(DOF_NAMES), "units": list(UNITS), "positive": self.positive,
                "negative": self.negative, "top_speed_positive": self.top_positive,
                "top_speed_negative": self.top_negative, "hover_share": self.hover_share,
                "max_tilt_rad": self.max_tilt, "static_load_share": self.static_load,
                "unit_step": [d.as_dict() for d in self.demands.get("unit step", [])],
                "warnings": list(self.warnings)}


@dataclass
class Demand:
    dof: str
    peak_speed: float       # max |x_r'|
    peak_accel: float       # max |x_r''|
    force_max: float        # max of the demanded force (signed: the largest upward one)
    force_min: float        # min of it
    ratio: float            # worst demand / authority of its sign (inf: none available)
    fit_omega: float | None  # the scale of every omega that would fit (None: fits, or none does)

    def as_dict(self) -> dict:
        return {k: (None if v is None or (isinstance(v, float) and not math.isfinite(v)) else v)
                for k, v in self.__dict__.items()}


def _pure(T, dofs, lo, hi) -> tuple[list, list]:
    """(positive, negative) largest a per DOF with a T e_j inside [lo, hi] (None: T None there)."""
    pos, neg = [None] * 6, [None] * 6
    for j, dof in enumerate(dofs):
        if T[j] is None:
            continue
        for sign, out in ((1.0, pos), (-1.0, neg)):
            d = sign * T[j]
            with np.errstate(divide="ignore", invalid="ignore"):   # where() drops those
                a = np.where(d > 1e-15, hi / d, np.where(d < -1e-15, lo / d, np.inf))
            out[dof] = float(a.min())
    return pos, neg


def _limits(spec) -> tuple[np.ndarray, np.ndarray]:
    return (np.array([t.thrust_min for t in spec.thrusters]),
            np.array([t.thrust_max for t in spec.thrusters]))


def pure_wrench(spec, alloc=None) -> tuple[list, list]:
    """(positive, negative) largest pure wrench per DOF through the loop's allocation."""
    alloc = alloc or allocation(spec)
    return _pure(list(alloc.T.T), alloc.dofs, *_limits(spec))


@dataclass
class Failure:
    """What is left with one thruster failed: the controlled DOFs lost and the pure wrench per
    DOF and sign (None where lost or not controlled)."""

    thruster: str
    lost: list
    positive: list
    negative: list


def kept_basis(B) -> np.ndarray:
    """An orthonormal basis of the columns of ``B`` the loop's rank test keeps (docs/loop.md,
    uvac_loop.c lost_dofs): in their order, a column is kept when its residual after the
    projection onto those kept before it is above RANK_TOLERANCE of its norm (Gram-Schmidt,
    twice per column, as the loop)."""
    q = []
    for col in np.asarray(B, dtype=float).T:
        v = col.copy()
        for _ in range(2):
            for u in q:
                v -= (u @ v) * u
        norm = np.linalg.norm(v)
        if norm > RANK_TOLERANCE * np.linalg.norm(col):
            q.append(v / norm)
    return np.array(q).T.reshape(B.shape[0], len(q))


def lost_dofs(spec, failed: int, alloc=None) -> list[str]:
    """The controlled DOFs the thrusters outside the mask ``failed`` (bit i: thruster i) cannot
    produce, by the loop's rank test (docs/loop.md)."""
    alloc = alloc or allocation(spec)
    B_S = alloc.B[list(alloc.dofs)]
    Ur = kept_basis(B_S[:, [not failed >> i & 1 for i in range(B_S.shape[1])]])
    eye = np.eye(len(alloc.dofs))
    return [DOF_NAMES[dof] for j, dof in enumerate(alloc.dofs)
            if np.linalg.norm(eye[j] - Ur @ (Ur.T @ eye[j])) > RANK_TOLERANCE]


def single_failures(spec, alloc=None) -> list:
    """A :class:`Failure` per thruster, each failed alone (its column of B_S removed)."""
    alloc = alloc or allocation(spec)
    lo, hi = _limits(spec)
    B_S = alloc.B[list(alloc.dofs)]
    out = []
    for i, t in enumerate(spec.thrusters):
        keep = np.arange(B_S.shape[1]) != i
        Bh, w_inv = B_S[:, keep], 1.0 / alloc.weights[keep]
        Ur = kept_basis(Bh)
        # the minimum W-norm allocation on the span the loop keeps (its rank, not a ratio of
        # singular values: a near-dependent column kept there is kept here)
        G = Bh @ (w_inv[:, None] * Bh.T)
        P = Ur @ np.linalg.inv(Ur.T @ G @ Ur) @ Ur.T if Ur.shape[1] else np.zeros_like(G)
        T = (w_inv[:, None] * Bh.T) @ P
        lost, cols = lost_dofs(spec, 1 << i, alloc), []
        for j, dof in enumerate(alloc.dofs):
            col = None if DOF_NAMES[dof] in lost else np.zeros(len(lo))
            if col is not None:
                col[keep] = T[:, j]
            cols.append(col)
        pos, neg = _pure(cols, alloc.dofs, np.where(keep, lo, 0.0), np.where(keep, hi, 0.0))
        out.append(Failure(t.name, lost, pos, neg))
    return out


def governor_bound(spec, failures) -> tuple:
    """(speed, turn): for the translational and the rotational DOFs, the (speed held against the
    damping by GOVERNOR_SHARE of the pure force or moment left, DOF, thruster) of the weakest
    single failure, over the DOFs it still controls (None: no failure leaves one)."""
    D_L, best = np.diag(spec.D_L), [None, None]
    for fl in failures:
        for i in (i for i in range(6) if fl.positive[i] is not None):
            v = top_speed(D_L[i], spec.d_Q[i],
                          GOVERNOR_SHARE * min(fl.positive[i], fl.negative[i]))
            if best[i >= 3] is None or v < best[i >= 3][0]:
                best[i >= 3] = (v, DOF_NAMES[i], fl.thruster)
    return tuple(best)


def static_wrench(spec) -> np.ndarray:
    """g(0): the restoring wrench at rest, level (what the thrusters must give to hold there)."""
    W, B, rg, rb = spec.W, spec.B, spec.r_g, spec.r_b
    return np.array([0.0, 0.0, -(W - B), -(rg[1] * W - rb[1] * B), rg[0] * W - rb[0] * B, 0.0])


def thruster_share(spec, alloc, tau: np.ndarray) -> np.ndarray:
    """Per thruster, the share of its limit (of the sign asked) the allocation of tau takes."""
    f = alloc.T @ tau[list(alloc.dofs)]
    lo = np.array([t.thrust_min for t in spec.thrusters])
    hi = np.array([t.thrust_max for t in spec.thrusters])
    return np.where(f >= 0, f / hi, f / lo)


def _static_checks(spec, alloc, out: "Authority") -> None:
    g0 = static_wrench(spec)
    loose = [DOF_NAMES[i] for i in range(6) if i not in alloc.dofs and abs(g0[i]) > 0]
    if loose:
        out.warnings.append(
            f"static load in {', '.join(loose)}, which the loop does not control: the vehicle "
            f"drifts there at rest (g(0) = {np.round(g0, 4).tolist()} N, N m)")
    if out.static_load > 1.0:
        share = thruster_share(spec, alloc, g0)
        j = int(np.argmax(share))
        needs = ", ".join(f"{DOF_NAMES[i]} {g0[i]:+.4g} {UNITS[i]}" for i in alloc.dofs
                          if g0[i] != 0)
        what = "depth" if 2 in alloc.dofs and g0[2] != 0 else "level trim"
        out.errors.append(
            f"the vehicle cannot hold {what}: at rest and level it needs {needs} from the "
            f"thrusters (W - B = {spec.W - spec.B:+.6g} N, and the CG/CB offsets), which takes "
            f"thruster '{spec.thrusters[j].name}' to {share[j]:.3g} x its limit; trim the weight "
            "and buoyancy ([rigid_body] mass, [restoring] volume and r_b) or fit stronger "
            "thrusters")


def top_speed(D_L: float, d_Q: float, force: float | None) -> float | None:
    """v > 0 with d_Q v^2 + D_L v = force (inf without damping)."""
    if force is None:
        return None
    if d_Q > 0:
        return float((-D_L + math.sqrt(D_L * D_L + 4 * d_Q * force)) / (2 * d_Q))
    return float(force / D_L) if D_L > 0 else math.inf


def _forces(spec, x, v, a) -> np.ndarray:
    """The feedforward's force per DOF along a reference run (arrays (..., 6)); the horizontal
    velocity and acceleration turned into the body axes by the reference yaw (roll and pitch
    taken small)."""
    M, D_L, d_Q = np.diag(spec.M), np.diag(spec.D_L), spec.d_Q
    c, s = np.cos(x[..., 5]), np.sin(x[..., 5])
    v, a = v.copy(), a.copy()
    v[..., 0], v[..., 1] = c * v[..., 0] + s * v[..., 1], -s * v[..., 0] + c * v[..., 1]
    a[..., 0], a[..., 1] = c * a[..., 0] + s * a[..., 1], -s * a[..., 0] + c * a[..., 1]
    F = M * a + D_L * v + d_Q * np.abs(v) * v
    Z = spec.r_g[2] * spec.W - spec.r_b[2] * spec.B
    F[..., 2] -= spec.W - spec.B
    F[..., 3] += Z * np.sin(x[..., 3])
    F[..., 4] += Z * np.sin(x[..., 4])
    return F


def _ratios(F, pos, neg) -> np.ndarray:
    """Per DOF (last axis) the largest demand over the run (axis 0) / the authority of its
    sign; 0 where the DOF is not controlled."""
    out = np.zeros(F.shape[1:])
    for i in range(6):
        if pos[i] is not None:
            up = np.maximum(F[..., i].max(axis=0), 0.0) / pos[i]
            down = np.maximum(-F[..., i].min(axis=0), 0.0) / neg[i]
            out[..., i] = np.maximum(up, down)
    return out


def demand(spec, setpoints: np.ndarray, pos, neg, omega=None) -> list:
    """[Demand] per DOF of a set-point program (N, 6), sampled at the control period."""
    c = spec.control
    omega = np.array(c.omega if omega is None else omega, dtype=float)
    x, v, a = reference_run(omega, c.zeta, c.period, setpoints)
    F = _forces(spec, x, v, a)
    ratios = _ratios(F, pos, neg)
    return [Demand(DOF_NAMES[i], float(np.abs(v[:, i]).max()), float(np.abs(a[:, i]).max()),
                   float(F[:, i].max()), float(F[:, i].min()), float(ratios[i]), None)
            for i in range(6)]


def fitting_scale(spec, setpoints, pos, neg) -> float | None:
    """The largest k <= 1 (to under 1 %) with every DOF's demand inside the authority when every
    omega is scaled by k (None: not even a slow reference fits, the static load alone is too
    much). Three passes over a grid of scales, each grid run side by side."""
    c = spec.control
    omega = np.array(c.omega, dtype=float)
    # what no slower reference removes: holding the set points against W - B and the restoring
    zero = np.zeros(setpoints.shape)
    if np.any(_ratios(_forces(spec, setpoints.astype(float), zero, zero)[:, None, :], pos, neg) > 1):
        return None

    def fitting(scales):
        x, v, a = reference_run(scales[:, None] * omega, c.zeta, c.period, setpoints)
        return np.all(_ratios(_forces(spec, x, v, a), pos, neg) <= 1.0, axis=-1)

    grid = np.geomspace(1e-3, 1.0, 12)
    for _ in range(3):                  # each pass narrows to 1/11 of a grid step
        ok = fitting(grid)
        if not ok[0]:
            return None
        if ok.all():
            return float(grid[-1])
        i = int(np.argmin(ok)) - 1      # the last scale that fits before the first that does not
        grid = np.linspace(grid[i], grid[i + 1], 12)
    return float(grid[0])


def unit_steps(spec, seconds: float | None = None) -> np.ndarray:
    """A set-point program that steps every DOF by 1 (m or rad) at once, from rest (the
    reference model is decoupled per DOF, so each DOF sees its own unit step)."""
    c = spec.control
    seconds = seconds or 10.0 / float(np.min(c.omega))
    prog = np.ones((int(round(seconds / c.period)), 6))
    prog[0] = 0.0
    return prog


def authority(spec, scenarios: dict | None = None) -> Authority:
    """The authority of a spec; with a [control] table also the demand of a unit step in each
    DOF and of each given scenario ({name: (N, 6) set points at the control period})."""
    alloc = allocation(spec)
    pos, neg = pure_wrench(spec, alloc)
    D_L, d_Q = np.diag(spec.D_L), spec.d_Q
    tops = [[top_speed(D_L[i], d_Q[i], f[i]) for i in range(6)] for f in (pos, neg)]
    W_B = spec.W - spec.B
    needed = (neg[2] if W_B > 0 else pos[2]) if 2 in alloc.dofs else None  # sinking: -Z, up
    hover = (None if needed is None else
             abs(W_B) / needed if needed else (math.inf if W_B else 0.0))
    Z = abs(spec.r_g[2] * spec.W - spec.r_b[2] * spec.B)
    tilt = [None if pos[i] is None else
            (math.pi / 2 if Z == 0 else math.asin(min(1.0, min(pos[i], neg[i]) / Z)))
            for i in (3, 4)]
    share = thruster_share(spec, alloc, static_wrench(spec))
    out = Authority(pos, neg, tops[0], tops[1], hover, tilt, float(np.max(share)),
                    failures=single_failures(spec, alloc))
    _static_checks(spec, alloc, out)
    out.governor = governor_bound(spec, out.failures)
    for bound, key, unit in zip(out.governor, ("degraded_speed", "degraded_turn_rate"),
                                ("m/s", "rad/s")):
        if bound is not None and bound[0] <= 0:      # 0 would switch the governor off
            out.warnings.append(f"one thruster failed: with {bound[2]} failed nothing is left "
                                f"in {bound[1]}, and no degraded speed holds it")
        elif bound is not None and LOOP_CONFIG_DEFAULTS[key] > bound[0]:
            out.warnings.append(
                f"one thruster failed: the loop's set-point governor moves at up to "
                f"{LOOP_CONFIG_DEFAULTS[key]:g} {unit} (config.{key}), but with {bound[2]} failed "
                f"{bound[0]:.3g} {unit} in {bound[1]} already takes half the authority left "
                f"against the damping: set {key} to at most that (--degraded of uvac simulate, "
                "mission and fly; the firmware's config)")
    cases = {} if spec.control is None else {"unit step": unit_steps(spec), **(scenarios or {})}
    for name, prog in cases.items():
        out.demands[name] = demand(spec, prog, pos, neg)
        over = [(i, d) for i, d in enumerate(out.demands[name]) if d.ratio > 1.0]
        if not over:
            continue
        k = fitting_scale(spec, prog, pos, neg)
        for _, d in over:
            d.fit_omega = k
        parts = ", ".join(
            f"{d.dof} x{d.ratio:.2f} ({max(d.force_max, -d.force_min):.3g} of "
            f"{(pos[i] if d.force_max >= -d.force_min else neg[i]):.3g} {UNITS[i]})"
            for i, d in over)
        fit = (f"every omega x {k:.2f} would fit ({', '.join(f'{w * k:.3g}' for w in spec.control.omega)} rad/s)"
               if k is not None else "no omega fits: holding the set points against W - B and "
               "the restoring moment alone needs more")
        out.warnings.append(f"{name}: the reference asks more than the thrusters give in {parts}; "
                            f"{fit}")
    if hover is not None and hover > HOVER_SHARE and not out.errors:
        out.warnings.append(f"heave: W - B = {W_B:+.3g} N takes {hover:.0%} of the vertical "
                            f"authority it needs ({needed:.3g} N): little is left to manoeuvre")
    for axis, t in zip(("roll", "pitch"), tilt):
        if t is not None and t < MIN_TILT:
            out.warnings.append(f"{axis}: the thrusters hold at most {math.degrees(t):.1f} deg "
                                f"against the restoring moment ({Z:.3g} N m at 90 deg)")
    return out
