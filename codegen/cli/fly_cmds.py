"""`uvac sim-vehicle | fly`: the simulated ArduSub vehicle and the companion-side bridge
(docs/fly.md)."""

from __future__ import annotations

import argparse
import json
from pathlib import Path

from codegen import spec as specmod
from codegen.cli.common import (DEGRADED_HELP, _checked, add_gen, degraded_option, floats,
                                generated, output_file, require, say, thruster_mask)
from codegen.errors import UsageError


def folder_of(args) -> Path:
    """A generated folder given as such (with its manifest.json), or the vehicle's
    (generated first when missing or stale)."""
    path = Path(args.vehicle)
    if path.is_dir():
        if not (path / "manifest.json").is_file():
            raise UsageError(f"{path}: not a generated folder (no manifest.json); give a "
                             "vehicle name, a spec .toml or a folder `uvac generate` wrote")
        return path
    return generated(args, specmod.load_spec(args.vehicle))


def _out_file(suffix: str | None = None):
    """An argparse type: an output file in an existing folder (checked as it is parsed)."""
    return _checked(lambda p: output_file(p, suffix))


def _faults(args):
    from codegen.fly.sim_vehicle import LinkFaults

    require(0 <= args.port <= 65535, "--port", "must be a UDP port 0..65535", args.port)

    for option in ("latency", "drop", "reorder"):
        value = getattr(args, option)
        require(value >= 0 and (option == "latency" or value <= 1), f"--{option}",
                "must be >= 0" + ("" if option == "latency" else " and <= 1"), value)
    dropout = floats(args.dropout, 2, "--dropout") if args.dropout else None
    return LinkFaults(noise=tuple(floats(args.noise, 4, "--noise")), latency=args.latency,
                      drop=args.drop, reorder=args.reorder,
                      dropout=None if dropout is None else tuple(dropout), nan_at=args.nan_at,
                      repeat_at=args.repeat_at, swap_at=args.swap_at, disarm_at=args.disarm_at,
                      seed=args.seed)


def _check_realtime(args) -> None:
    require(args.realtime is None or 0 <= args.realtime <= 99, "--realtime",
            "must be a priority 1..99 (0: off)", args.realtime)


def _priority(args) -> int:
    from codegen.fly.link import REALTIME_PRIORITY
    return REALTIME_PRIORITY if args.realtime is None else args.realtime


def _add_realtime(p, who: str) -> None:
    p.add_argument("--realtime", type=int, metavar="PRIORITY",
                   help=f"run {who} under SCHED_FIFO at this priority (1-99; 0: normal scheduling;"
                   " default 10, and normal scheduling with a note where the system refuses it:"
                   " it needs root or CAP_SYS_NICE)")


def cmd_sim_vehicle(args) -> int:
    from codegen.fly.link import realtime
    from codegen.fly.sim_vehicle import SimVehicle

    require(args.duration is None or args.duration > 0, "--duration", "must be > 0",
            args.duration)
    require(args.voltage > 0, "--voltage", "must be > 0 V", args.voltage)
    _check_realtime(args)
    faults = _faults(args)
    current = floats(args.current, 3, "--current")
    eta0 = floats(args.start, 6, "--start")
    gen_dir = folder_of(args)
    vehicle = SimVehicle(gen_dir, f"udpin:{args.host}:{args.port}", faults, current=current,
                         eta0=eta0, log_path=args.log, voltage=args.voltage)

    def started(v):
        say(f"uvac sim-vehicle: {v.spec.name} listening on udp {args.host}:{v.port} "
            f"(system 1, ArduSub rules; docs/fly.md)")
        if args.port_file:
            Path(args.port_file).write_text(json.dumps({"port": v.port}))

    refused = realtime(_priority(args))
    if refused:
        say(("WARNING: " if args.realtime is not None else "note: ") + refused)
    vehicle.run(args.duration, on_start=started)
    return 0


