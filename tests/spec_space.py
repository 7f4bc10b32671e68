"""The space of vehicles the spec schema accepts, as a hypothesis strategy (``vehicle_specs``), and
the whole pipeline a drawn spec must survive (``through_the_pipeline``).

A drawn vehicle: 3 to 12 thrusters (horizontal ones around the hull at any heading, vertical
ones at any position, some tilted), every thrust-model kind (quadratic; polynomials of any
allowed powers, even ones, a pure cubic with zero slope at n = 0, a linear one), asymmetric
thrust limits, a command range, the thrusters' dynamics; CG and CB offsets, a full inertia
tensor, full added-mass and damping matrices; the controlled DOFs the layout can reach (or
fewer); both attitudes, each adapt group, projection on and off, other periods and weights.
The draw is a spec file's dict: it goes through ``parse_spec`` like a user's file.
"""

from __future__ import annotations

import math
import shutil
import subprocess
import time
import traceback
from concurrent.futures import ProcessPoolExecutor
from pathlib import Path

import numpy as np
from hypothesis import HealthCheck, Phase, assume, given, settings
from hypothesis import strategies as st

DOFS = ("surge", "sway", "heave", "roll", "pitch", "yaw")
POWERS = ((1,), (3,), (3, 1), (2, 1), (3, 2, 1), (5, 3, 1), (5, 3, 2, 1), (9, 7, 5, 3, 1), (4, 3, 1))
UNITS = {"length": "m", "mass": "kg", "time": "s", "angle": "rad", "force": "N",
         "body_frame": "x forward, y starboard, z down (SNAME)", "earth_frame": "NED"}


def _r(x, digits: int) -> float:
    """x rounded, as a plain float (as a spec file would write it)."""
    return round(float(x), digits)


def _f(draw, lo: float, hi: float) -> float:
    return draw(st.floats(lo, hi, allow_nan=False, allow_infinity=False))


def _curve(draw, name: str) -> dict:
    """A thrust model: quadratic, or a polynomial increasing on its command range (where the
    drawn coefficients make it fall at the ends, the range stops short of that)."""
    if draw(st.booleans()) and draw(st.booleans()):
        model = {"kind": "quadratic", "K": _f(draw, 10.0, 80.0)}
        lo, hi = -1.0, 1.0
    else:
        powers = draw(st.sampled_from(POWERS))
        top = _f(draw, 10.0, 80.0)
        coeffs = []
        for p in powers:   # odd powers push, even ones skew (a reverse weaker than forward)
            c = _f(draw, 0.05, 1.0) * top if p % 2 else _f(draw, -0.25, 0.25) * top
            coeffs.append(_r(c, 4))
        if draw(st.booleans()) and len(powers) > 2:   # a published fit that turns over
            coeffs[0] = -abs(coeffs[0]) * _f(draw, 0.1, 0.6)
        n = np.linspace(-1.0, 1.0, 4001)
        dF = sum(c * p * n ** (p - 1) for p, c in zip(powers, coeffs) if p)
        bad = np.flatnonzero(dF < -1e-12 * np.abs(dF).max())      # where F falls
        below, above = bad[bad < 2000], bad[bad > 2000]
        lo = n[below[-1] + 1] * 0.99 if below.size else -1.0
        hi = n[above[0] - 1] * 0.99 if above.size else 1.0
        lo, hi = math.ceil(lo * 1000) / 1000, math.floor(hi * 1000) / 1000
        model = {"kind": "polynomial", "powers": list(powers), "coefficients": coeffs}
    if (lo, hi) != (-1.0, 1.0) or draw(st.booleans()):
        lo = max(lo, -_f(draw, 0.6, 1.0)) if draw(st.booleans()) else lo
        model["n_range"] = [_r(lo, 3), _r(hi, 3)]
    if draw(st.booleans()):
        model["time_constant"] = _r(_f(draw, 0.0, 0.15), 3)
    if draw(st.booleans()):
        model["rate_limit"] = _r(_f(draw, 50.0, 500.0), 1)
    if draw(st.booleans()):
        model["deadband"] = _r(_f(draw, 0.0, 0.04), 3)
    return model


