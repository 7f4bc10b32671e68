"""`uvac check | generate | build | eval | golden`: the spec and the generated code."""

from __future__ import annotations

import json
import math
import sys
from pathlib import Path

import numpy as np

from codegen import spec as specmod
from codegen.bindings.clib import Library, PendingBuild, read_manifest
from codegen.cli.common import (EXIT_FAIL, add_gen, add_out, add_strict, command, finish,
                                generated, output_dir, say, warn)
from codegen.errors import CLibError, UsageError
from codegen.facts import DOF_NAMES, LOOP_CONFIG_DEFAULTS
from codegen.verify.generation import golden_differences


# what `uvac eval` can call, known before anything is generated (tests/test_cli_errors.py
# compares them with a manifest)
MODEL_FUNCTIONS = ("kinematics", "mass_matrix", "coriolis", "damping", "restoring",
                   "inverse_dynamics", "forward_dynamics", "plant_dynamics")
CONTROL_FUNCTIONS = ("control_law", "regressor", "adaptation", "lyapunov", "reference_model",
                     "control_step", "diagnostics", "reference_accel", "plant_rk4")


def _scenario_programs(spec) -> dict:
    """{scenario: (N, 6) set points at the control period} of the shipped scenarios."""
    from codegen.sim.scenarios import DURATIONS, SCENARIOS

    T = spec.control.period
    return {name: np.array([sc.setpoint(k * T) for k in range(int(round(DURATIONS[name] / T)) + 1)])
            for name, sc in SCENARIOS.items()}


def _tilt(t) -> str:
    if t is None:
        return "not controlled"
    return "any" if t >= math.pi / 2 - 1e-12 else f"{math.degrees(t):.1f} deg"


def _authority_table(a) -> list[str]:
    """Lines for `uvac check`: the authority per DOF and the demand of each case."""
    from codegen.control.authority import ACCEL_UNITS, SPEED_UNITS, UNITS

    lines = ["authority  largest pure force/moment through the allocation (+ / -), top speed "
             "from damping"]
    for i, dof in enumerate(DOF_NAMES):
        if a.positive[i] is None:
            lines.append(f"  {dof:<6} not controlled")
            continue
        lines.append(f"  {dof:<6} +{a.positive[i]:<8.3g} -{a.negative[i]:<8.3g} {UNITS[i]:<4} "
                     f"top speed +{a.top_positive[i]:.3g} / -{a.top_negative[i]:.3g} "
                     f"{SPEED_UNITS[i]}")
    hover = ("heave not controlled" if a.hover_share is None else
             f"|W - B| is {a.hover_share:.0%} of the vertical authority it needs")
    lines.append(f"  hover: {hover}; at rest the busiest thruster takes {a.static_load:.0%} of its limit; "
                 f"max static tilt roll {_tilt(a.max_tilt[0])}, pitch {_tilt(a.max_tilt[1])}")
    if a.failures:
        controlled = [i for i in range(6) if a.positive[i] is not None]
        lines.append("failure    one thruster failed (measurement.failed): the controlled DOFs lost "
                     "and the pure wrench left per DOF (+ / -, the healthy thrusters' minimum-norm "
                     "allocation)")
        lines.append(f"  {'':<10} {'lost':<18} " + " ".join(f"{DOF_NAMES[i]:>15}" for i in controlled))
        for fl in a.failures:
            cells = " ".join(f"{'lost':>15}" if fl.positive[i] is None else
                             f"{f'+{fl.positive[i]:.3g}/-{fl.negative[i]:.3g}':>15}"
                             for i in controlled)
            lines.append(f"  {fl.thruster:<10} {', '.join(fl.lost) or 'none':<18} {cells}")
        held = [f"{b[0]:.3g} {unit} ({b[1]}, {b[2]} failed)"
                for b, unit in zip(a.governor, ("m/s", "rad/s")) if b is not None]
        lines.append(f"  governor  the set-point moves at <= {LOOP_CONFIG_DEFAULTS['degraded_speed']:g} "
                     f"m/s and turns at <= {LOOP_CONFIG_DEFAULTS['degraded_turn_rate']:g} rad/s "
                     "while one is failed (config.degraded_speed, degraded_turn_rate); half the "
                     f"weakest authority left holds {' and '.join(held) or 'nothing'} against the damping")
    if not a.demands:
        return lines
    names = list(a.demands)
    lines.append("demand     of the reference model: peak force / authority per case (above 1: "
                 "the thrusters cannot follow), and the unit step's peak speed and acceleration")
    lines.append(f"  {'':<6} " + " ".join(f"{n:>10}" for n in names)
                 + f"  {'speed':>14}  {'accel':>16}")
    for i, dof in enumerate(DOF_NAMES):
        step = a.demands["unit step"][i]
        ratios = " ".join(f"{'-' if a.positive[i] is None else f'{a.demands[n][i].ratio:.2f}':>10}"
                          for n in names)
        lines.append(f"  {dof:<6} {ratios}  {step.peak_speed:>8.3g} {SPEED_UNITS[i]:<5}  "
                     f"{step.peak_accel:>8.3g} {ACCEL_UNITS[i]}")
    return lines