def cmd_fly(args) -> int:
    from codegen.fly.bridge import Bridge, FlyOptions
    from codegen.sim.scenarios import SIM_SCENARIOS

    if args.scenario not in SIM_SCENARIOS:
        raise UsageError(f"--scenario: {args.scenario!r} is not one of {', '.join(SIM_SCENARIOS)}")
    require(args.duration > 0, "--duration", "must be > 0", args.duration)
    require(args.param_error >= 0, "--param-error", "must be >= 0", args.param_error)
    _check_realtime(args)
    degraded = degraded_option(args.degraded) if args.degraded else None
    if args.waypoints is not None:
        from codegen.fly.waypoints import load_waypoints
        load_waypoints(args.waypoints)          # its errors before any work
    gen_dir = folder_of(args)
    failed = 0
    if args.failed:
        from codegen.control.authority import lost_dofs
        spec = specmod.load_spec(gen_dir / "spec.toml")
        failed = thruster_mask(args.failed, [t.name for t in spec.thrusters], "--failed")
        lost = lost_dofs(spec, failed)
        if lost and not args.allow_lost_dofs:
            raise UsageError(f"--failed: {args.failed} lose {', '.join(lost)}, which the loop "
                             "cannot fly (it fights the vehicle there: docs/simulation.md, A "
                             "failed thruster); bring the vehicle up by hand, or add "
                             "--allow-lost-dofs to fly it anyway")
    bridge = Bridge(gen_dir, FlyOptions(
        connection=args.connection, duration=args.duration, scenario=args.scenario,
        adaptive=args.adaptive, param_error=args.param_error, seed=args.seed, arm=args.arm,
        csv=args.csv, tlog=args.tlog, setpoints=args.setpoints, realtime=_priority(args),
        realtime_asked=args.realtime is not None, waypoints=args.waypoints,
        failed=failed, degraded=degraded))
    say(f"uvac fly: {bridge.spec.name} ({gen_dir}) on {args.connection}: ESC hold "
        f"{bridge.fly.esc_arming_hold:g} s, then {args.duration:g} s of {bridge.scenario.name}")
    for note in bridge.notes:
        say(note)
    told = len(bridge.notes)
    summary = bridge.run()
    for note in summary["notes"][told:]:
        say(note)
    for w in summary["warnings"]:
        say(f"WARNING: {w}")
    restored = ", ".join(f"{k} = {v:g}" for k, v in summary["restored"].items())
    reasons = ", ".join(f"{k} {v}" for k, v in sorted(summary["reasons"].items())) or "none"
    print(f"stopped by: {summary['stopped_by']}")
    print(f"ticks: {summary['ticks']}, supervisor trips: {summary['trips']} (ticks per reason: "
          f"{reasons})")
    print(f"RMS ||e||: {summary['rms']:.4g}; tick lateness p99: {summary['late_p99_ms']:.3f} ms")
    print(f"restored and read back: {restored or 'nothing (never connected)'}")
    if args.summary:
        Path(args.summary).write_text(json.dumps(summary, indent=1, sort_keys=True))
    return 1 if summary["warnings"] else 0


