"""Rung 1 of the verification ladder: generated C (double and float) against the oracle.

Inputs are random and adversarial: attitudes anywhere (also far outside (-pi, pi]), pitch within
1e-3 rad of +-90 deg, zero states, large velocities and currents, and parameter vectors perturbed
around the nominal one (with non-zero couplings), kept physical (M positive definite).

The float build is judged against the oracle evaluated at the float-rounded inputs, so the bound
measures the arithmetic of the float code, not the rounding of its inputs.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from codegen import oracle
from codegen.bindings.clib import Library, PendingBuild, read_manifest
from codegen.verify.quaternion_functions import (QUATERNION_PLANT, quaternion_control_oracle,
                                                 quaternion_plant_oracle, sample_quaternion_inputs)

DOUBLE_BOUND = 1e-12
# Float bounds, measured over 10,000 samples of each shipped vehicle (docs/verification.md):
# the worst error is ~1.2e-6 (forward dynamics, large velocities) and ~6e-5 for d/dt J^-1 within
# 1e-6 rad of pitch +-90 deg, where the Euler rates grow as 1/cos(theta). Bounds leave ~5-8x.
FLOAT_BOUND = 1e-5
# J: 1/cos(pitch) terms; plant_rk4 (steps that turn by <= 0.05 rad): worst 6.6e-6 over 10,000
FLOAT_BOUND_BY_FUNCTION = {"kinematics": 5e-4, "plant_dynamics": 5e-4, "plant_rk4": 5e-5}
CONTROL_FUNCTIONS = {
    "control_law": (("eta", "nu", "x_r", "xr_dot", "xr_ddot", "theta_hat"), ("tau", "sigma", "s_q")),
    "regressor": (("eta", "nu", "x_r", "xr_dot", "xr_ddot"), ("psi",)),
    "adaptation": (("eta", "nu", "x_r", "xr_dot", "xr_ddot", "theta_hat"), ("theta_hat_dot",)),
    "lyapunov": (("eta", "nu", "x_r", "xr_dot", "xr_ddot", "theta_b", "theta_hat"), ("V", "L", "V_e")),
    "reference_model": (("x_r", "xr_dot", "x_d"), ("x_r_next", "xr_dot_next", "xr_ddot_next")),
    "control_step": (("eta", "nu", "x_r", "xr_dot", "xr_ddot", "theta_hat"),
                     ("tau", "sigma", "sigma_q", "e", "theta_hat_dot")),
    "diagnostics": (("nu", "e", "sigma", "sigma_q", "theta_hat"), ("V", "L")),
    "reference_accel": (("x_r", "xr_dot", "x_d"), ("xr_ddot",)),   # quaternion variant only
    # the Euler SIL's RK4 step: the controller's samples (pitch within +-80 deg), where the loop
    # flies; within 1e-3 rad of +-90 deg a 20 ms step is ill-conditioned in float arithmetic
    "plant_rk4": (("eta", "nu", "tau", "v_c", "theta", "external", "h"), ("eta_next", "nu_next")),
    **QUATERNION_PLANT,   # the quaternion SIL plant takes the controller's samples: pose [p; q]
}
MODEL_EXTRAS = {"plant_dynamics": (("eta", "nu", "tau", "v_c", "theta"), ("eta_dot", "nu_dot"))}
ALL_FUNCTIONS = {**oracle.FUNCTIONS, **MODEL_EXTRAS, **CONTROL_FUNCTIONS}
# Below this output norm the relative error is meaningless; compare absolutely against it.
NORM_FLOOR = 1e-9


@dataclass
class ErrorStat:
    max_abs: float = 0.0
    max_rel: float = 0.0
    worst_sample: int = -1

    def add(self, got: np.ndarray, want: np.ndarray, sample: int) -> None:
        diff = float(np.linalg.norm(got - want))
        rel = diff / max(float(np.linalg.norm(want)), NORM_FLOOR)
        self.max_abs = max(self.max_abs, diff)
        if rel > self.max_rel:
            self.max_rel, self.worst_sample = rel, sample


@dataclass
class Report:
    samples: int
    rows: dict[tuple[str, str, str], ErrorStat] = field(default_factory=dict)  # (precision, fn, output)
    bounds: dict[str, float] = field(default_factory=lambda: {"double": DOUBLE_BOUND, "float": FLOAT_BOUND})
    near_singular: int = 0  # model samples with pitch within 1e-3 rad of +-90 deg
    spec: list = field(default_factory=list)  # SpecCheck rows (codegen.verify_spec)

    def stat(self, precision: str, fn: str, out: str) -> ErrorStat:
        return self.rows.setdefault((precision, fn, out), ErrorStat())

    def bound(self, precision: str, fn: str) -> float:
        if precision == "float":
            return FLOAT_BOUND_BY_FUNCTION.get(fn, self.bounds["float"])
        return self.bounds[precision]

    @property
    def failures(self) -> list[tuple[str, str, str]]:
        return [k for k, s in self.rows.items() if not s.max_rel <= self.bound(k[0], k[1])]

    @property
    def spec_failures(self) -> list:
        return [ch for ch in self.spec if not ch.ok]

    @property
    def ok(self) -> bool:
        return not self.failures and not self.spec_failures and self.samples > 0

    def table(self) -> str:
        from codegen.verify.spec_checks import table as spec_table

        return spec_table(self.spec) + "\n\n" + self.function_table()

    def function_table(self) -> str:
        head = (f"{'function':<18} {'output':<10} {'double abs':>11} {'double rel':>11} "
                f"{'float abs':>11} {'float rel':>11} {'float bound':>11}  status")
        lines = [f"generated C vs oracle, {self.samples} samples; max norm-wise relative error "
                 f"|c - o| / |o|; double bound {self.bounds['double']:.0e}", head, "-" * len(head)]
        present = {(fn, out) for _, fn, out in self.rows}
        keys = [(fn, out) for fn, (_, outs) in ALL_FUNCTIONS.items() for out in outs if (fn, out) in present]
        for fn, out in keys:
            d = self.rows.get(("double", fn, out), ErrorStat())
            f = self.rows.get(("float", fn, out), ErrorStat())
            bad = [p for p in ("double", "float") if (p, fn, out) in self.failures]
            lines.append(f"{fn:<18} {out:<10} {d.max_abs:11.2e} {d.max_rel:11.2e} {f.max_abs:11.2e} "
                         f"{f.max_rel:11.2e} {self.bound('float', fn):11.0e}  {'FAIL ' + ','.join(bad) if bad else 'ok'}")
        return "\n".join(lines)


def _coupling_scale(names: list[str], nominal: np.ndarray) -> np.ndarray:
    """Typical magnitude of each parameter, used to size random couplings where nominal is 0."""
    val = dict(zip(names, nominal))
    m = abs(val["m"])
    inertia = [abs(val[f"I_{a}{a}"]) for a in "xyz"]
    diag_M = [m + abs(val.get(f"MA_{i}{i}", 0.0)) for i in (1, 2, 3)] + \
             [inertia[i] + abs(val.get(f"MA_{i + 4}{i + 4}", 0.0)) for i in range(3)]
    weight = abs(val.get("W_minus_B", 0.0)) + 9.81 * m
    out = np.empty(len(names))
    for k, name in enumerate(names):
        if name.startswith("m_"):
            out[k] = 0.02 * m  # CG a couple of centimetres off CO
        elif name.startswith("I_"):
            i, j = "xyz".index(name[2]), "xyz".index(name[3])
            out[k] = 0.05 * np.sqrt(inertia[i] * inertia[j])
        elif name.startswith("MA_"):
            i, j = int(name[3]) - 1, int(name[4]) - 1
            out[k] = 0.05 * np.sqrt(diag_M[i] * diag_M[j])
        elif name.startswith(("DL_", "DQ_")):
            group = [abs(v) for n, v in val.items() if n.startswith(name[:3])]
            out[k] = 0.1 * max(group) if len(name) == 4 else 0.02 * max(group)
        else:  # restoring moments: a centimetre of metacentric offset
            out[k] = 0.01 * weight
    return out


def _random_theta(rng, nominal: np.ndarray, names: list[str]) -> np.ndarray:
    """Nominal theta scaled by factors in [0.5, 1.5], with random couplings where the nominal
    entry is zero (so off-diagonal code paths are exercised), resampled until M is PD."""
    scale = _coupling_scale(names, nominal)
    signed_positive = [k for k, n in enumerate(names)
                       if n == "m" or n.startswith("DQ_") or (n.startswith("DL_") and len(n) == 4)]
    for _ in range(100):
        theta = nominal * rng.uniform(0.5, 1.5, nominal.size)
        zero = nominal == 0
        theta[zero] = rng.uniform(-1.0, 1.0, zero.sum()) * scale[zero]
        theta[signed_positive] = np.abs(theta[signed_positive])
        M = oracle.evaluate("mass_matrix", {"theta": theta}, names)["M"]
        if np.linalg.eigvalsh(0.5 * (M + M.T)).min() > 1e-3 * np.abs(np.diag(M)).min():
            return theta
    raise RuntimeError("could not sample a positive-definite mass matrix")


def sample_inputs(rng: np.random.Generator, n: int, nominal: np.ndarray, names: list[str]):
    """Yield n input dicts (eta, nu, nu_dot, nu_c, tau, theta) covering the edge cases first."""
    for k in range(n):
        kind = k % 8
        eta = np.concatenate([rng.uniform(-50, 50, 3), rng.uniform(-np.pi, np.pi, 3)])
        nu = np.concatenate([rng.normal(0, 1.0, 3), rng.normal(0, 1.0, 3)])
        nu_dot = rng.normal(0, 1.0, 6)
        nu_c = np.concatenate([rng.normal(0, 0.5, 3), np.zeros(3)])
        tau = rng.normal(0, 30.0, 6)
        theta = _random_theta(rng, nominal, names)
        if kind == 0 and k < 8:
            eta, nu, nu_dot, nu_c, theta = np.zeros(6), np.zeros(6), np.zeros(6), np.zeros(6), nominal.copy()
        elif kind == 1:  # pitch within 1e-3 rad of +-90 deg
            eta[4] = rng.choice([-1.0, 1.0]) * (np.pi / 2 - rng.uniform(1e-6, 1e-3))
        elif kind == 2:  # large velocities and current
            nu = rng.normal(0, 1, 6) * np.array([10, 10, 10, 10, 10, 10])
            nu_c = np.concatenate([rng.normal(0, 3, 3), np.zeros(3)])
        elif kind == 3:  # angles far outside (-pi, pi]
            eta[3:] = rng.uniform(-50, 50, 3)
        elif kind == 4:  # zero velocity, zero current
            nu, nu_c = np.zeros(6), np.zeros(6)
        v_c = rng.normal(0, 0.5, 3)
        # the RK4 step's wrench and step from values already drawn (the random stream of the
        # other inputs stays as it was): zero with the zero state, else up to ~30 N, 0.5-20 ms
        external = np.r_[0.5 * tau[3:], 0.2 * tau[:3]] if k % 3 else np.zeros(6)
        h = np.array([0.0005 + 0.0195 * ((k * 7) % 10) / 9])
        yield {"eta": eta, "nu": nu, "nu_dot": nu_dot, "nu_c": nu_c, "tau": tau, "theta": theta,
               "v_c": v_c, "external": external, "h": h}


def control_oracle(setup):
    """{function: callable(inputs) -> outputs} of the oracle, configured from the oracle's own
    reading of the spec (:func:`codegen.oracle.controller_setup`): gains, adaptation
    gains, bounds and the reference model never come from the manifest."""
    oc = oracle

    names, t11, T12, r = setup.names, setup.t11, setup.T12, setup.r
    gamma = setup.gamma
    bounds = {"lower": setup.lower, "upper": setup.upper} if setup.projection else {}
    state = ("eta", "nu", "x_r", "xr_dot", "xr_ddot")

    def law(x, keys=("tau", "sigma", "s_q")):
        out = oc.control_law(*(x[k] for k in state), x["theta_hat"], names, t11, T12, r)
        return {k: out[k] for k in keys}

    def lyap(x):
        out = oc.lyapunov(*(x[k] for k in state[:4]), x["theta_b"], x["theta_hat"], names, t11, T12,
                          setup.K, r, setup.q1, setup.q2, gamma)
        return {k: np.atleast_1d(out[k]) for k in ("V", "L", "V_e")}

    def ref(x):
        xn, vn, an = oc.reference_step(setup.omega, setup.zeta, setup.period, x["x_r"],
                                       x["xr_dot"], x["x_d"])
        return {"x_r_next": xn, "xr_dot_next": vn, "xr_ddot_next": an}

    def step(x):
        rate = oc.adaptation(*(x[k] for k in state), x["theta_hat"], names, t11, T12, gamma)
        return dict(law(x, ("tau", "sigma", "sigma_q", "e")), theta_hat_dot=rate)

    def diag(x):
        out = oc.diagnostics(x["nu"], x["e"], x["sigma"], x["sigma_q"], x["theta_hat"], names, t11,
                             T12, setup.K, r, setup.q1, setup.q2)
        return {k: np.atleast_1d(v) for k, v in out.items()}

    return {
        "control_step": step,
        "diagnostics": diag,
        "control_law": law,
        "regressor": lambda x: {"psi": oc.regressor(*(x[k] for k in state), names, t11, T12)},
        "adaptation": lambda x: {"theta_hat_dot": oc.adaptation(*(x[k] for k in state), x["theta_hat"],
                                                                names, t11, T12, gamma, **bounds)},
        "lyapunov": lyap,
        "reference_model": ref,
    }


def sample_control_inputs(rng, x: dict, theta_b_nominal: np.ndarray, attitude: str = "euler") -> dict:
    """Controller inputs around a model sample: reference near the pose, estimates +-50 %.
    (``attitude = "quaternion"``: :func:`sample_quaternion_inputs`, any attitude.)

    Pitch is kept within +-80 deg: near +-90 deg the law's sums cancel at the 1/cos(theta)
    scale of J (condition ~1e6 at 1e-6 rad), so its outputs are ill-conditioned in any
    arithmetic, and the embedded loop refuses such attitudes (a fault) before the law runs.
    """
    if attitude == "quaternion":
        return sample_quaternion_inputs(rng, x, theta_b_nominal)
    eta = x["eta"].copy()
    if abs(np.cos(eta[4])) < np.cos(np.radians(80)):
        eta[4] = rng.uniform(-np.radians(80), np.radians(80))
    x_r = eta + np.r_[rng.normal(0, 1, 3), rng.normal(0, 0.3, 3)]
    # plant_rk4's step: the attitude may turn by at most ~0.05 rad in it (h |omega| / cos(pitch)).
    # A SIL step is a few ms at the rates a vehicle turns; 18 ms at 17 rad/s and 75 deg of pitch
    # crosses +-90 deg at its stages (a roll of 4,659 rad after one step), which no arithmetic
    # computes to 1e-12. No random draw: the other samples stay as they were
    turn = np.abs(x["nu"][3:6]).max() / max(abs(np.cos(eta[4])), 1e-3)
    h = np.minimum(x["h"], 0.05 / turn) if turn > 0 else x["h"]
    return {"eta": eta, "nu": x["nu"], "h": h, "x_r": x_r, "xr_dot": rng.normal(0, 0.5, 6),
            "xr_ddot": rng.normal(0, 0.5, 6), "x_d": x_r + rng.normal(0, 3, 6),
            "theta_hat": theta_b_nominal * rng.uniform(0.5, 1.5, theta_b_nominal.size),
            "theta_b": theta_b_nominal * rng.uniform(0.5, 1.5, theta_b_nominal.size),
            # the diagnostics' inputs, as control_step gives them (any values: V, L are plain
            # functions of them)
            "e": np.r_[rng.normal(0, 1, 3), rng.uniform(-np.pi, np.pi, 3)],
            "sigma": rng.normal(0, 1, 6), "sigma_q": rng.normal(0, 1, 6)}


def _plant_rate(eta, nu, tau, v_c, params) -> tuple[np.ndarray, np.ndarray]:
    """(eta_dot, nu_dot): eta_dot = J nu; nu_dot with the NED current v_c seen in the body."""
    nu_c = np.r_[oracle.Rzyx(*eta[3:6]).T @ v_c, 0.0, 0.0, 0.0]
    return oracle.J(eta) @ nu, oracle.forward_dynamics(eta, nu, tau, nu_c, params)


def _parameters(x: dict, names):
    return oracle.unpack_theta(np.asarray(x["theta"], dtype=float).reshape(-1), names)


def plant_oracle(x: dict, names) -> dict:
    """The oracle of plant_dynamics (:func:`_plant_rate`)."""
    eta_dot, nu_dot = _plant_rate(x["eta"], x["nu"], x["tau"], x["v_c"], _parameters(x, names))
    return {"eta_dot": eta_dot, "nu_dot": nu_dot}


def plant_rk4_oracle(x: dict, names) -> dict:
    """The oracle of plant_rk4: the classical RK4 step of :func:`plant_oracle` over h, the
    external force turned into the body by each stage's R^T (Fossen's Rzyx of the oracle)."""
    h, F = float(np.asarray(x["h"]).reshape(-1)[0]), x["external"]
    params = _parameters(x, names)   # once, not per stage

    def rate(eta, nu):
        tau = x["tau"] + np.r_[oracle.Rzyx(*eta[3:6]).T @ F[:3], F[3:]]
        return _plant_rate(eta, nu, tau, x["v_c"], params)

    eta, nu = x["eta"], x["nu"]
    k1 = rate(eta, nu)
    k2 = rate(eta + h / 2 * k1[0], nu + h / 2 * k1[1])
    k3 = rate(eta + h / 2 * k2[0], nu + h / 2 * k2[1])
    k4 = rate(eta + h * k3[0], nu + h * k3[1])
    return {"eta_next": eta + h / 6 * (k1[0] + 2 * k2[0] + 2 * k3[0] + k4[0]),
            "nu_next": nu + h / 6 * (k1[1] + 2 * k2[1] + 2 * k3[1] + k4[1])}


def function_oracles(manifest: dict, spec_path):
    """({function: callable(inputs) -> outputs} of the oracle for every generated function of the
    manifest, the oracle's ControllerSetup or None). Numbers from the spec file, names only from
    the manifest."""
    names = [p["name"] for p in manifest["theta"]]
    checks = {fn: (lambda fn: lambda args: oracle.evaluate(fn, args, names))(fn) for fn in oracle.FUNCTIONS}
    generated = {f["name"] for f in manifest["functions"]}
    if "plant_dynamics" in generated:
        checks["plant_dynamics"] = lambda x: plant_oracle(x, names)
    if "plant_rk4" in generated:
        checks["plant_rk4"] = lambda x: plant_rk4_oracle(x, names)
    if "quaternion_plant" in generated:
        checks["quaternion_plant"] = lambda x: quaternion_plant_oracle(x, names)
    setup = None
    if manifest.get("control"):
        setup = oracle.controller_setup(spec_path, [p["name"] for p in manifest["control"]["theta_b"]], names)
        setup.loop = manifest["loop"]
        euler = control_oracle(setup)
        checks.update(dict(quaternion_control_oracle(setup), diagnostics=euler["diagnostics"])
                      if setup.attitude == "quaternion" else euler)
    return checks, setup


def verify(gen_dir, samples: int = 1000, seed: int = 0, precisions=("double", "float"),
           progress=None, spec_path=None, building=None) -> Report:
    """Compare every generated function with the oracle over `samples` random inputs, after the
    spec-level checks (:mod:`codegen.verify_spec`).

    The oracle takes every number from the spec file (default: the folder's verbatim copy
    ``spec.toml``) and only the names of theta and theta_b from the manifest. ``building``: a
    PendingBuild the caller already started (default: started here).
    """
    from codegen.verify.spec_checks import spec_checks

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
    for k, (near_singular, per_precision) in enumerate(cases):
        report.near_singular += near_singular
        for precision, calls in per_precision.items():
            for fn, args, want in calls:
                f = bound[precision, fn]
                got = dict(zip(f.output_names, f(**args)))
                for out in ALL_FUNCTIONS[fn][1]:
                    report.stat(precision, fn, out).add(np.asarray(got[out], dtype=np.float64),
                                                        want[out], k)
    return report


def _oracle_cases(manifest, spec_path, samples, seed, precisions, progress) -> list:
    """[(near-singular 0/1, {precision: [(function, inputs, oracle outputs)]})] per sample: the
    inputs rounded to float for the float build, so its comparison sees the C arithmetic only."""
    names = [p["name"] for p in manifest["theta"]]
    nominal = oracle.theta_nominal(oracle.read_vehicle(spec_path), names)
    control = manifest.get("control")
    checks, setup = function_oracles(manifest, spec_path)
    theta_b_nominal = setup.theta_b_nominal if setup is not None else None
    rng = np.random.default_rng(seed)
    cases = []
    for k, x in enumerate(sample_inputs(rng, samples, nominal, names)):
        # the controller gets its own inputs (pitch kept off +-90 deg); the model keeps x
        xc = {**x, **sample_control_inputs(rng, x, theta_b_nominal, setup.attitude)} if control else x
        per_precision = {}
        for precision in precisions:
            rounded = {}
            for tag, values in (("model", x), ("control", xc)):
                rounded[tag] = values if precision == "double" else \
                    {n: v.astype(np.float32).astype(np.float64) for n, v in values.items()}
            calls = []
            for fn, check in checks.items():
                xin = rounded["control" if fn in CONTROL_FUNCTIONS else "model"]
                args = {n: xin[n] for n in ALL_FUNCTIONS[fn][0]}
                calls.append((fn, args, check(args)))
            per_precision[precision] = calls
        cases.append((int(abs(np.cos(x["eta"][4])) < 1e-3), per_precision))
        if progress and (k + 1) % max(1, samples // 20) == 0:
            progress(k + 1, samples)
    return cases