def cmd_check(args) -> int:
    from codegen.control import authority as au
    from codegen.model.parameters import theta_layout

    spec = specmod.load_spec(args.spec)
    print(specmod.summary(spec))
    print(f"theta      {theta_layout(spec).size} parameters (see `uvac generate` manifest for the layout)")
    if spec.control is not None:
        from codegen.control.law import ControlModel
        cm = ControlModel(spec)  # checks what needs the base set (bounds around the nominal)
        c, g = spec.control, cm.gains
        print(f"control    t11 {g.t11:.4g}, T12 {np.round(g.T12, 4).tolist()}, residual of (13) "
              f"{g.residual:.1e}; base set {cm.base.rank} parameters, adapted groups "
              f"{', '.join(c.adapt) or 'none'}; projection {'on' if c.projection else 'off'}")
    a = au.authority(spec, _scenario_programs(spec) if spec.control is not None else None)
    print("\n".join(_authority_table(a)))
    if spec.control is None:
        print("no [control] table: generate, build, verify and eval work for the model functions; "
              "simulate, mission, margins, campaign, longrun, report and the embedded loop need "
              "the controller (add [control], docs/controller.md)")
    if a.errors:
        for e in a.errors:
            print(f"error: {e}", file=sys.stderr)
        print(f"spec refused: {len(a.errors)} error(s)", file=sys.stderr)
        return 2
    warnings = warn(a.warnings)
    print("spec OK" + (f" ({warnings} warning(s): the spec is valid, the thrusters may not "
                       "follow its reference)" if warnings else ""))
    return finish(warnings, args.strict)


def cmd_generate(args) -> int:
    from codegen.export.casadi_backend import PRECISIONS
    from codegen.verify.generation import generate

    spec = specmod.load_spec(args.vehicle)
    gen_dir = args.out or Path("generated") / spec.name
    precisions = (args.precision,) if args.precision else PRECISIONS
    files, changed = generate(spec, gen_dir, precisions)  # rendered (vectors too) before written
    print(f"{gen_dir}: {len(files)} files ({len(changed)} changed), precision {', '.join(precisions)}")
    return 0


def cmd_build(args) -> int:
    gen_dir = generated(args, specmod.load_spec(args.vehicle))
    precisions = read_manifest(gen_dir)["precisions"]
    for precision in precisions:
        say(f"compiling {gen_dir}/{precision}/*.c (make -C {gen_dir} PRECISION={precision}) ...")
    for lib in PendingBuild(gen_dir, precisions).result():
        print(f"built {lib}")
    return 0


def _eval_inputs(text: str) -> dict:
    try:
        inputs = json.loads(text)
    except json.JSONDecodeError as exc:
        raise UsageError(f"--input: not valid JSON ({exc})") from None
    if not isinstance(inputs, dict):
        raise UsageError("--input: must be a JSON object mapping input names to numbers or lists")
    arrays = {}
    for name, value in inputs.items():
        try:
            arrays[name] = np.asarray(value, dtype=np.float64)
        except (TypeError, ValueError):
            raise UsageError(f"--input: {name!r} must be a number or a nested list of numbers") from None
        if not np.all(np.isfinite(arrays[name])):
            raise UsageError(f"--input: {name!r} holds NaN or Inf")
    return arrays


