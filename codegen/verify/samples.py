"""The adversarial inputs of rung 1 (codegen/verify/functions.py), the folder's reference vectors
and `uvac diff`: model samples and, per model sample, the controller's (docs/verification.md,
"uvac verify", lists what they cover).
"""

from __future__ import annotations

import numpy as np

from codegen import oracle


def controller_samples(fn: str, manifest: dict) -> bool:
    """Whether fn takes the controller's samples (poses of the attitude) or the model's (the
    oracle's model functions, and the Euler plant: Euler angles anywhere, pitch near +-90 deg
    included)."""
    attitude = (manifest.get("control") or {}).get("attitude", "euler")
    return fn not in oracle.FUNCTIONS and not (fn == "plant_dynamics" and attitude == "euler")


def sample_pairs(rng, n: int, manifest: dict, spec_path=None, setup=None):
    """(model inputs, controller inputs) per sample, around the spec file's nominal parameters
    (the controller's only with a [control] table, ``setup`` the oracle's), or without a spec
    file around the manifest's own nominal values (`uvac diff`)."""
    names = [p["name"] for p in manifest["theta"]]
    if spec_path is not None:
        nominal = oracle.theta_nominal(oracle.read_vehicle(spec_path), names)
        control = (setup.theta_b_nominal, setup.attitude, setup.scale) if setup else None
    else:
        nominal = np.array([p["nominal"] for p in manifest["theta"]])
        c = manifest.get("control")
        base = (c or {}).get("theta_b", [])
        control = c and (np.array([p["nominal"] for p in base]), c.get("attitude", "euler"),
                         np.array([p["scale"] for p in base]))
    for x in sample_inputs(rng, n, nominal, names):
        yield x, {**x, **sample_control_inputs(rng, x, *control)} if control else x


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


def _around(rng, nominal: np.ndarray, scale) -> np.ndarray:
    """nominal x U(0.5, 1.5); where the nominal is 0 (a coupling), its scale x U(-0.5, 0.5) from
    the same draws, so that the constants that multiply it (its K_theta, ...) meet a non-zero."""
    u = rng.uniform(0.5, 1.5, nominal.size)
    return nominal * u if scale is None else np.where(nominal != 0, nominal * u, (u - 1.0) * scale)


def sample_control_inputs(rng, x: dict, theta_b_nominal: np.ndarray, attitude: str = "euler",
                          scale=None) -> dict:
    """Controller inputs around a model sample: reference near the pose, estimates +-50 %
    (couplings of nominal 0: +-50 % of their ``scale``).

    Euler angles: pitch is kept within +-80 deg: near +-90 deg the law's sums cancel at the
    1/cos(theta) scale of J (condition ~1e6 at 1e-6 rad), so its outputs are ill-conditioned in
    any arithmetic, and the embedded loop refuses such attitudes (a fault) before the law runs.
    Quaternion: any attitude (a quarter of the samples at pitch exactly +-90 deg), the reference
    within ~60 deg of it, either quaternion sign.
    """
    quaternion = attitude == "quaternion"
    if quaternion:
        q = _unit(rng)
        if rng.uniform() < 0.25:
            q = oracle.euler_to_quat(rng.uniform(-np.pi, np.pi), rng.choice([-1, 1]) * np.pi / 2,
                                     rng.uniform(-np.pi, np.pi))
        small = rng.normal(0, 0.3, 3)
        half = np.linalg.norm(small) / 2
        q_r = oracle.quat_mult(q, np.r_[np.cos(half), np.sin(half) * small / np.linalg.norm(small)])
        q_r = q_r if rng.uniform() < 0.5 else -q_r
        p = x["eta"][:3]
        eta, x_r, cos_pitch = np.r_[p, q], np.r_[p + rng.normal(0, 1, 3), q_r], 1.0
    else:
        eta = x["eta"].copy()
        if abs(np.cos(eta[4])) < np.cos(np.radians(80)):
            eta[4] = rng.uniform(-np.radians(80), np.radians(80))
        x_r = eta + np.r_[rng.normal(0, 1, 3), rng.normal(0, 0.3, 3)]
        cos_pitch = max(abs(np.cos(eta[4])), 1e-3)
    # plant_rk4's step: _short_step (why: docs/verification.md, "Function comparison"). No random
    # draw: the other samples stay as they were
    return {"eta": eta, "nu": x["nu"], "h": _short_step(x, cos_pitch), "x_r": x_r,
            "xr_dot": rng.normal(0, 0.5, 6), "xr_ddot": rng.normal(0, 0.5, 6),
            "x_d": np.r_[x_r[:3] + rng.normal(0, 3, 3), _unit(rng)] if quaternion
            else x_r + rng.normal(0, 3, 6),
            "theta_hat": _around(rng, theta_b_nominal, scale),
            "theta_b": _around(rng, theta_b_nominal, scale),
            # the diagnostics' inputs, as control_step gives them (any values: V, L are plain
            # functions of them)
            "e": np.r_[rng.normal(0, 1, 3), rng.normal(0, 0.5, 3) if quaternion
                       else rng.uniform(-np.pi, np.pi, 3)],
            "sigma": rng.normal(0, 1, 6), "sigma_q": rng.normal(0, 1, 6)}


def _short_step(x: dict, cos_pitch: float) -> np.ndarray:
    """plant_rk4's step, shortened where the attitude would turn by more than ~0.05 rad in it
    (h |omega| / cos(pitch) for Euler angles)."""
    turn = np.abs(x["nu"][3:6]).max() / cos_pitch
    return np.minimum(x["h"], 0.05 / turn) if turn > 0 else x["h"]


def _unit(rng) -> np.ndarray:
    q = rng.normal(size=4)
    return q / np.linalg.norm(q)