def _thrust(model: dict, n: float) -> float:
    if model["kind"] == "quadratic":
        return model["K"] * abs(n) * n
    return sum(c * n ** p for p, c in zip(model["powers"], model["coefficients"]))


def _unit(v) -> list[float]:
    v = np.asarray(v, dtype=float)
    return [float(x) for x in v / np.linalg.norm(v)]


def _thrusters(draw, models: dict, length: float) -> list[dict]:
    """h horizontal thrusters around the hull and v vertical ones, 3 <= h + v <= 12."""
    total = draw(st.integers(3, 12))
    h = draw(st.integers(min(2, total - 1), total - 1))
    out = []
    for i in range(total):
        model = draw(st.sampled_from(sorted(models)))
        a = 2 * math.pi * i / max(h, 1) + _f(draw, -0.3, 0.3)
        if i < h:
            pos = [0.5 * length * math.cos(a), 0.3 * length * math.sin(a), _f(draw, -0.05, 0.1)]
            heading = a + draw(st.sampled_from([0.0, math.pi / 4, -math.pi / 4, math.pi / 2]))
            direction = [math.cos(heading), math.sin(heading), _f(draw, -0.2, 0.2)]
        else:
            b = 2 * math.pi * (i - h) / max(total - h, 1) + _f(draw, -0.3, 0.3)
            pos = [0.4 * length * math.cos(b), 0.3 * length * math.sin(b), _f(draw, -0.05, 0.05)]
            direction = [_f(draw, -0.2, 0.2), _f(draw, -0.2, 0.2), -1.0]
        lo, hi = (_thrust(models[model], x) for x in models[model].get("n_range", [-1.0, 1.0]))
        entry = {"name": f"T{i + 1}", "position": [_r(x, 4) for x in pos],
                 "direction": _unit(direction), "model": model}
        if draw(st.booleans()):   # asymmetric limits inside the model's range
            entry["thrust_min"] = math.ceil(lo * _f(draw, 0.3, 1.0) * 1000) / 1000
            entry["thrust_max"] = math.floor(hi * _f(draw, 0.3, 1.0) * 1000) / 1000
        out.append(entry)
    return out


def _reachable(thrusters: list[dict]) -> list[str]:
    """The DOFs the layout can control, in SNAME order of preference (full row rank of B_S)."""
    B = np.array([np.r_[t["direction"], np.cross(t["position"], t["direction"])] for t in thrusters]).T
    chosen = []
    for i in (2, 5, 0, 1, 3, 4):   # heave and yaw first, then surge, sway, roll, pitch
        trial = chosen + [i]
        sv = np.linalg.svd(B[trial], compute_uv=False)
        if len(trial) <= B.shape[1] and sv[-1] > 1e-3 * sv[0]:   # rank len(trial)
            chosen = trial
    return [DOFS[i] for i in sorted(chosen)]


def _inertia(draw, mass: float, length: float) -> list:
    principal = [mass * (length * _f(draw, 0.15, 0.35)) ** 2 for _ in range(3)]
    big = int(np.argmax(principal))        # the triangle inequality, with room for couplings
    principal[big] = min(principal[big], 0.9 * (sum(principal) - principal[big]))
    if not draw(st.booleans()):
        return [_r(x, 5) for x in principal]
    I = np.diag(principal)
    for i, j in ((0, 1), (0, 2), (1, 2)):
        I[i, j] = I[j, i] = _f(draw, -0.05, 0.05) * min(principal[i], principal[j])
    return [[_r(x, 6) for x in row] for row in I]


def _matrix6(draw, diag, coupling: float, symmetric: bool = True):
    """6 numbers, or a 6 x 6 matrix with small couplings (diagonally dominant: PSD)."""
    if not draw(st.booleans()):
        return [_r(x, 5) for x in diag]
    M = np.diag(diag)
    for i in range(6):
        for j in range(i + 1, 6):
            M[i, j] = _f(draw, -coupling, coupling) * math.sqrt(diag[i] * diag[j]) / 10
            M[j, i] = M[i, j] if symmetric else M[i, j] * _f(draw, 0.5, 1.0)
    return [[_r(x, 6) for x in row] for row in M]


