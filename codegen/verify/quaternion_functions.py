"""Rung 1 for a spec with ``attitude = "quaternion"``: its generated controller functions against
the oracle's numpy quaternion law (codegen/oracle/quaternion.py), at attitudes everywhere on the
sphere, pitch +-90 deg included."""

from __future__ import annotations

import numpy as np

from codegen import oracle
from codegen.oracle import quaternion as oq
from codegen.oracle.law import parameter_energy

# the SIL plant of the variant: a model function, but its pose is the controller's [p; q]
QUATERNION_PLANT = {"quaternion_plant": (("eta", "nu", "tau", "v_c", "theta"), ("eta_dot", "nu_dot"))}


def _parts(x):
    return {"p": x["eta"][:3], "q": x["eta"][3:], "nu": x["nu"], "p_r": x["x_r"][:3],
            "q_r": x["x_r"][3:], "pr_dot": x["xr_dot"][:3], "w_r": x["xr_dot"][3:],
            "pr_ddot": x["xr_ddot"][:3], "w_r_dot": x["xr_ddot"][3:]}


def quaternion_control_oracle(setup) -> dict:
    """{function: callable(inputs) -> outputs}, every number from the oracle's own setup
    (``diagnostics`` is the Euler variant's: V, L take the same form in both)."""
    names, t11 = setup.names, setup.t11

    def step(x):
        st = oq.quaternion_law(**_parts(x), theta_b=x["theta_hat"], names=names, t11=t11,
                               T12=setup.T12, r=setup.r)
        rate = oq.quaternion_adaptation(st, x["nu"], names, t11, setup.gamma)
        return {"tau": st["tau"], "sigma": st["sigma"], "sigma_q": st["sigma_q"], "e": st["e"],
                "theta_hat_dot": rate}

    def lyap(x):
        st = oq.quaternion_law(**_parts(x), theta_b=x["theta_b"], names=names, t11=t11,
                               T12=setup.T12, r=setup.r)
        out = oq.quaternion_lyapunov(st, x["nu"], x["theta_b"], names, setup.K, setup.r, setup.q1,
                                     setup.q2)
        V_e = out["V"] + parameter_energy(x["theta_hat"], x["theta_b"], setup.gamma)
        return {"V": np.atleast_1d(out["V"]), "L": np.atleast_1d(out["L"]), "V_e": np.atleast_1d(V_e)}

    def ref(x):
        p, v, a, q, w, wd = oq.quaternion_reference_step(
            setup.omega, setup.zeta, setup.period, x["x_r"][:3], x["xr_dot"][:3], x["x_r"][3:],
            x["xr_dot"][3:], x["x_d"][:3], x["x_d"][3:])
        return {"x_r_next": np.r_[p, q], "xr_dot_next": np.r_[v, w], "xr_ddot_next": np.r_[a, wd]}

    def accel(x):
        return {"xr_ddot": oq.quaternion_reference_accel(
            setup.omega, setup.zeta, x["x_r"][:3], x["xr_dot"][:3], x["x_r"][3:], x["xr_dot"][3:],
            x["x_d"][:3], x["x_d"][3:])}

    return {"control_step": step, "reference_model": ref, "reference_accel": accel,
            "lyapunov": lyap}


def quaternion_plant_oracle(x: dict, names) -> dict:
    """The oracle of quaternion_plant: p_dot = R(q) v, q_dot = 1/2 T(q) omega, and the oracle's
    forward dynamics at the Euler angles of q, whose restoring force depends only on R's bottom
    row, well defined at any attitude."""
    q = x["eta"][3:]
    R = oq.Rquat(q / np.linalg.norm(q))
    eta6 = np.r_[x["eta"][:3], oq.quat_to_euler(q)]
    nu_c = np.r_[R.T @ x["v_c"], 0.0, 0.0, 0.0]
    nu = x["nu"]
    return {"eta_dot": np.r_[R @ nu[:3], 0.5 * oq.Tquat(q) @ nu[3:]],   # R of q / |q|
            "nu_dot": oracle.evaluate("forward_dynamics", {"eta": eta6, "nu": nu, "tau": x["tau"],
                                                           "nu_c": nu_c, "theta": x["theta"]},
                                      names)["nu_dot"]}


def _unit(rng) -> np.ndarray:
    q = rng.normal(size=4)
    return q / np.linalg.norm(q)


def sample_quaternion_inputs(rng, x: dict, theta_b_nominal: np.ndarray) -> dict:
    """Controller inputs of the quaternion variant: any attitude (a quarter of the samples at
    pitch exactly +-90 deg), the reference within ~60 deg of it, either quaternion sign."""
    q = _unit(rng)
    if rng.uniform() < 0.25:
        q = oq.euler_to_quat(rng.uniform(-np.pi, np.pi), rng.choice([-1, 1]) * np.pi / 2,
                             rng.uniform(-np.pi, np.pi))
    small = rng.normal(0, 0.3, 3)
    q_r = oq.quat_mult(q, np.r_[np.cos(np.linalg.norm(small) / 2),
                                np.sin(np.linalg.norm(small) / 2) * small / np.linalg.norm(small)])
    q_r = q_r if rng.uniform() < 0.5 else -q_r
    p = x["eta"][:3]
    p_r = p + rng.normal(0, 1, 3)
    return {"eta": np.r_[p, q], "nu": x["nu"], "x_r": np.r_[p_r, q_r],
            "xr_dot": rng.normal(0, 0.5, 6), "xr_ddot": rng.normal(0, 0.5, 6),
            "x_d": np.r_[p_r + rng.normal(0, 3, 3), _unit(rng)],
            "theta_hat": theta_b_nominal * rng.uniform(0.5, 1.5, theta_b_nominal.size),
            "theta_b": theta_b_nominal * rng.uniform(0.5, 1.5, theta_b_nominal.size),
            "e": np.r_[rng.normal(0, 1, 3), rng.normal(0, 0.5, 3)],
            "sigma": rng.normal(0, 1, 6), "sigma_q": rng.normal(0, 1, 6)}
