"""Specs in and out of identification: a plant some fraction off a spec (the measurements of
docs/identify.md), and the spec with identified values written back, a comment per changed entry.

The base parameters map back to the spec's keys with the rigid body kept (mass, r_g and inertia
are weighed and measured on land; the base set holds M = M_RB + M_A, not the two apart):
M_A = M - M_RB, the damping as it is, volume = (m g - (W - B)) / (rho g) and
r_b = (r_g W - (r_g W - r_b B)) / B.
"""

from __future__ import annotations

import copy

import numpy as np

from codegen.spec import dump_toml, parse_spec

_SCALED = (("rigid_body", "mass"), ("rigid_body", "r_g"), ("rigid_body", "inertia"),
           ("added_mass", "M_A"), ("damping", "linear"), ("damping", "quadratic"))


def _scaled(value, rng, fraction):
    """Each number of a (nested) list or a number times 1 +- fraction, signs drawn."""
    if isinstance(value, list):
        return [_scaled(v, rng, fraction) for v in value]
    return float(value) * (1.0 + fraction * rng.choice([-1.0, 1.0]))


def perturbed(spec, fraction: float, seed: int = 1, name: str | None = None,
              thrust_lag: float | None = None) -> str:
    """TOML of a plant whose physical parameters are ``fraction`` off the spec's, a random sign
    each: mass, r_g, inertia, added mass, damping, and the restoring parameters W - B and
    r_g W - r_b B (the volume and r_b that give them); every thrust model's time_constant
    ``thrust_lag`` if given (for `uvac sim-vehicle`, whose thrusters lag as its folder's)."""
    rng = np.random.default_rng(seed)
    data = _document(spec)
    if thrust_lag is not None:
        for model in data["thrust_models"].values():
            model["time_constant"] = float(thrust_lag)
    data["vehicle"]["name"] = name or f"{spec.name}_plant"
    data["vehicle"]["description"] = (f"a plant {fraction:.0%} off {spec.name} (seed {seed}), "
                                      "written by codegen/identify/specs.py")
    for table, key in _SCALED:
        data[table][key] = _scaled(data[table][key], rng, fraction)
    W_minus_B = (spec.W - spec.B) * (1.0 + fraction * rng.choice([-1.0, 1.0]))
    moment = (spec.r_g * spec.W - spec.r_b * spec.B) * (1.0 + fraction * rng.choice([-1.0, 1.0], 3))
    _set_restoring(data, spec, W_minus_B, moment)
    return _checked(data, spec)


def _set_restoring(data, spec, W_minus_B: float, moment) -> None:
    """volume and r_b of the spec data's rigid body from W - B and r_g W - r_b B."""
    rb, rs = data["rigid_body"], data["restoring"]
    rho, g = float(rs["rho"]), float(rs["g"])
    W = float(rb["mass"]) * g
    B = W - W_minus_B
    rs["volume"] = B / (rho * g)
    rs["r_b"] = [float(v) for v in (np.asarray(rb["r_g"], float) * W - np.asarray(moment)) / B]


def _document(spec) -> dict:
    """The spec's TOML document as its file has it (spec.data is canonical: its integers are
    floats, which a [fly] table's counts refuse)."""
    from codegen.spec.files import tomllib      # the spec reader's own (tomli before 3.11)
    return copy.deepcopy(spec.data) if spec.source is None else tomllib.loads(spec.source)


def _checked(data, spec) -> str:
    """The TOML text of spec data, validated (a SpecError names what is wrong)."""
    text = dump_toml(data)
    parse_spec(data, spec.path, source=text)
    return text


def _fmt(x: float) -> str:
    return f"{x:.6g}"


