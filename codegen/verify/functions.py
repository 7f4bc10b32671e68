"""Rung 1 of the verification ladder: generated C (double and float) against the oracle, over
the random and adversarial inputs of :mod:`codegen.verify.samples` (docs/verification.md,
"uvac verify": the float build is judged at the float-rounded inputs).
"""

from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from codegen import oracle
from codegen.bindings.clib import Library, PendingBuild, read_manifest
from codegen.verify.samples import controller_samples, sample_pairs
from codegen.verify.spec_checks import spec_checks, table as spec_table

DOUBLE_BOUND = 1e-12
# Float bounds, measured over 10,000 samples of each shipped vehicle (docs/verification.md):
# the worst error is ~1.2e-6 (forward dynamics, large velocities) and ~6e-5 for d/dt J^-1 within
# 1e-6 rad of pitch +-90 deg, where the Euler rates grow as 1/cos(theta). Bounds leave ~5-8x.
FLOAT_BOUND = 1e-5
# J: 1/cos(pitch) terms; plant_rk4 (steps that turn by <= 0.05 rad): worst 6.6e-6 over 10,000;
# the adaptation rate Gamma psi_q^T sigma_q (also an output of control_step) sums products of
# both signs: 1.83e-5 on a drawn 7-thruster vehicle of `make fuzz` (3.5e-14 in double)
FLOAT_BOUND_BY_FUNCTION = {"kinematics": 5e-4, "plant_dynamics": 5e-4, "plant_rk4": 5e-5,
                           "adaptation": 5e-5, "control_step": 5e-5}
# Below this output norm the relative error is meaningless; compare absolutely against it.
NORM_FLOOR = 1e-9


def bound(precision: str, function: str) -> float:
    """The rung-1 bound on the norm-wise relative error of a function's outputs."""
    if precision == "double":
        return DOUBLE_BOUND
    return FLOAT_BOUND_BY_FUNCTION.get(function, FLOAT_BOUND)


@dataclass
class ErrorStat:
    max_abs: float = 0.0
    max_rel: float = 0.0

    def add(self, got: np.ndarray, want: np.ndarray) -> None:
        diff = float(np.linalg.norm(got - want))
        diff = diff if not np.isnan(diff) else np.inf   # a NaN output is the worst error
        rel = diff / max(float(np.linalg.norm(want)), NORM_FLOOR)
        self.max_abs = max(self.max_abs, diff)
        self.max_rel = max(self.max_rel, rel)


@dataclass
class Report:
    samples: int
    rows: dict[tuple[str, str, str], ErrorStat] = field(default_factory=dict)  # (precision, fn, output)
    near_singular: int = 0  # model samples with pitch within 1e-3 rad of +-90 deg
    spec: list = field(default_factory=list)  # SpecCheck rows (codegen.verify.spec_checks)

    def stat(self, precision: str, fn: str, out: str) -> ErrorStat:
        return self.rows.setdefault((precision, fn, out), ErrorStat())

    @property
    def failures(self) -> list[tuple[str, str, str]]:
        return [k for k, s in self.rows.items() if not s.max_rel <= bound(k[0], k[1])]

    @property
    def spec_failures(self) -> list:
        return [ch for ch in self.spec if not ch.ok]

    @property
    def ok(self) -> bool:
        return not self.failures and not self.spec_failures and self.samples > 0

    def table(self) -> str:
        """The spec-level checks, then one line per function output."""
        head = (f"{'function':<18} {'output':<10} {'double abs':>11} {'double rel':>11} "
                f"{'float abs':>11} {'float rel':>11} {'float bound':>11}  status")
        lines = [f"generated C vs oracle, {self.samples} samples; max norm-wise relative error "
                 f"|c - o| / |o|; double bound {DOUBLE_BOUND:.0e}", head, "-" * len(head)]
        keys = list(dict.fromkeys((fn, out) for _, fn, out in self.rows))   # the manifest's order
        for fn, out in keys:
            d = self.rows.get(("double", fn, out), ErrorStat())
            f = self.rows.get(("float", fn, out), ErrorStat())
            bad = [p for p in ("double", "float") if (p, fn, out) in self.failures]
            lines.append(f"{fn:<18} {out:<10} {d.max_abs:11.2e} {d.max_rel:11.2e} {f.max_abs:11.2e} "
                         f"{f.max_rel:11.2e} {bound('float', fn):11.0e}  "
                         f"{'FAIL ' + ','.join(bad) if bad else 'ok'}")
        return spec_table(self.spec) + "\n\n" + "\n".join(lines)