def register(sub) -> None:
    f = sub.add_parser("fly", help="the companion-side bridge: the compiled loop against an "
                       "ArduSub vehicle through MAVLink (docs/fly.md)")
    f.set_defaults(run=cmd_fly)
    f.add_argument("vehicle", metavar="FOLDER_OR_VEHICLE",
                   help="a generated folder, a shipped vehicle name or a spec .toml")
    add_gen(f)
    f.add_argument("--connection", default="udpout:127.0.0.1:14550",
                   help="pymavlink connection string of the vehicle (default udpout:127.0.0.1:14550;"
                   " BlueOS: udpout:192.168.2.2:PORT of a MAVLink endpoint, serial: /dev/ttyACM0)")
    f.add_argument("--duration", type=float, default=120.0,
                   help="s of mission after the ESC arming hold (default 120)")
    f.add_argument("--scenario", default="mission", help="set-point program (uvac simulate's)")
    f.add_argument("--waypoints", type=Path, metavar="CSV",
                   help="set-points from a waypoint file (columns t,x,y,z,yaw[,roll,pitch]; "
                   "docs/fly.md) instead of --scenario")
    f.add_argument("--failed", metavar="THRUSTERS",
                   help="thrusters the operator reports failed, T3 or T3,T5 (names or indices "
                   "0..N-1): zero thrust for them, the rest allocated around them and the "
                   "mission slowed by the loop's set-point governor")
    f.add_argument("--degraded", metavar="SPEED,TURN", help=DEGRADED_HELP)
    f.add_argument("--allow-lost-dofs", action="store_true",
                   help="fly a --failed mask that loses a DOF (refused without: the loop "
                   "cannot hold it)")
    f.add_argument("--adaptive", action=argparse.BooleanOptionalAction, default=True)
    f.add_argument("--param-error", type=float, default=0.0,
                   help="start the estimates this fraction off (as uvac simulate; default 0)")
    f.add_argument("--seed", type=int, default=0, help="sign pattern of --param-error")
    f.add_argument("--arm", action="store_true", help="arm the vehicle at the start")
    f.add_argument("--csv", type=_out_file(".csv"), metavar="FILE", help="one row per tick")
    f.add_argument("--tlog", type=_out_file(".tlog"), metavar="FILE",
                   help="the MAVLink telemetry log")
    f.add_argument("--summary", type=_out_file(".json"), metavar="FILE",
                   help="the run's figures as JSON")
    _add_realtime(f, "the bridge")
    f.add_argument("--setpoints", metavar="CONNECTION",
                   help="a second endpoint to receive SET_POSITION_TARGET_LOCAL_NED on "
                   "(e.g. udpin:127.0.0.1:14660)")

    s = sub.add_parser("sim-vehicle", help="the SIL plant behind a MAVLink endpoint that keeps "
                       "ArduSub's rules (docs/fly.md)")
    s.set_defaults(run=cmd_sim_vehicle)
    s.add_argument("vehicle", metavar="VEHICLE",
                   help="shipped vehicle name, spec .toml, or a generated folder")
    add_gen(s)
    s.add_argument("--host", default="127.0.0.1", help="address to listen on (default 127.0.0.1)")
    s.add_argument("--port", type=int, default=14550,
                   help="UDP port to listen on (default 14550; 0: a free one, see --port-file)")
    s.add_argument("--port-file", type=_out_file(), metavar="FILE",
                   help='write {"port": N} here once listening')
    s.add_argument("--duration", type=float, help="stop after this many seconds (default: never)")
    s.add_argument("--log", type=_out_file(".csv"), metavar="CSV",
                   help="one row per tick: armed, mode, servo pulses, ESC commands, pose")
    s.add_argument("--start", metavar="X,Y,Z,PHI,THETA,PSI", default="0,0,1,0,0,0",
                   help="the initial pose, NED [m, rad] (default 1 m deep, level, north)")
    s.add_argument("--current", default="0,0,0", metavar="VN,VE,VD",
                   help="ocean current in NED [m/s] (default none)")
    s.add_argument("--voltage", type=float, default=16.0, help="battery voltage [V] (BATTERY_STATUS; the maker's "
                   "tables of a pwm_table give their thrust at it; default 16)")
    s.add_argument("--noise", default="0,0,0,0", metavar="POS,ATT,VEL,RATE",
                   help="std of the state messages' noise [m, rad, m/s, rad/s]")
    s.add_argument("--latency", type=float, default=0.0, help="s added to every state message")
    s.add_argument("--drop", type=float, default=0.0, help="probability a state message is lost")
    s.add_argument("--reorder", type=float, default=0.0,
                   help="probability a state message is sent after the next one")
    s.add_argument("--dropout", metavar="START,DURATION", help="no state messages over this span [s]")
    s.add_argument("--nan-at", type=float, metavar="T", help="one ATTITUDE_QUATERNION with NaN at T [s]")
    s.add_argument("--repeat-at", type=float, metavar="T",
                   help="one ATTITUDE_QUATERNION sent twice (same time_boot_ms) at T [s]")
    s.add_argument("--swap-at", type=float, metavar="T",
                   help="one ATTITUDE_QUATERNION sent after the next one (out of order) at T [s]")
    s.add_argument("--disarm-at", type=float, metavar="T", help="the vehicle disarms at T [s]")
    s.add_argument("--seed", type=int, default=0, help="seed of the noise, drops and reordering")
    _add_realtime(s, "the simulated vehicle (it stands for the autopilot's own processor)")