@st.composite
def vehicle_specs(draw, control: bool = True) -> dict:
    """A spec file's dict of a vehicle drawn from the space above."""
    mass = _r(_f(draw, 5.0, 150.0), 3)
    length = _f(draw, 0.4, 2.0)
    g, rho = 9.81, 1025.0
    net = _f(draw, -0.02, 0.02)                      # W - B as a share of W
    volume = mass * (1 - net) / rho
    r_g = [_r(_f(draw, -0.03, 0.03), 4), _r(_f(draw, -0.03, 0.03), 4), _r(_f(draw, -0.01, 0.03), 4)]
    r_b = [_r(r_g[0] + _f(draw, -0.01, 0.01), 4), _r(r_g[1] + _f(draw, -0.01, 0.01), 4),
           _r(r_g[2] - _f(draw, 0.005, 0.05), 4)]   # CB above CG: stable in roll and pitch
    models = {f"M{k}": _curve(draw, f"M{k}") for k in range(draw(st.integers(1, 2)))}
    thrusters = _thrusters(draw, models, length)
    reach = _reachable(thrusters)
    added = [mass * _f(draw, 0.1, 1.0) for _ in range(3)] + [mass * length ** 2 * _f(draw, 0.005, 0.05)
                                                            for _ in range(3)]
    linear = [mass * _f(draw, 0.1, 2.0) for _ in range(3)] + [mass * length ** 2 * _f(draw, 0.01, 0.2)
                                                              for _ in range(3)]
    quadratic = [mass * _f(draw, 0.5, 10.0) for _ in range(3)] + [mass * length ** 2 * _f(draw, 0.01, 0.5)
                                                                 for _ in range(3)]
    spec = {
        "vehicle": {"name": "fuzz_" + draw(st.text("abcdefghij", min_size=3, max_size=6)),
                    "sources": ["drawn by tests/spec_space.py"]},
        "units": dict(UNITS),
        "rigid_body": {"mass": mass, "r_g": r_g, "inertia": _inertia(draw, mass, length),
                       "inertia_about": "CG"},
        "added_mass": {"M_A": _matrix6(draw, added, 0.5)},
        "damping": {"linear": _matrix6(draw, [x + 1e-3 for x in linear], 0.3, symmetric=False),
                    "quadratic": [_r(x, 5) for x in quadratic]},
        "restoring": {"rho": rho, "g": g, "volume": _r(volume, 8), "r_b": r_b},
        "thrust_models": models,
        "thrusters": thrusters,
    }
    dofs = reach if draw(st.booleans()) else draw(st.lists(st.sampled_from(reach), min_size=1,
                                                          max_size=len(reach), unique=True))
    spec["allocation"] = {"controlled_dofs": dofs}
    if draw(st.booleans()):
        spec["allocation"]["weights"] = [_r(_f(draw, 0.5, 2.0), 3) for _ in thrusters]
    if control:
        spec["control"] = {
            "period": draw(st.sampled_from([0.01, 0.02, 0.05])),
            "R": _r(_f(draw, 0.05, 1.0), 4), "q1": 1.0,
            "q2": [_r(_f(draw, 0.5, 4.0), 3) for _ in range(6)],
            "omega": [_r(_f(draw, 0.2, 0.6), 3)] * 3 + [_r(_f(draw, 0.5, 1.5), 3)] * 3,
            "zeta": [_r(_f(draw, 0.8, 1.2), 3)] * 6,
            "adapt": draw(st.lists(st.sampled_from(["mass", "damping", "restoring", "bias"]),
                                   max_size=4, unique=True)),
            "projection": draw(st.booleans()),
            "attitude": draw(st.sampled_from(["euler", "quaternion"])),
            "bounds_percent": draw(st.sampled_from([20.0, 30.0, 50.0])),
        }
    return spec


