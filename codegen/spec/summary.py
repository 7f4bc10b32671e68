"""The one-screen summary of a validated spec (``uvac check``)."""

from __future__ import annotations

import math
import textwrap

import numpy as np

from codegen.facts import DOF_NAMES
from codegen.spec.schema import _RANK_RTOL
from codegen.spec.types import VehicleSpec


def summary(spec: VehicleSpec) -> str:
    """A one-screen human summary of a validated spec (for ``uvac check``)."""
    def v3(v):
        return "[" + ", ".join(f"{x:+.4f}" for x in v) + "]"

    def v6(v):
        return "[" + ", ".join(f"{x:.4g}" for x in v) + "]"

    W, B = spec.W, spec.B
    trim = "sinks" if W > B else "floats" if W < B else "neutral"
    form = {True: "diagonal", False: "full"}
    sources = [line for s in spec.sources for line in textwrap.wrap(s, 88)]
    lines = [f"vehicle    {spec.name}: {spec.description}",
             f"file       {spec.path if spec.path else '(in memory)'}",
             *[f"{'sources' if i == 0 else '':<10} {s}" for i, s in enumerate(sources)],
             "units      SI (m, kg, s, rad, N); body x forward, y starboard, z down (SNAME); "
             "earth NED",
             f"mass       {spec.mass:.4g} kg   W = {W:.2f} N   B = {B:.2f} N   "
             f"W - B = {W - B:+.2f} N ({trim})",
             f"r_g        {v3(spec.r_g)} m   r_b {v3(spec.r_b)} m",
             f"I_CG diag  {v6(np.diag(spec.inertia_cg))} kg m^2"
             + ("" if spec.inertia_about == "CG" else " (given about CO)"),
             f"M diag     {v6(np.diag(spec.M))}  (M_RB + M_A about CO; M_A "
             f"{form[spec.M_A_diagonal]})",
             f"D_L diag   {v6(np.diag(spec.D_L))}  ({form[spec.D_L_diagonal]})",
             f"d_Q        {v6(spec.d_Q)}",
             f"thrusters  {len(spec.thrusters)}"]
    w = max([6] + [len(t.name) for t in spec.thrusters])   # the longest name sets the column
    lines.append(f"  {'name':<{w}} {'position [m]':<28} {'direction':<28} {'min [N]':>8} "
                 f"{'max [N]':>8}  model")
    for t in spec.thrusters:
        lines.append(f"  {t.name:<{w}} {v3(t.position):<28} {v3(t.direction):<28} "
                     f"{t.thrust_min:8.2f} {t.thrust_max:8.2f}  {t.model.name} ({t.model.kind})")
    s = np.linalg.svd(spec.B_alloc[list(spec.controlled_dofs)], compute_uv=False)
    rank = int(np.sum(s > _RANK_RTOL * s[0]))
    cond = s[0] / s[-1] if s[-1] > 0 else math.inf
    lines += [f"allocation controlled {', '.join(DOF_NAMES[i] for i in spec.controlled_dofs)}; "
              f"rank {rank} of {len(spec.controlled_dofs)}; condition number {cond:.3g}",
              f"spec hash  {spec.spec_hash()}"]
    return "\n".join(lines)
