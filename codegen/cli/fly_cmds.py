"""`uvac sim-vehicle | fly`: the simulated ArduSub vehicle and the companion-side bridge
(docs/fly.md)."""

from __future__ import annotations

import json
from pathlib import Path

from codegen import spec as specmod
from codegen.cli.common import add_gen, floats, generated, require, say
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


def _faults(args):
    from codegen.fly.sim_vehicle import LinkFaults

    for option in ("latency", "drop", "reorder"):
        value = getattr(args, option)
        require(value >= 0 and (option == "latency" or value <= 1), f"--{option}",
                "must be >= 0" + ("" if option == "latency" else " and <= 1"), value)
    dropout = floats(args.dropout, 2, "--dropout") if args.dropout else None
    return LinkFaults(noise=tuple(floats(args.noise, 4, "--noise")), latency=args.latency,
                      drop=args.drop, reorder=args.reorder,
                      dropout=None if dropout is None else tuple(dropout), nan_at=args.nan_at,
                      repeat_at=args.repeat_at, disarm_at=args.disarm_at, seed=args.seed)


def cmd_sim_vehicle(args) -> int:
    from codegen.fly.sim_vehicle import SimVehicle

    gen_dir = folder_of(args)
    require(args.duration is None or args.duration > 0, "--duration", "must be > 0",
            args.duration)
    vehicle = SimVehicle(gen_dir, f"udpin:{args.host}:{args.port}", _faults(args),
                         current=floats(args.current, 3, "--current"),
                         eta0=floats(args.start, 6, "--start") if args.start else None,
                         log_path=args.log, voltage=args.voltage)

    def started(v):
        say(f"uvac sim-vehicle: {v.spec.name} listening on udp {args.host}:{v.port} "
            f"(system 1, ArduSub rules; docs/fly.md)")
        if args.port_file:
            Path(args.port_file).write_text(json.dumps({"port": v.port}))

    vehicle.run(args.duration, on_start=started)
    return 0


def register(sub) -> None:
    s = sub.add_parser("sim-vehicle", help="the SIL plant behind a MAVLink endpoint that keeps "
                       "ArduSub's rules (docs/fly.md)")
    s.set_defaults(run=cmd_sim_vehicle)
    s.add_argument("vehicle", metavar="VEHICLE",
                   help="shipped vehicle name, spec .toml, or a generated folder")
    add_gen(s)
    s.add_argument("--host", default="127.0.0.1", help="address to listen on (default 127.0.0.1)")
    s.add_argument("--port", type=int, default=14550,
                   help="UDP port to listen on (default 14550; 0: a free one, see --port-file)")
    s.add_argument("--port-file", metavar="FILE", help='write {"port": N} here once listening')
    s.add_argument("--duration", type=float, help="stop after this many seconds (default: never)")
    s.add_argument("--log", type=Path, metavar="CSV",
                   help="one row per tick: armed, mode, servo pulses, ESC commands, pose")
    s.add_argument("--start", metavar="X,Y,Z,PHI,THETA,PSI", default="0,0,1,0,0,0",
                   help="the initial pose, NED [m, rad] (default 1 m deep, level, north)")
    s.add_argument("--current", default="0,0,0", metavar="VN,VE,VD",
                   help="ocean current in NED [m/s] (default none)")
    s.add_argument("--voltage", type=float, default=16.0, help="battery voltage [V] (BATTERY_STATUS)")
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
    s.add_argument("--disarm-at", type=float, metavar="T", help="the vehicle disarms at T [s]")
    s.add_argument("--seed", type=int, default=0, help="seed of the noise, drops and reordering")