def accepted(data: dict):
    """The spec of a drawn dict if `uvac check` accepts it (what check runs: the schema, the
    controller's gains and base set, the thrust authority), else None."""
    from codegen import spec as specmod
    from codegen.control.authority import authority
    from codegen.control.law import ControlModel

    try:
        spec = specmod.parse_spec(data)
        if spec.control is not None:
            ControlModel(spec)
        authority(spec).refuse()
    except specmod.SpecError:
        return None
    return spec


def through_the_pipeline(spec, folder, cflags: str = "-O0") -> dict:
    """What a new user runs with a spec `uvac check` accepts: generate (with the oracle's
    vectors), build double and float with the strict flags, `uvac verify` with a small sample,
    the folder's `make check`, and a short closed-loop run of the C loop. Returns what each step
    measured; raises (an AssertionError naming the step) on the first failure."""
    from codegen.bindings.clib import PendingBuild
    from codegen.sim.health import run_health
    from codegen.sim.scenarios import SIM_SCENARIOS
    from codegen.sim.simulator import SimConfig, Simulator
    from codegen.verify.functions import verify
    from codegen.verify.generation import generate

    generate(spec, folder)
    report = verify(folder, samples=16, building=PendingBuild(folder, ("double", "float"), cflags))
    assert report.ok, f"verify failed:\n{report.table()}"
    check = subprocess.run(["make", "-s", "-C", str(folder), "check", f"CFLAGS={cflags}"],
                           capture_output=True, text=True)
    assert check.returncode == 0, f"make check failed:\n{check.stdout[-3000:]}{check.stderr[-3000:]}"
    out = {"verify_failures": 0, "make_check": check.stdout.strip().splitlines()[-1]}
    if spec.control is not None:
        sim = Simulator(folder, cflags=cflags)
        r = sim.run(SIM_SCENARIOS["station"], SimConfig(duration=5.0, param_error=0.2))
        ok = ~r.faulted()
        assert np.all(np.isfinite(r.stacked("tau")[ok])), "non-finite wrench on a fault-free tick"
        out["health"] = run_health(r, sim.control).warnings
    return out


def drawn_specs(n: int) -> list[dict]:
    """n spec dicts of the space above that `uvac check` accepts, the same n every run
    (derandomized), named fuzz_000, fuzz_001, ... (drawn names may repeat)."""
    out = []

    @settings(max_examples=n, derandomize=True, database=None, deadline=None,
              phases=[Phase.generate], suppress_health_check=list(HealthCheck))
    @given(vehicle_specs())
    def collect(data):
        assume(accepted(data) is not None)
        out.append(data)

    collect()
    for i, data in enumerate(out):
        data["vehicle"]["name"] = f"fuzz_{i:03d}"
    return out


def _case(job) -> tuple[str, str | None, float]:
    """(name, None or what failed, seconds): a worker's task. A spec that flies leaves its
    spec file only (its folder is removed: a fuzz run of 500 would fill the disk)."""
    data, folder = job
    start = time.monotonic()
    try:
        through_the_pipeline(accepted(data), Path(folder))
        shutil.rmtree(folder, ignore_errors=True)
        return data["vehicle"]["name"], None, time.monotonic() - start
    except Exception:   # noqa: BLE001 - every failure is reported with its spec
        return data["vehicle"]["name"], traceback.format_exc(limit=4), time.monotonic() - start


def fly_all(specs: list[dict], root: Path, workers: int = 2) -> list[str]:
    """Each spec through the pipeline in its own folder under root, `workers` at a time; the
    failures, each with the path of its spec file (kept under root to reproduce it with
    `uvac verify FILE`). root/flights.log gets a line per spec as it lands (name, thrusters,
    seconds, ok or FAIL), so a long run can be followed and an interrupted one still counts."""
    from codegen.spec import dump_toml

    jobs, thrusters = [], {}
    for data in specs:
        name = data["vehicle"]["name"]
        (root / f"{name}.toml").write_text(dump_toml(data))
        jobs.append((data, str(root / name)))
        thrusters[name] = len(data["thrusters"])
    failures = []
    with ProcessPoolExecutor(workers) as pool, open(root / "flights.log", "a") as log:
        for name, error, seconds in pool.map(_case, jobs):
            log.write(f"{name} {thrusters[name]:2d} thrusters {seconds:6.1f} s "
                      f"{'FAIL' if error else 'ok'}\n")
            log.flush()
            if error:
                failures.append(f"{root / name}.toml: {error}")
    return failures


