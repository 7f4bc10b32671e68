"""The physics the spec checks need: M_RB about CO, the allocation matrix B and its rank over
the controlled DOFs, positive semi-definiteness."""

from __future__ import annotations

import numpy as np

from codegen.facts import DOF_NAMES
from codegen.spec.schema import _PSD_RTOL, _RANK_RTOL


def _skew(r) -> np.ndarray:
    """S(r) with S(r) a = r x a (Fossen's Smtrx)."""
    x, y, z = r
    return np.array([[0.0, -z, y], [z, 0.0, -x], [-y, x, 0.0]])


def _m_rb(m, r_g, inertia_co) -> np.ndarray:
    S = _skew(r_g)
    return np.block([[m * np.eye(3), -m * S], [m * S, inertia_co]])


def _b_alloc(positions, directions) -> np.ndarray:
    cols = [np.concatenate([d, np.cross(r, d)]) for r, d in zip(positions, directions)]
    return np.array(cols).T.reshape(6, len(cols))


def _psd_ok(A) -> tuple[bool, float]:
    eig = np.linalg.eigvalsh(0.5 * (A + A.T))
    return bool(eig[0] >= -_PSD_RTOL * np.max(np.abs(eig))), float(eig[0])


def _check_rank(p, poses, dofs):
    """B_alloc restricted to the controlled rows must have full row rank."""
    B = _b_alloc([r for r, _ in poses], [d for _, d in poses])[list(dofs)]
    U, s, _ = np.linalg.svd(B)
    rank = int(np.sum(s > _RANK_RTOL * s[0])) if s.size and s[0] > 0 else 0
    if rank == len(dofs):
        return
    null = U[:, rank:]                       # DOF combinations no thrust vector can produce
    weight = np.linalg.norm(null, axis=1)    # how much of each DOF lies in that space
    lost = [DOF_NAMES[dofs[i]] for i in np.flatnonzero(weight > 0.1)]
    names = ", ".join(DOF_NAMES[i] for i in dofs)
    fix = (f"remove '{lost[0]}'" if len(lost) == 1 else f"remove {len(dofs) - rank} of them")
    p.add("allocation.controlled_dofs",
          f"the thrusters cannot actuate the controlled DOFs independently: rank of B_alloc over "
          f"[{names}] is {rank} < {len(dofs)}; not independently reachable: {', '.join(lost)}; "
          f"{fix} from controlled_dofs or change the thruster layout")
