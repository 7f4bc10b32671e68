"""The regressor of the logged dynamics, from the model the controller is generated from:

    tau - Delta = Y_b(eta, nu_r, nu_r_dot) theta_b,
    Y_b theta_b = M nu_r_dot + C(M, nu_r) nu_r + D(nu_r) nu_r + g(eta),   M = M_RB + M_A,

with theta_b the law's base parameters (control/base.py: the same columns, the same P) and
Delta = M_RB (nu_dot - nu_r_dot) + C_RB(nu) nu - C_RB(nu_r) nu_r the part of the rigid body that
a current separates from the added mass (zero without a current), taken at the spec's rigid body
(docs/identify.md, "The model"). Built in CasADi from codegen/model, mapped over the samples.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import casadi as ca
import numpy as np

from codegen.control.law import ControlModel
from codegen.model import dynamics
from codegen.model.parameters import unpack


@dataclass
class Regressor:
    names: tuple[str, ...]        # the base parameters (the law's, without the bias group)
    groups: tuple[str, ...]
    prior: np.ndarray             # theta_b of the spec
    size: np.ndarray              # each parameter's size in its own units (control/bounds.py)
    Y: ca.Function                # (eta, nu_r, nu_r_dot) -> the structural non-zeros of Y_b
    rows: np.ndarray              # the row and column of each non-zero
    cols: np.ndarray
    delta: ca.Function            # (nu, nu_r, nu_r_dot) -> Delta (6)
    model: ControlModel
    _maps: dict = field(default_factory=dict, repr=False)

    def evaluate(self, eta, nu_r, nu_r_dot, nu) -> tuple[np.ndarray, np.ndarray]:
        """(the non-zeros of Y_b (N, n_nz) at ``rows``, ``cols``; Delta (N, 6)) at N samples
        (arrays (N, 6)); through CasADi's function buffers, without copies."""
        return (_mapped(self.Y, (eta, nu_r, nu_r_dot), self._maps),
                _mapped(self.delta, (nu, nu_r, nu_r_dot), self._maps))

    def dense(self, nz: np.ndarray) -> np.ndarray:
        """Y_b (N, 6, n_b) from its non-zeros."""
        Y = np.zeros((len(nz), 6, len(self.names)))
        Y[:, self.rows, self.cols] = nz
        return Y


def _mapped(f: ca.Function, args, cache: dict) -> np.ndarray:
    """f over the rows of the (N, 6) arrays ``args``: (N, f's output size). A C-ordered (N, k)
    array is CasADi's column-major k x N, so the buffers take the arrays as they are. The mapped
    function of each (f, N) is made once (``cache``)."""
    N = len(args[0])
    key = (f.name(), N)
    if key not in cache:
        cache[key] = f.map(N).buffer()
    buf, run = cache[key]
    args = [np.ascontiguousarray(a, dtype=float) for a in args]
    out = np.empty((N, f.size1_out(0)))
    for i, a in enumerate(args):
        buf.set_arg(i, memoryview(a))
    buf.set_res(0, memoryview(out))
    run()
    return out


def regressor(spec) -> Regressor:
    """The regressor of a spec with a [control] table (Euler angles in eta: phi, theta enter g)."""
    model = ControlModel(spec)
    base, layout = model.base, model.layout
    n = len(base.columns)
    eta, nu_r, nu_r_dot, nu = (ca.SX.sym(k, 6) for k in ("eta", "nu_r", "nu_r_dot", "nu"))
    theta = ca.SX.sym("theta", layout.size)
    p = unpack(layout, theta)
    M = p.M_RB + p.M_A
    tau = (ca.mtimes(M, nu_r_dot) + ca.mtimes(dynamics.m2c(M, nu_r), nu_r)
           + ca.mtimes(dynamics.damping(p, nu_r), nu_r) + dynamics.gvect(p, eta))
    Y = ca.jacobian(tau, theta)[:, list(base.columns)]
    rows, cols = Y.sparsity().get_triplet()
    M_RB = ca.DM(spec.M_RB)
    nu_dot = nu_r_dot + dynamics.current_rate(nu, nu - nu_r)
    delta = (ca.mtimes(M_RB, nu_dot - nu_r_dot) + ca.mtimes(dynamics.m2c(M_RB, nu), nu)
             - ca.mtimes(dynamics.m2c(M_RB, nu_r), nu_r))
    return Regressor(names=base.names[:n], groups=base.groups[:n],
                     prior=np.asarray(model.theta_b_nominal[:n], float),
                     size=np.asarray(model.scale[:n], float),
                     Y=ca.Function("Y_b", [eta, nu_r, nu_r_dot], [ca.vertcat(*Y.nonzeros())]),
                     rows=np.array(rows), cols=np.array(cols),
                     delta=ca.Function("delta", [nu, nu_r, nu_r_dot], [delta]), model=model)