def control_oracle(setup):
    """{function: callable(inputs) -> outputs} of the oracle, configured from the oracle's own
    reading of the spec (:func:`codegen.oracle.controller_setup`): gains, adaptation
    gains, bounds and the reference model never come from the manifest."""
    names, t11, T12, r, gamma = setup.names, setup.t11, setup.T12, setup.r, setup.gamma
    att = oracle.ATTITUDES[setup.attitude]
    bounds = {"lower": setup.lower, "upper": setup.upper} if setup.projection else {}
    state = ("eta", "nu", "x_r", "xr_dot", "xr_ddot")

    def law(x, keys=("tau", "sigma", "s_q")):
        out = oracle.control_law(*(x[k] for k in state), x["theta_hat"], names, t11, T12, r, att)
        return {k: out[k] for k in keys}

    def rate(x, **box):
        return oracle.adaptation(*(x[k] for k in state), x["theta_hat"], names, t11, T12, gamma,
                                 **box, attitude=att)

    def lyap(x):
        out = oracle.lyapunov(*(x[k] for k in state[:4]), x["theta_b"], x["theta_hat"], names,
                              t11, T12, setup.K, r, setup.q1, setup.q2, gamma, att)
        return {k: np.atleast_1d(out[k]) for k in ("V", "L", "V_e")}

    def ref(x):
        xn, vn, an = att.reference_step(setup.omega, setup.zeta, setup.period, x["x_r"],
                                        x["xr_dot"], x["x_d"])
        return {"x_r_next": xn, "xr_dot_next": vn, "xr_ddot_next": an}

    def diag(x):
        out = oracle.diagnostics(x["nu"], x["e"], x["sigma"], x["sigma_q"], x["theta_hat"], names,
                                 t11, T12, setup.K, r, setup.q1, setup.q2)
        return {k: np.atleast_1d(v) for k, v in out.items()}

    return {
        "control_step": lambda x: dict(law(x, ("tau", "sigma", "sigma_q", "e")),
                                       theta_hat_dot=rate(x)),
        "diagnostics": diag,
        "control_law": law,
        "regressor": lambda x: {"psi": oracle.regressor(*(x[k] for k in state), names, t11, T12,
                                                        att)},
        "adaptation": lambda x: {"theta_hat_dot": rate(x, **bounds)},
        "lyapunov": lyap,
        "reference_model": ref,
        "reference_accel": lambda x: {"xr_ddot": att.reference_accel(
            setup.omega, setup.zeta, x["x_r"], x["xr_dot"], x["x_d"])},
    }


def _plant_rate(eta, nu, tau, v_c, params, att) -> tuple[np.ndarray, np.ndarray]:
    """(pose rate, nu_dot), nu_dot with the NED current v_c seen in the body; a quaternion pose's
    restoring force from R's bottom row (the attitude's, defined at any attitude)."""
    R = att.rotation(eta)
    nu_c = np.r_[R.T @ v_c, 0.0, 0.0, 0.0]
    g = None if att.POSE == 6 else att.restoring(np.r_[params.W_minus_B, params.rW_minus_rB],
                                                 eta, {"R": R})
    return att.pose_rate(eta, nu), oracle.forward_dynamics(eta, nu, tau, nu_c, params, g)


def _parameters(x: dict, names):
    return oracle.unpack_theta(np.asarray(x["theta"], dtype=float).reshape(-1), names)


def plant_oracle(x: dict, names, att=oracle.EULER) -> dict:
    """The oracle of plant_dynamics (:func:`_plant_rate`)."""
    eta_dot, nu_dot = _plant_rate(x["eta"], x["nu"], x["tau"], x["v_c"], _parameters(x, names), att)
    return {"eta_dot": eta_dot, "nu_dot": nu_dot}


def plant_rk4_oracle(x: dict, names, att=oracle.EULER) -> dict:
    """The oracle of plant_rk4: the classical RK4 step of :func:`plant_oracle` over h, the
    external force turned into the body by each stage's R^T (the oracle's rotations), a
    quaternion normalised after the step: the verifier's own integrator."""
    h, F = float(np.asarray(x["h"]).reshape(-1)[0]), x["external"]
    params = _parameters(x, names)   # once, not per stage

    def rate(eta, nu):
        tau = x["tau"] + np.r_[att.rotation(eta).T @ F[:3], F[3:]]
        return _plant_rate(eta, nu, tau, x["v_c"], params, att)

    eta, nu = x["eta"], x["nu"]
    k1 = rate(eta, nu)
    k2 = rate(eta + h / 2 * k1[0], nu + h / 2 * k1[1])
    k3 = rate(eta + h / 2 * k2[0], nu + h / 2 * k2[1])
    k4 = rate(eta + h * k3[0], nu + h * k3[1])
    eta_next = eta + h / 6 * (k1[0] + 2 * k2[0] + 2 * k3[0] + k4[0])
    return {"eta_next": att.normalise(eta_next),
            "nu_next": nu + h / 6 * (k1[1] + 2 * k2[1] + 2 * k3[1] + k4[1])}


