"""Parsers of the vehicle, units, rigid body, added mass, damping and restoring tables."""

from __future__ import annotations

import json
import re

import numpy as np

from codegen.facts import DOF_NAMES
from codegen.spec.physics import _psd_ok, _skew
from codegen.spec.readers import (_fmt, _get_number, _get_vector, _hint, _is_list, _square,
                                      _symmetric)
from codegen.spec.schema import _C_NAME, _TRIANGLE_RTOL, SI_UNITS


def _parse_vehicle(p, t):
    name, sources, description = None, None, ""
    if t is None:
        return name, sources, description
    if "name" in t:
        v = t["name"]
        if not isinstance(v, str) or not _C_NAME.match(v):
            fix = re.sub(r"[^a-z0-9_]", "_", v.lower()) if isinstance(v, str) else ""
            fix = f"; try {fix!r}" if _C_NAME.match(fix) else ""
            p.add("vehicle.name", "must be a lower-case C identifier [a-z][a-z0-9_]* (it prefixes "
                                  f"every generated C symbol) (got {_fmt(v)}){fix}")
        else:
            name = v
    if "sources" in t:
        v = t["sources"]
        if not _is_list(v) or not v or not all(isinstance(s, str) and s.strip() for s in v):
            p.add("vehicle.sources", "must be a list of at least one non-empty citation string "
                                     f"(got {_fmt(v)})")
        else:
            sources = tuple(v)
    if "description" in t:
        if isinstance(t["description"], str):
            description = t["description"]
        else:
            p.add("vehicle.description", f"must be a string (got {_fmt(t['description'])})")
    return name, sources, description


def _parse_units(p, t):
    for key, si in SI_UNITS.items():
        if t is not None and key in t and t[key] != si:
            p.add(f"units.{key}", f"must be {json.dumps(si)}: uvac works in SI units and these "
                                  f"frames; convert the file (got {_fmt(t[key])})")


def _parse_rigid_body(p, t):
    """-> (mass, r_g, I_CG, I_CO, about); entries None where invalid."""
    mass = _get_number(p, t, "mass", "rigid_body.mass", positive=True)
    r_g = _get_vector(p, t, "r_g", "rigid_body.r_g", 3, " [x, y, z] in m")
    inertia, _ = _square(p, t, "inertia", "rigid_body.inertia", 3)
    about = None
    if t is not None and "inertia_about" in t:
        v = t["inertia_about"]
        if v in ("CG", "CO"):
            about = v
        else:
            p.add("rigid_body.inertia_about", 'must be one of "CG", "CO" (the point the tensor '
                  f"is about) (got {_fmt(v)}){_hint(v, ('CG', 'CO'))}")
    I_cg = I_co = None
    if inertia is None or not _symmetric(p, inertia, "rigid_body.inertia") or about is None:
        return mass, r_g, I_cg, I_co, about
    if about == "CG":
        I_cg = inertia
    elif mass is not None and r_g is not None:
        I_cg = inertia + mass * _skew(r_g) @ _skew(r_g)    # I_CG = I_O + m S(r_g)^2
    if I_cg is None:
        return mass, r_g, I_cg, I_co, about
    what = "inertia about CG" + (" (converted from the tensor about CO)" if about == "CO" else "")
    eig = np.linalg.eigvalsh(I_cg)
    if eig[0] <= 0:
        p.add("rigid_body.inertia", f"{what} must be positive definite (got principal moments "
                                    f"{np.round(eig, 6).tolist()})")
        return mass, r_g, None, None, about
    if eig[0] + eig[1] < eig[2] * (1 - _TRIANGLE_RTOL):
        p.add("rigid_body.inertia", f"{what}: principal moments {np.round(eig, 6).tolist()} "
              f"violate the triangle inequality I1 + I2 >= I3 ({eig[0]:.6g} + {eig[1]:.6g} < "
              f"{eig[2]:.6g}); no rigid body has this inertia")
        return mass, r_g, None, None, about
    if mass is not None and r_g is not None:
        I_co = I_cg - mass * _skew(r_g) @ _skew(r_g)        # parallel-axis theorem
    return mass, r_g, I_cg, I_co, about


def _parse_added_mass(p, t):
    M_A, diagonal = _square(p, t, "M_A", "added_mass.M_A", 6)
    if M_A is None or not _symmetric(p, M_A, "added_mass.M_A"):
        return None, diagonal
    ok, low = _psd_ok(M_A)
    if not ok:
        p.add("added_mass.M_A", "must be positive semi-definite in matrix sign, M_A = -[X_udot "
              f"...] (smallest eigenvalue {low:.6g}); flip the sign of hydrodynamic derivatives")
        return None, diagonal
    return M_A, diagonal


def _parse_damping(p, t):
    D_L, diagonal = _square(p, t, "linear", "damping.linear", 6)
    if D_L is not None:
        neg = [f"{DOF_NAMES[i]} {D_L[i, i]}" for i in range(6) if D_L[i, i] < 0]
        if neg:
            p.add("damping.linear", f"diagonal must be >= 0 in matrix sign, D_L = -[X_u ...] (got "
                                    f"{', '.join(neg)}); flip the sign of hydrodynamic derivatives")
            D_L = None
        elif not diagonal and not _psd_ok(D_L)[0]:
            p.add("damping.linear", "symmetric part (D_L + D_L^T)/2 must be positive "
                  f"semi-definite so damping dissipates energy (smallest eigenvalue "
                  f"{_psd_ok(D_L)[1]:.6g})")
            D_L = None
    d_Q = _get_vector(p, t, "quadratic", "damping.quadratic", 6, " (diagonal d_Q)")
    if d_Q is not None and np.any(d_Q < 0):
        neg = [f"{DOF_NAMES[i]} {d_Q[i]}" for i in range(6) if d_Q[i] < 0]
        p.add("damping.quadratic", f"must be >= 0 in matrix sign, d_Q = -[X_u|u| ...] (got "
                                   f"{', '.join(neg)}); flip the sign of hydrodynamic derivatives")
        d_Q = None
    return D_L, diagonal, d_Q


def _parse_restoring(p, t):
    rho, g, volume = (_get_number(p, t, k, f"restoring.{k}", positive=True)
                      for k in ("rho", "g", "volume"))
    return rho, g, volume, _get_vector(p, t, "r_b", "restoring.r_b", 3, " [x, y, z] in m")
