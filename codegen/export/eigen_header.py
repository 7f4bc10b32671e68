"""The Eigen harness's vehicle header (templates/eigen_vehicle.hpp.j2), rendered from the
numbers the caller hands in: the oracle's reading of the spec, so that the second witness
shares nothing with the generator but the manifest's labels (prefix, spec hash, flag bits)."""

from __future__ import annotations

import math

import numpy as np

from codegen import __version__
from codegen.export.jinja_env import environment


def _num(x) -> str:
    """A double as C++ text (non-finite values through numeric_limits)."""
    x = float(x)
    if math.isnan(x):
        return "std::numeric_limits<double>::quiet_NaN()"
    if math.isinf(x):
        return ("" if x > 0 else "-") + "std::numeric_limits<double>::infinity()"
    return repr(x)


def render_eigen_vehicle(prefix: str, spec_hash: str, flags: dict, setup) -> str:
    """Text of ``uvac_eigen_vehicle.hpp``: ``setup`` is a ControllerSetup of the oracle (period,
    gains, weights, reference model, base parameters with gains and bounds, thrusters)."""
    def nums(values):
        return [_num(v) for v in np.asarray(values, dtype=float).reshape(-1)]

    tolerance = None   # the quaternion tick's bound on ||q|^2 - 1|; None: the Euler tick
    if setup.attitude == "quaternion":
        if "quaternion_tolerance" not in (setup.loop or {}):
            raise ValueError("quaternion attitude: the setup carries no loop quaternion_tolerance "
                             "(build it with folder_setup())")
        tolerance = _num(setup.loop["quaternion_tolerance"])
    thrusters = []
    for t in setup.thrusters:   # kinds checked by the oracle's reader; K None unless quadratic
        mod = t["model"]
        thrusters.append({
            "name": t["name"], "position": nums(t["position"]), "direction": nums(t["direction"]),
            "thrust_min": _num(t["thrust_min"]), "thrust_max": _num(t["thrust_max"]),
            "kind": mod["kind"].upper(), "K": _num(mod["K"] or 0.0),
            "powers": [str(int(p)) for p in mod["powers"]],
            "coefficients": nums(mod["coefficients"]),
            "n_min": _num(mod["n_min"]), "n_max": _num(mod["n_max"])})
    context = {
        "prefix": prefix, "spec_hash": spec_hash, "tool_version": __version__, "flags": flags,
        "period": _num(setup.period), "t11": _num(setup.t11), "q1": _num(setup.q1),
        "vectors": {"T12": nums(setup.T12), "r": nums(setup.r), "q2": nums(setup.q2),
                    "omega": nums(setup.omega), "zeta": nums(setup.zeta), "K": nums(setup.K)},
        "projection": bool(setup.projection),
        "theta_b": [{"name": n, "nominal": _num(v), "gamma": _num(g), "lower": _num(lo),
                     "upper": _num(hi)}
                    for n, v, g, lo, hi in zip(setup.names, setup.theta_b_nominal, setup.gamma,
                                               setup.lower, setup.upper)],
        "dofs": [str(int(d)) for d in setup.dofs], "weights": nums(setup.weights),
        "thrusters": thrusters, "quaternion_tolerance": tolerance}
    return environment().get_template("eigen_vehicle.hpp.j2").render(context)