def cmd_eval(args) -> int:
    spec = specmod.load_spec(args.vehicle)
    arrays = _eval_inputs(args.input)          # bad input is reported before anything is built
    known = MODEL_FUNCTIONS + (CONTROL_FUNCTIONS if spec.control is not None else ())
    if args.function not in known:
        why = " (it needs a [control] table)" if args.function in CONTROL_FUNCTIONS else ""
        raise UsageError(f"FUNCTION: {args.function!r} is not generated for {spec.name}{why}; "
                         f"choose from {', '.join(known)}")
    lib = Library(generated(args, spec), args.precision)
    try:
        out = lib.call(args.function, **arrays)
    except CLibError as exc:
        raise UsageError(str(exc)) from None
    # + 0.0 turns a -0.0 (a sign of a zero product, no information) into 0.0
    print(json.dumps({k: (v + 0.0).tolist() for k, v in out.items()}, indent=2))
    return 0


def cmd_golden(args) -> int:
    from codegen.verify.diff import golden_verdict
    from codegen.verify.generation import generate

    root = Path(args.root)
    stale = 0
    for name in args.vehicles or specmod.shipped_vehicles():
        spec = specmod.load_spec(name)
        gen_dir = root / spec.name
        if args.update:
            try:
                output_dir(gen_dir)   # checked before rendering
            except UsageError as exc:
                raise UsageError(f"--root: {exc}") from None
            changed = generate(spec, gen_dir)[1]
            print(f"{gen_dir}: {len(changed)} file(s) updated")
            continue
        differences = golden_differences(spec, gen_dir)
        for _, diff in differences:
            sys.stdout.writelines(diff[:60])
        stale += len(differences)
        print(f"{gen_dir}: {'up to date' if not differences else 'STALE'}")
        if differences:   # the bytes differ: does it matter? (uvac diff's verdict)
            print(f"{gen_dir}: uvac diff verdict: {golden_verdict(spec, gen_dir)}")
    if stale:
        say("generated files differ from a regeneration: run `make golden` and commit")
        return EXIT_FAIL
    return 0


def register(sub) -> None:
    s = sub.add_parser("check", help="validate a vehicle spec, print a summary and its thrust "
                       "authority (warnings where the reference asks more than the thrusters give)")
    s.add_argument("spec", metavar="SPEC_OR_NAME", help="shipped vehicle name or path to a spec .toml")
    add_strict(s)
    s.set_defaults(run=cmd_check)

    s = command(sub, "generate", cmd_generate,
                help="generate C code, header, manifest and build files")
    add_out(s, "generated/<vehicle>")
    s.add_argument("--precision", choices=("double", "float"), help="only this precision (default both)")

    s = command(sub, "build", cmd_build,
                help="compile the generated code for the host (both precisions)")
    add_gen(s)

    s = command(sub, "eval", cmd_eval, required=True,
                help="evaluate one generated function in the compiled C, print JSON",
                description="Evaluate one generated function in the compiled C. Example: "
                "uvac eval bluerov2_heavy restoring --input '{\"eta\": [0,0,0,0.1,0,0]}'")
    s.add_argument("function", metavar="FUNCTION", help=f"{', '.join(MODEL_FUNCTIONS)}; with a "
                   f"[control] table also {', '.join(CONTROL_FUNCTIONS)}")
    s.add_argument("--precision", choices=("double", "float"), default="double",
                   help="the build to call (default double)")
    s.add_argument("--input", required=True, metavar="JSON", help="JSON object: eta, nu, nu_dot, tau, "
                   "nu_c, theta (controller: x_r, xr_dot, xr_ddot, x_d, theta_hat, theta_b) as numbers "
                   "or row-major (nested) lists; omitted inputs take defaults")
    add_gen(s)

    s = sub.add_parser("golden", help="compare generated/ with a fresh regeneration (or --update it)")
    s.add_argument("vehicles", nargs="*", metavar="VEHICLE", help="default: every shipped vehicle")
    s.add_argument("--root", default="generated", help="folder holding generated/<vehicle> (default generated)")
    s.add_argument("--update", action="store_true", help="rewrite the files instead of comparing")
    s.set_defaults(run=cmd_golden)