def auv5(model: dict, name: str = "auv5") -> dict:
    """The new user's vehicle: a five-thruster AUV that controls surge, sway, heave and yaw, its
    thrusters 80 N forward / 50 N reverse (a curve that gives at least that)."""
    aft = [{"name": f"T{i + 1}", "position": [-0.6, y, 0.0], "direction": [1.0, 0.0, 0.0]}
           for i, y in enumerate((-0.2, 0.2))]
    lateral = [{"name": "T3", "position": [0.1, 0.0, 0.0], "direction": [0.0, 1.0, 0.0]}]
    vertical = [{"name": f"T{i + 4}", "position": [x, 0.0, 0.0], "direction": [0.0, 0.0, -1.0]}
                for i, x in enumerate((0.4, -0.4))]
    thrusters = [dict(t, model="main", thrust_min=-50.0, thrust_max=80.0)
                 for t in aft + lateral + vertical]
    mass, volume = 40.0, 40.0 / 1025.0 * 0.995          # 0.5 % buoyant
    return {
        "vehicle": {"name": name, "sources": ["tests/spec_space.py: auv5"]},
        "units": dict(UNITS),
        "rigid_body": {"mass": mass, "r_g": [0.0, 0.0, 0.02], "inertia": [1.2, 6.0, 6.0],
                       "inertia_about": "CG"},
        "added_mass": {"M_A": [20.0, 40.0, 40.0, 0.5, 4.0, 4.0]},
        "damping": {"linear": [10.0, 30.0, 30.0, 2.0, 8.0, 8.0],
                    "quadratic": [30.0, 120.0, 120.0, 4.0, 20.0, 20.0]},
        "restoring": {"rho": 1025.0, "g": 9.81, "volume": volume, "r_b": [0.0, 0.0, 0.0]},
        "thrust_models": {"main": model},
        "thrusters": thrusters,
        "allocation": {"controlled_dofs": ["surge", "sway", "heave", "yaw"]},
        "control": {"period": 0.02, "R": 0.1, "q1": 1.0, "q2": [1.0] * 6,
                    "omega": [0.3, 0.3, 0.3, 1.0, 1.0, 0.6], "zeta": [1.0] * 6,
                    "adapt": ["mass", "damping", "restoring", "bias"], "projection": True},
    }


def ring(count: int, model: dict, name: str) -> dict:
    """A vehicle of `count` thrusters (3 to 12): half horizontal around the hull, vectored at
    +-45 deg, half vertical; the DOFs its layout reaches."""
    data = auv5(model, name)
    h = max(2, count // 2) if count > 3 else 2
    thrusters = []
    for i in range(count):
        a = 2 * math.pi * i / (h if i < h else count - h)
        if i < h:
            heading = a + (math.pi / 4 if i % 2 else -math.pi / 4)
            pos, d = [0.5 * math.cos(a), 0.3 * math.sin(a), 0.05], [math.cos(heading), math.sin(heading), 0.0]
        else:
            pos, d = [0.4 * math.cos(a + 0.3), 0.3 * math.sin(a + 0.3), 0.0], [0.0, 0.0, -1.0]
        thrusters.append({"name": f"T{i + 1}", "position": [_r(x, 4) for x in pos],
                          "direction": _unit(d), "model": "main",
                          "thrust_min": -50.0, "thrust_max": 80.0})
    data["thrusters"] = thrusters
    data["allocation"] = {"controlled_dofs": _reachable(thrusters)}
    return data
