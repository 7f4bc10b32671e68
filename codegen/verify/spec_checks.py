"""Spec-level checks: the numbers the generator derived from the spec against the oracle's own
reading of the spec file, in the manifest and in the C constants (docs/verification.md, "The
witness starts from the spec" and "Where each number is checked")."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from codegen import oracle

MANIFEST_BOUND = 1e-12           # manifest vs oracle: both in double, rounding only
# a constant as a C literal of that precision against the oracle's own computation of it: the
# literal's rounding plus a few ulps of the two computations' order (1.0e-15 measured on a drawn
# 12-thruster vehicle's projection bounds)
C_BOUND = {"double": 4e-15, "float": 1.2e-7}
ALLOCATE_BOUND = {"double": 1e-12, "float": 2e-7}   # allocate() on unit wrenches vs the KKT T
# F(n) of the generated thrust curves, at the same (rounded) n: the T200 polynomial cancels
# (coefficients ~400 N, |F| <= 30 N), so float keeps ~6 digits
CURVE_BOUND = {"double": 1e-12, "float": 5e-6}
RESIDUAL_BOUND = 1e-12           # residuals of (13) and of B_S T = I, relative to their scale
CONDITION_BOUND = 1e6            # cond(B_S): above it the allocation amplifies rounding
# |F(n(f)) - f| [N] of the closed-form inversion of a quadratic model over the thrust limits;
# a polynomial's is the bound the generator chose its Newton steps for, stated in the manifest
# (allocation.inverse.curves); far below any thruster's resolution (~0.01 N)
INVERSE_BOUND = {"double": 1e-6, "float": 1e-4}


@dataclass
class SpecCheck:
    quantity: str
    against: str       # "manifest", "C double", "C float"
    error: float       # norm-wise relative unless `unit` says otherwise
    bound: float
    unit: str = "rel"
    at_least: bool = False   # the value must be >= bound (a margin), not <= bound (an error)

    @property
    def ok(self) -> bool:
        return bool(self.error >= self.bound if self.at_least else self.error <= self.bound)


def _rel(got, want) -> float:
    got, want = np.asarray(got, dtype=float), np.asarray(want, dtype=float)
    if got.shape != want.shape:
        return float("inf")
    scale = max(float(np.max(np.abs(want))) if want.size else 0.0, 1e-300)
    return float(np.max(np.abs(got - want))) / scale if want.size else 0.0


def spec_checks(manifest: dict, spec_path, libs: dict) -> list[SpecCheck]:
    """Every spec-level check of one generated folder: its ``manifest.json``, the spec file the
    oracle reads and {precision: codegen.bindings.clib.Library} of the compiled folder."""
    v = oracle.read_vehicle(spec_path)
    names = [p["name"] for p in manifest["theta"]]
    theta = oracle.theta_nominal(v, names)
    out: list[SpecCheck] = []

    def man(quantity, got, want, bound=MANIFEST_BOUND):
        out.append(SpecCheck(quantity, "manifest", _rel(got, want), bound))

    def const(quantity, symbol, want, integer=False):
        for p, lib in libs.items():
            got = lib.constant(symbol, len(want), integer)
            out.append(SpecCheck(quantity, f"C {p}", _rel(got, want), C_BOUND[p]))

    man("theta nominal", [p["nominal"] for p in manifest["theta"]], theta)
    const("theta nominal", "theta_nominal", theta)
    _allocation_checks(manifest["allocation"], v, libs, man, const, out)
    c = manifest.get("control")
    if c:
        _control_checks(c, spec_path, names, man, const, out)
    return out


def _control_checks(c, spec_path, names, man, const, out) -> None:
    base = [p["name"] for p in c["theta_b"]]
    setup = oracle.controller_setup(spec_path, base, names)
    P = oracle.base_map(names, base)
    man("base map P (theta_b = P theta)", c["P"], P)
    rank = oracle.regressor_rank(names)
    out.append(SpecCheck(f"base rank (oracle: regressor rank {rank})", "manifest",
                         float(abs(c["base_rank"] - rank)
                               + abs(sum(n not in oracle.BIAS_NAMES for n in base) - rank)), 0.0, "count"))
    man("theta_b nominal", [p["nominal"] for p in c["theta_b"]], setup.theta_b_nominal)
    const("theta_b nominal", "theta_b_nominal", setup.theta_b_nominal)
    man("gain t11 of (13)", c["t11"], setup.t11)
    man("gain T12 of (13)", c["T12"], setup.T12)
    man("gain K of (13)", c["K"], setup.K)
    man("weights R, q1, q2", np.r_[c["r"], c["q1"], c["q2"]], np.r_[setup.r, setup.q1, setup.q2])
    scale = max(np.abs(setup.q2).max(), setup.q1)
    recomputed = oracle.riccati_residual(c["t11"], c["T12"], c["K"], setup.r, setup.q1, setup.q2)
    out.append(SpecCheck("residual of (13), manifest gains with the spec's weights", "manifest",
                         recomputed / scale, RESIDUAL_BOUND))
    out.append(SpecCheck("residual of (13) the manifest reports", "manifest",
                         float(c["riccati_residual"]) / scale, RESIDUAL_BOUND))
    man("reference model omega, zeta, period", np.r_[c["omega"], c["zeta"], c["period"]],
        np.r_[setup.omega, setup.zeta, setup.period])
    const("reference omega", "ref_omega", setup.omega)
    const("reference zeta", "ref_zeta", setup.zeta)
    man("adaptation scales s_i", [p["scale"] for p in c["theta_b"]], setup.scale)
    man("adaptation gains Gamma = K_theta^-1", [p["gamma"] for p in c["theta_b"]], setup.gamma)
    man("projection bounds", [[p["lower"], p["upper"]] for p in c["theta_b"]],
        np.column_stack([setup.lower, setup.upper]))
    out.append(SpecCheck("projection on/off", "manifest",
                         float(bool(c["projection"]) != setup.projection), 0.0, "count"))
    const("projection lower bounds", "theta_b_lower", setup.lower)
    const("projection upper bounds", "theta_b_upper", setup.upper)
    box = oracle.box_is_physical(base, setup.lower, setup.upper)
    out.append(SpecCheck("projection box: min eig(M) / max eig(M), sampled (> 0)", "spec",
                         box["min_eig_M"], 1e-9, "value", at_least=True))
    out.append(SpecCheck("projection box: min eig of (D_L + D_L^T)/2, sampled (>= 0)", "spec",
                         box["min_eig_D"], -1e-12, "value", at_least=True))
    out.append(SpecCheck("projection box: lowest damping bound (>= 0)", "spec",
                         box["min_damping"], 0.0, "value", at_least=True))
    nominal = setup.theta_b_nominal
    flips = int(np.sum((nominal != 0) & ((np.sign(setup.lower) != np.sign(nominal))
                                          | (np.sign(setup.upper) != np.sign(nominal)))))
    out.append(SpecCheck("projection box: nonzero nominals whose sign may flip", "spec",
                         float(flips), 0.0, "count"))


def _allocation_checks(a, v, libs, man, const, out) -> None:
    B, T, cond = oracle.allocation_matrices(v)
    k = len(v.dofs)
    dofs = [oracle.DOF_NAMES.index(d) for d in a["controlled_dofs"]]
    out.append(SpecCheck("controlled DOFs", "manifest", float(dofs != list(v.dofs)), 0.0, "count"))
    const("controlled DOFs", "controlled_dofs", np.array(v.dofs, dtype=float), integer=True)
    man("allocation weights W", a["weights"], v.weights)
    man("allocation matrix B", a["B"], B)
    const("allocation matrix B", "B_alloc", B.reshape(-1))
    man("allocation T = W^-1 B_S^T (B_S W^-1 B_S^T)^-1", a["T"], T)
    B_S = B[list(v.dofs)]
    out.append(SpecCheck("residual B_S T - I of the manifest's T", "manifest",
                         float(np.abs(B_S @ np.asarray(a["T"]) - np.eye(k)).max()),
                         RESIDUAL_BOUND))
    out.append(SpecCheck(f"condition number of B_S (oracle {cond:.3g})", "manifest",
                         abs(float(a["condition"]) - cond) / cond, MANIFEST_BOUND))
    out.append(SpecCheck("condition number of B_S", "spec", cond, CONDITION_BOUND, "value"))
    limits = np.array([[t["thrust_min"], t["thrust_max"]] for t in v.thrusters])
    man("thrust limits", [[t["thrust_min"], t["thrust_max"]] for t in a["thrusters"]], limits)
    const("thrust limits min", "thrust_min", limits[:, 0])
    const("thrust limits max", "thrust_max", limits[:, 1])
    n_lim = np.array([[t["model"]["n_min"], t["model"]["n_max"]] for t in v.thrusters])
    const("command limits min", "command_min", n_lim[:, 0])
    const("command limits max", "command_max", n_lim[:, 1])
    m = len(v.thrusters)
    grid = limits[:, 0] + np.linspace(0.0, 1.0, 801)[:, None] * (limits[:, 1] - limits[:, 0])
    for p, lib in libs.items():
        got = np.column_stack([lib.map_vector("allocate", np.eye(6)[j], m) for j in v.dofs])
        out.append(SpecCheck("allocation T (generated allocate())", f"C {p}", _rel(got, T),
                             ALLOCATE_BOUND[p]))
        n_grid = n_lim[:, 0] + np.linspace(0.0, 1.0, 201)[:, None] * (n_lim[:, 1] - n_lim[:, 0])
        F_c = np.array([lib.map_vector("command_to_thrust", row, m) for row in n_grid])
        n_in = n_grid.astype(np.float32).astype(float) if p == "float" else n_grid
        F_o = np.column_stack([oracle.thrust(t["model"], n_in[:, i])
                               for i, t in enumerate(v.thrusters)])
        out.append(SpecCheck("thrust curve F(n) (generated command_to_thrust())", f"C {p}",
                             _rel(F_c, F_o), CURVE_BOUND[p]))
        n = np.array([lib.map_vector("thrust_to_command", row, m) for row in grid])
        for name in dict.fromkeys(t["model"]["name"] for t in v.thrusters):   # one check a curve
            users = [i for i, t in enumerate(v.thrusters) if t["model"]["name"] == name]
            worst = max(float(np.abs(oracle.thrust(v.thrusters[i]["model"], n[:, i])
                                     - grid[:, i]).max()) for i in users)
            stated = a["inverse"]["curves"].get(name, {}).get("bound_N", INVERSE_BOUND)[p]
            out.append(SpecCheck(f"thrust inversion |F(n(f)) - f| of {name} (manifest's bound)",
                                 f"C {p}", worst, stated, "N"))


def table(checks: list[SpecCheck]) -> str:
    """The checks as a text table (one line each)."""
    head = f"{'spec-level check (oracle from the spec file)':<56} {'against':<9} {'error':>9} {'bound':>8}  status"
    lines = [head, "-" * len(head)]
    for ch in checks:
        unit = "" if ch.unit == "rel" else f" {ch.unit}"
        lines.append(f"{ch.quantity:<56.56} {ch.against:<9} {ch.error:9.2e} {ch.bound:8.0e}"
                     f"  {'ok' if ch.ok else 'FAIL'}{unit}")
    return "\n".join(lines)