def identified(spec, result, name: str | None = None) -> tuple[str, list[str]]:
    """(TOML text, the changed entries) of the spec with the excited parameters' estimates: the
    mapping of the module's docstring; one comment line per changed key above the TOML, with
    each entry's old and new value and standard error."""
    data = _document(spec)
    est = dict(zip(result.names, result.estimate))
    se = dict(zip(result.names, result.std_error))
    excited = {n for n, e in zip(result.names, result.excited) if e}
    notes = []
    data["vehicle"]["name"] = name or f"{spec.name}_identified"

    def note(key, label, old, new, names):
        changed = [f"{lab} {_fmt(o)} -> {_fmt(v)} (se {_fmt(se[n])})"
                   for lab, o, v, n in zip(label, old, new, names) if n in excited and o != v]
        if changed:
            notes.append(f"{key}: " + ", ".join(changed))

    # M = M_RB + M_A: the added mass takes the difference, full 6x6 when an excited coupling moved
    entry = [[f"M_{min(i, j) + 1}{max(i, j) + 1}" for j in range(6)] for i in range(6)]
    moved = np.array([[n in excited for n in row] for row in entry])
    M_A = np.where(moved, np.array([[est[n] for n in row] for row in entry]) - spec.M_RB, spec.M_A)
    couples = [f"M_{i + 1}{j + 1}" for i in range(6) for j in range(i + 1, 6)]
    full = (not spec.data["added_mass"]["M_A"] or isinstance(spec.data["added_mass"]["M_A"][0], list)
            or bool(np.any(np.triu(M_A != spec.M_A, 1))))
    data["added_mass"]["M_A"] = ([[float(v) for v in row] for row in M_A] if full
                                 else [float(M_A[i, i]) for i in range(6)])
    diag = [f"M_{i}{i}" for i in range(1, 7)]
    note("added_mass.M_A", [f"M_A({i},{i})" for i in range(1, 7)], np.diag(spec.M_A), np.diag(M_A), diag)
    if full:
        pairs = [(int(n[2]) - 1, int(n[3]) - 1) for n in couples]
        note("added_mass.M_A", [f"M_A({i + 1},{j + 1})" for i, j in pairs],
             [spec.M_A[i, j] for i, j in pairs], [M_A[i, j] for i, j in pairs], couples)
    # damping
    if spec.D_L_diagonal:
        names = [f"DL_{i}" for i in range(1, 7)]
        new = [est[n] if n in excited else spec.D_L[i, i] for i, n in enumerate(names)]
        note("damping.linear", [f"D_L({i},{i})" for i in range(1, 7)], np.diag(spec.D_L), new, names)
        data["damping"]["linear"] = [float(v) for v in new]
    else:
        D = spec.D_L.copy()
        for i in range(6):
            for j in range(6):
                if f"DL_{i + 1}{j + 1}" in excited:
                    D[i, j] = est[f"DL_{i + 1}{j + 1}"]
        names = [f"DL_{i + 1}{j + 1}" for i in range(6) for j in range(6)]
        note("damping.linear", [f"D_L({i + 1},{j + 1})" for i in range(6) for j in range(6)],
             spec.D_L.ravel(), D.ravel(), names)
        data["damping"]["linear"] = [[float(v) for v in row] for row in D]
    names = [f"DQ_{i}" for i in range(1, 7)]
    new = [est[n] if n in excited else spec.d_Q[i] for i, n in enumerate(names)]
    note("damping.quadratic", [f"d_Q({i})" for i in range(1, 7)], spec.d_Q, new, names)
    data["damping"]["quadratic"] = [float(v) for v in new]
    # restoring: W - B and r_g W - r_b B through volume and r_b
    W_minus_B = est["W_minus_B"] if "W_minus_B" in excited else spec.W - spec.B
    prior_moment = spec.r_g * spec.W - spec.r_b * spec.B
    names = [f"{a}gW_minus_{a}bB" for a in "xyz"]
    moment = np.array([est[n] if n in excited else prior_moment[k] for k, n in enumerate(names)])
    _set_restoring(data, spec, W_minus_B, moment)
    note("restoring (volume, r_b)", ["W - B"] + [f"{a}_g W - {a}_b B" for a in "xyz"],
         [spec.W - spec.B, *prior_moment], [W_minus_B, *moment], ["W_minus_B", *names])
    text = _checked(data, spec)
    return text, notes