def function_oracles(manifest: dict, spec_path):
    """({function: callable(inputs) -> outputs} of the oracle for every generated function of the
    manifest, the oracle's ControllerSetup or None). Numbers from the spec file, names only from
    the manifest."""
    names = [p["name"] for p in manifest["theta"]]
    checks = {fn: (lambda fn: lambda args: oracle.evaluate(fn, args, names))(fn) for fn in oracle.FUNCTIONS}
    att = oracle.ATTITUDES[(manifest.get("control") or {}).get("attitude", "euler")]
    checks["plant_dynamics"] = lambda x: plant_oracle(x, names, att)
    checks["plant_rk4"] = lambda x: plant_rk4_oracle(x, names, att)
    setup = None
    if manifest.get("control"):
        setup = oracle.controller_setup(spec_path, [p["name"] for p in manifest["control"]["theta_b"]], names)
        setup.loop = manifest["loop"]
        checks.update(control_oracle(setup))
    return checks, setup


def verify(gen_dir, samples: int = 1000, seed: int = 0, precisions=("double", "float"),
           progress=None, spec_path=None, building=None) -> Report:
    """Compare every generated function with the oracle over `samples` random inputs, after the
    spec-level checks (:mod:`codegen.verify.spec_checks`).

    The oracle takes every number from the spec file (default: the folder's verbatim copy
    ``spec.toml``) and only the names of theta and theta_b from the manifest. ``building``: a
    PendingBuild the caller already started (default: started here).
    """
    gen_dir = Path(gen_dir)
    spec_path = Path(spec_path) if spec_path else gen_dir / "spec.toml"
    manifest = read_manifest(gen_dir)
    # the compilers run while the oracle works: its cases need no C (a build error still
    # surfaces here, after them)
    if building is None:
        building = PendingBuild(gen_dir, precisions)
    cases = _oracle_cases(manifest, spec_path, samples, seed, precisions, progress)
    building.result()
    libs = {p: Library(gen_dir, p, build_first=False) for p in precisions}
    report = Report(samples, spec=spec_checks(manifest, spec_path, libs))
    # preallocated ctypes buffers per function: the per-call marshalling was ~1 s of 500 samples
    bound = {(p, fn): libs[p].bind(fn) for p, calls in (cases[0][1] if cases else {}).items()
             for fn, _, _ in calls}
    for near_singular, per_precision in cases:
        report.near_singular += near_singular
        for precision, calls in per_precision.items():
            for fn, args, want in calls:
                f = bound[precision, fn]
                for out, got in zip(f.output_names, f(**args)):
                    report.stat(precision, fn, out).add(np.asarray(got, dtype=np.float64),
                                                        want[out])
    return report


def _oracle_cases(manifest, spec_path, samples, seed, precisions, progress) -> list:
    """[(near-singular 0/1, {precision: [(function, inputs, oracle outputs)]})] per sample: the
    inputs rounded to float for the float build, so its comparison sees the C arithmetic only."""
    checks, setup = function_oracles(manifest, spec_path)
    functions = [(f["name"], [p["name"] for p in f["inputs"]]) for f in manifest["functions"]
                 if f["name"] in checks]
    cases = []
    for k, (x, xc) in enumerate(sample_pairs(np.random.default_rng(seed), samples, manifest, spec_path,
                                             setup)):
        per_precision = {}
        for precision in precisions:
            rounded = {tag: values if precision == "double" else
                       {n: v.astype(np.float32).astype(np.float64) for n, v in values.items()}
                       for tag, values in (("model", x), ("control", xc))}
            calls = []
            for fn, inputs in functions:
                xin = rounded["control" if controller_samples(fn, manifest) else "model"]
                args = {n: xin[n] for n in inputs}
                calls.append((fn, args, checks[fn](args)))
            per_precision[precision] = calls
        cases.append((int(abs(np.cos(x["eta"][4])) < 1e-3), per_precision))
        if progress and (k + 1) % max(1, samples // 20) == 0:
            progress(k + 1, samples)
    return cases
