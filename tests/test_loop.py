"""The embedded loop (c_runtime/) and the generated allocation: against the oracle of the tick,
over whole missions, and under injected faults."""

from __future__ import annotations

import subprocess

from dataclasses import replace

import numpy as np
import pytest

from codegen import spec as specmod
from codegen.bindings.loop import (FAULT_INPUT, FAULT_INTERNAL, FAULT_PITCH, FAULT_RANGE, FAULT_SETPOINT,
                          FLAG_RECOVERED, FLAG_SAFE_OUTPUT, LoopLibrary)
from codegen import oracle as tick
from codegen.facts import FLAG_DIAGNOSTICS_SKIPPED
from codegen.oracle import folder_setup
from codegen.sim.simulator import SCENARIOS, SimConfig, Simulator
from codegen.verify.spec_checks import INVERSE_BOUND
from codegen.verify.vectors import LOOP_FLOAT_BOUND

# the shipped vehicles' commands n, C against the oracle's bisection: the T200 inversion leaves
# |F(n) - f| <= 1e-6 N, i.e. |dn| <= 1e-6 / min F' ~ 1e-7 (3.6e-8 measured)
LOOP_DOUBLE_N = 1e-7

VEHICLES = specmod.shipped_vehicles()
# float loop vs the double oracle replaying the float run's measurements over a 60 s mission:
# the float estimates and reference drift from the double ones by rounding accumulated over
# thousands of Euler steps (measured max 5.2e-3, median 7.4e-4; docs/verification.md). One
# definition, shared with the reference vectors of `make check`.
FLOAT_TAU_BOUND = LOOP_FLOAT_BOUND
FLOAT_REPLAY = 10.0   # s


@pytest.fixture(scope="module")
def loops(generated_dirs):
    cache = {}

    def get(vehicle, precision="double"):
        if (vehicle, precision) not in cache:
            cache[vehicle, precision] = LoopLibrary(generated_dirs[vehicle], precision)
        return cache[vehicle, precision]

    return get


def _dofs(manifest):
    return [specmod.DOF_NAMES.index(d) for d in manifest["allocation"]["controlled_dofs"]]


# --- allocation ------------------------------------------------------------------------------

@pytest.mark.parametrize("precision,bound", [("double", 1e-12), ("float", 1e-5)])
def test_unsaturated_allocation_is_the_minimum_norm_solution(loops, vehicle, precision, bound):
    lp = loops(vehicle, precision)
    alloc = lp.manifest["allocation"]
    B = tick.allocation_matrix(alloc["thrusters"])
    dofs = _dofs(lp.manifest)
    rng = np.random.default_rng(0)
    for _ in range(200):
        tau = rng.normal(0, 10, 6)
        f = lp.allocate(tau)
        want = tick.min_norm_allocation(B, dofs, alloc["weights"], tau)
        assert np.linalg.norm(B[dofs] @ f - tau[dofs]) <= bound * np.linalg.norm(tau)
        assert np.linalg.norm(f - want) <= bound * np.linalg.norm(want)


def test_uncontrolled_dof_is_ignored(loops):
    lp = loops("bluerov2")
    tau = np.array([5.0, -3.0, 2.0, 0.5, 0.0, 0.7])
    assert "pitch" not in lp.manifest["allocation"]["controlled_dofs"]
    np.testing.assert_array_equal(lp.allocate(tau), lp.allocate(tau + [0, 0, 0, 0, 9.0, 0]))


def test_saturation_keeps_limits_and_direction(loops, vehicle):
    lp = loops(vehicle)
    lo = np.array([t["thrust_min"] for t in lp.manifest["allocation"]["thrusters"]])
    hi = np.array([t["thrust_max"] for t in lp.manifest["allocation"]["thrusters"]])
    rng = np.random.default_rng(1)
    saturated = 0
    for _ in range(300):
        f = lp.allocate(rng.normal(0, 100, 6))
        f_sat, scale, flag = lp.saturate(f)
        assert np.all(f_sat <= hi * (1 + 1e-15)) and np.all(f_sat >= lo * (1 + 1e-15))
        np.testing.assert_allclose(f_sat, scale * f, rtol=1e-15, atol=0)
        assert flag == (scale < 1)
        saturated += flag
    assert saturated > 100  # the test did exercise saturation


def test_command_inversion_is_exact(loops, vehicle):
    lp = loops(vehicle)
    lo = np.array([t["thrust_min"] for t in lp.manifest["allocation"]["thrusters"]])
    hi = np.array([t["thrust_max"] for t in lp.manifest["allocation"]["thrusters"]])
    worst = 0.0
    # each thruster its own point of the sweep (shifted by k/m): the thrusters are inverted stage
    # by stage, so one thruster's value must not leak into another's
    shift = np.arange(len(lo)) / len(lo)
    for s in np.linspace(0, 1, 401):
        f = lo + ((s + shift) % 1.0) * (hi - lo)
        n = lp.thrust_to_command(f)
        worst = max(worst, np.abs(lp.command_to_thrust(n) - f).max())
        want = np.array([tick.command(t["model"], x) for t, x in zip(lp.manifest["allocation"]["thrusters"], f)])
        np.testing.assert_allclose(n, want, atol=LOOP_DOUBLE_N)
    assert worst <= INVERSE_BOUND["double"]  # N: the inverse stops after one Newton step


# --- the loop against the oracle over whole missions -----------------------------------------

def _mission_log(sim, duration, precision="double"):
    cfg = SimConfig(duration=duration, adaptive=True, param_error=0.3,
                    current=np.array([0.15, -0.1, 0.0]))
    if precision == "double":
        return sim.run(SCENARIOS["mission"], cfg, engine="c")
    from codegen.bindings.loop import LoopLibrary
    sim._loop = LoopLibrary(sim.lib.gen_dir, "float")
    try:
        return sim.run(SCENARIOS["mission"], cfg, engine="c")
    finally:
        sim._loop = None


def _replay(sim, r):
    T = sim.control["period"]
    measurements = np.column_stack([r.stacked("eta_meas"), r.stacked("nu_meas")])  # what the loop saw
    setpoints = np.array([SCENARIOS["mission"].setpoint(k * T) for k in range(len(r.t))])
    config = {"adaptive": True, "start_at_setpoint": True,
              "theta_hat0": sim.initial_estimate(SimConfig(param_error=0.3))}
    return tick.replay(folder_setup(sim.lib.gen_dir), measurements, setpoints, config)


def _rel(a, b, floor):
    return np.linalg.norm(a - b, axis=1) / np.maximum(np.linalg.norm(b, axis=1), floor)


@pytest.mark.parametrize("vehicle,duration", [("bluerov2_heavy", 120.0), ("bluerov2_heavy_wu2018", 30.0),
                                              ("bluerov2", 30.0)])
def test_c_loop_equals_oracle_tick_by_tick(generated_dirs, vehicle, duration):
    sim = Simulator(generated_dirs[vehicle])
    r = _mission_log(sim, duration)
    o = _replay(sim, r)
    names = r.thrusters
    f_c = np.column_stack([r[f"f_{n}"] for n in names])
    n_c = np.column_stack([r[f"n_{n}"] for n in names])
    tau_rel = _rel(r.stacked("tau"), o["tau"], 1.0)
    f_rel = _rel(f_c, o["f"], 1.0)
    n_err = np.abs(n_c - o["n"]).max()
    print(f"{vehicle}: {len(r.t)} ticks, max rel tau {tau_rel.max():.2e}, f {f_rel.max():.2e}, "
          f"max |n_c - n_o| {n_err:.2e}, saturated ticks {(r['flags'].astype(int) & 0x100 > 0).sum()}")
    assert np.array_equal(r["flags"].astype(int), o["flags"])
    assert tau_rel.max() <= 1e-9 and f_rel.max() <= 1e-9
    # n absolutely: sqrt(f/K) has an infinite slope at f = 0, the T200's inverse one Newton step
    assert n_err <= LOOP_DOUBLE_N


def test_float_loop_within_documented_bound(generated_dirs):
    sim = Simulator(generated_dirs[specmod.DEFAULT_VEHICLE])
    r = _mission_log(sim, 60.0, "float")
    o = _replay(sim, r)
    # tick by tick over the first FLOAT_REPLAY seconds: an open-loop replay integrates the bias
    # estimate (an integral action) from each side's own rounding of x_r, with no closed loop
    # to pull the two apart sums back; the whole run is judged closed loop below
    k = int(round(FLOAT_REPLAY / sim.control["period"])) + 1
    rel = _rel(r.stacked("tau")[:k], o["tau"][:k], 1.0)
    print(f"float loop vs oracle ({FLOAT_REPLAY:g} s): max rel tau {rel.max():.2e}, "
          f"median {np.median(rel):.2e}")
    assert rel.max() <= FLOAT_TAU_BOUND
    assert rel.max() > 1e-9  # it is a float computation
    # what matters on the vehicle: the float closed loop tracks as well as the double one
    d = _mission_log(sim, 60.0, "double")
    rms_f, rms_d = r.rms_error(10.0)[0], d.rms_error(10.0)[0]
    print(f"RMS |e| after 10 s: float {rms_f:.5g}, double {rms_d:.5g}")
    assert abs(rms_f - rms_d) <= 0.01 * rms_d


REALISM = {
    "ideal": {},
    # thrust lag 0.1 s, rate limit, deadband, 2 ticks of delay and noise: every branch of the
    # thrusters' dynamics and of the measurement path
    "lag-delay-noise": dict(thrust_lag=0.1, rate_limit=20.0, deadband=0.03, delay=2,
                            noise=(0.02, 0.005, 0.02, 0.005), seed=3),
    # a tether-like constant wrench: force along north, east, down [N], moment body [N m]
    "external-wrench": dict(external=np.array([3.0, -2.0, 4.0, 0.2, -0.1, 0.3])),
    # thruster 2 (T3) fails at 3 s and recovers at 7 s: no thrust in the plant, the mask in the
    # measurement, the QP around it
    "failure": dict(failure=(1 << 2, 3.0, 7.0), thrust_lag=0.05),
}


@pytest.mark.parametrize("realism", list(REALISM))
def test_engines_agree(generated_dirs, realism):
    """The C loop + SIL plant and the oracle's tick + the Python plant (codegen/plant.py) give
    the same run tick for tick, with thruster dynamics, delay and noise too."""
    sim = Simulator(generated_dirs[specmod.DEFAULT_VEHICLE])
    cfg = SimConfig(duration=10.0, adaptive=True, param_error=0.3, current=np.array([0.15, -0.1, 0.0]),
                    **REALISM[realism])
    c = sim.run(SCENARIOS["mission"], cfg, engine="c")
    p = sim.run(SCENARIOS["mission"], cfg, engine="python")
    assert list(c.columns) == list(p.columns)
    for key in c.columns:
        a, b = c[key], p[key]
        scale = max(np.abs(b).max(), 1.0)
        assert np.abs(a - b).max() <= 1e-9 * scale, key
    if realism == "failure":   # the failure is really there, in both halves of the loop
        span = (c.t >= 3.0) & (c.t < 7.0)
        assert np.array_equal(c["failed"] != 0, span) and np.all(c["failed"][span] == 4)
        assert np.abs(c["thrust_T3"][(c.t > 3.5) & (c.t < 7.0)]).max() < 1e-3   # no thrust
        assert np.all(c["f_T3"][span] == 0)                                        # none asked
        assert np.abs(c["f_T3"][c.t > 7.5]).max() > 0.1                            # recovered
    if realism == "external-wrench":   # the wrench is really there
        free = sim.run(SCENARIOS["mission"], replace(cfg, external=np.zeros(6)), engine="c")
        assert np.abs(free.stacked("eta") - c.stacked("eta")).max() > 1e-3
    elif realism not in ("ideal", "failure"):   # the realism is really there
        lag = np.abs(c.stacked("eta_meas") - c.stacked("eta")).max()
        thrust_gap = max(np.abs(c[f"thrust_{n}"] - c[f"f_{n}"]).max() for n in c.thrusters)
        assert lag > 0.01 and thrust_gap > 1.0
        # the rate limit binds: some tick's thrust change is the most it allows, none more
        step = max(np.abs(np.diff(c[f"thrust_{n}"])).max() for n in c.thrusters)
        allowed = cfg.rate_limit * sim.control["period"]
        assert 0.999 * allowed <= step <= (1 + 1e-9) * allowed


# --- faults ----------------------------------------------------------------------------------

FAULTS = {
    "nan-eta": (FAULT_INPUT, lambda m, sp: m["eta"].__setitem__(1, np.nan)),
    "inf-nu": (FAULT_INPUT, lambda m, sp: m["nu"].__setitem__(4, np.inf)),
    "nan-setpoint": (FAULT_SETPOINT, lambda m, sp: sp.__setitem__(5, np.nan)),
    "position-range": (FAULT_RANGE, lambda m, sp: m["eta"].__setitem__(0, 5000.0)),
    "speed-range": (FAULT_RANGE, lambda m, sp: m["nu"].__setitem__(0, 12.0)),
    "rate-range": (FAULT_RANGE, lambda m, sp: m["nu"].__setitem__(5, -9.0)),
    "pitch": (FAULT_PITCH, lambda m, sp: m["eta"].__setitem__(4, np.radians(85.0))),
}


def _lockstep(lp, setup, config, ticks, label):
    """Feed the same (eta, nu, x_d) ticks to the C loop and the oracle tick (the quaternion
    variant's for a quaternion folder); compare every output of every tick, the diagnostics
    included. Returns [(C output, C yaw reference (x_r, xr_ddot))] per tick."""
    state = lp.new_state(lp.config(**config))
    ref = tick.OracleLoop(setup, config)   # the attitude of the setup
    out = []
    for k, (eta, nu, x_d) in enumerate(ticks):
        c = lp.step(state, eta, nu, x_d)
        with np.errstate(all="ignore"):
            o = ref.step(eta, nu, x_d)
        where = f"{label}, tick {k}"
        assert c["flags"] == o["flags"], f"{where}: flags C {c['flags']:#x}, oracle {o['flags']:#x}"
        assert np.all(np.isfinite(c["n"])) and np.all(np.isfinite(c["f"])), where
        tau_scale = max(np.linalg.norm(o["tau"]), 1.0)
        assert np.linalg.norm(c["tau"] - o["tau"]) <= 1e-9 * tau_scale, where
        assert np.linalg.norm(c["f"] - o["f"]) <= 1e-9 * max(np.linalg.norm(o["f"]), 1.0), where
        assert np.abs(c["n"] - o["n"]).max() <= LOOP_DOUBLE_N, where
        for key in ("V", "L", "sigma_norm", "wrench_error"):
            assert abs(c[key] - o[key]) <= 1e-9 * max(abs(o[key]), 1.0), f"{where}: {key}"
        np.testing.assert_allclose(np.array(state.x_r[:]), ref.x_r, rtol=1e-12, atol=1e-12,
                                   err_msg=where)
        np.testing.assert_allclose(np.array(state.xr_ddot[:]), ref.xr_ddot, rtol=1e-9, atol=1e-12,
                                   err_msg=where)
        out.append((c, (state.x_r[5], state.xr_ddot[5])))
    return out


def _moving_ticks(n, x_d):
    """n valid ticks of a slowly moving vehicle near the set point (deterministic)."""
    eta0 = np.array([0.3, -0.2, 1.5, 0.05, -0.04, 0.6])
    nu0 = np.array([0.1, -0.05, 0.02, 0.01, -0.02, 0.03])
    return [(eta0 + 0.002 * k * np.arange(1, 7), nu0 * (1 + 0.01 * k), x_d.copy()) for k in range(n)]


@pytest.mark.parametrize("value", [np.nan, np.inf, -np.inf], ids=["nan", "+inf", "-inf"])
def test_every_input_element_faults_like_the_oracle(loops, generated_dirs, vehicle, value):
    """Every element of eta, nu and x_d, made NaN / +Inf / -Inf for two ticks in the middle of a
    run: C and oracle agree tick by tick (flags, outputs, the reference restart after it)."""
    lp = loops(vehicle)
    setup = folder_setup(generated_dirs[vehicle])
    x_d = np.array([1.0, 0.5, 2.0, 0.0, 0.0, 0.8])
    expect = {"eta": FAULT_INPUT, "nu": FAULT_INPUT, "x_d": FAULT_SETPOINT}
    for field, slot in (("eta", 0), ("nu", 1), ("x_d", 2)):
        for i in range(6):
            ticks = [list(t) for t in _moving_ticks(12, x_d)]
            for k in (5, 6):
                bad = ticks[k][slot].copy()
                bad[i] = value
                ticks[k][slot] = bad
            label = f"{vehicle}: {field}[{i}] = {value}"
            res = _lockstep(lp, setup, {"start_at_setpoint": True}, ticks, label)
            for k in (5, 6):
                assert res[k][0]["flags"] & 0xFF == expect[field], label
                assert res[k][0]["flags"] & FLAG_SAFE_OUTPUT, label
            assert res[7][0]["flags"] & FLAG_RECOVERED, label


@pytest.mark.parametrize("every", [1, 3, 0])
def test_diagnostics_every_kth_tick_equal_the_oracle(loops, generated_dirs, vehicle, every):
    """diagnostics_every = k: V, L, |sigma| and the wrench error at ticks k, 2k, ... (counted
    over every call, a faulted one included) equal the oracle's; between them they read 0 with
    FLAG_DIAGNOSTICS_SKIPPED; the commands never depend on it."""
    lp = loops(vehicle)
    setup = folder_setup(generated_dirs[vehicle])
    x_d = np.array([1.0, 0.5, 2.0, 0.0, 0.0, 0.8])
    ticks = [list(t) for t in _moving_ticks(10, x_d)]
    ticks[4][0] = np.r_[np.nan, ticks[4][0][1:]]           # a fault still counts as a call
    config = {"start_at_setpoint": True, "diagnostics_every": every}
    res = _lockstep(lp, setup, config, ticks, f"{vehicle}: diagnostics_every {every}")
    ref = tick.OracleLoop(setup, dict(config, diagnostics_every=1))
    for k, ((c, _), (eta, nu, x_d_k)) in enumerate(zip(res, ticks)):
        full = ref.step(eta, nu, x_d_k)
        due = every > 0 and (k + 1) % every == 0
        if k == 4:
            assert c["flags"] & FAULT_INPUT and c["V"] == c["L"] == 0
            continue
        assert bool(c["flags"] & FLAG_DIAGNOSTICS_SKIPPED) == (not due), f"tick {k}"
        for key in ("V", "L", "sigma_norm", "wrench_error"):
            want = full[key] if due else 0.0
            assert abs(c[key] - want) <= 1e-9 * max(abs(want), 1.0), f"tick {k}: {key}"
        if due:
            assert c["V"] > 0 and c["L"] > 0, f"tick {k}"


_YAW_CASES = {"3.0 to -3.0": (3.0, -3.0), "4.7 to -pi/2": (4.7, -np.pi / 2), "-7 to +3": (-7.0, 3.0)}
_RESTART_FAULTS = {
    "first-tick": None,
    "input": lambda e, n, d: (np.r_[e[:2], np.nan, e[3:]], n, d),
    "range": lambda e, n, d: (e, np.r_[n[:3], n[3:5], 9.0], d),
    "pitch": lambda e, n, d: (np.r_[e[:4], np.radians(86.0), e[5]], n, d),
    "setpoint": lambda e, n, d: (e, n, np.r_[d[:5], np.inf]),
    "internal": lambda e, n, d: (np.r_[1e300, e[1:]], np.r_[1e300, n[1:]], d),
}


@pytest.mark.parametrize("case", list(_YAW_CASES))
@pytest.mark.parametrize("kind", list(_RESTART_FAULTS))
def test_reference_restart_turns_the_short_way(loops, generated_dirs, vehicle, kind, case):
    """At the first tick and after each fault kind, the reference restarts at the measured yaw
    and turns toward the set point the short way across +-pi: C = oracle tick by tick, and the
    restart's yaw acceleration has the sign and size of omega^2 ssa(psi_d - psi)."""
    lp = loops(vehicle)
    setup = folder_setup(generated_dirs[vehicle])
    psi, psi_d = _YAW_CASES[case]
    x_d = np.array([0.5, -0.5, 2.0, 0.0, 0.0, psi_d])
    eta = np.array([0.4, -0.4, 1.9, 0.02, -0.03, psi])
    nu = np.array([0.05, 0.0, 0.01, 0.0, 0.01, 0.0])
    config = {"start_at_setpoint": False}
    if kind == "internal":
        config.update(max_position=1e308, max_linear_speed=1e308)
    corrupt = _RESTART_FAULTS[kind]
    # an internal fault for one tick only: on a second huge tick the restart sets e = 0, and
    # whether the law then overflows depends on the order of its sums, not on its meaning
    before = [] if corrupt is None else [(eta + [0, 0, 0, 0, 0, 0.3], nu, x_d)] * 3 + \
        [corrupt(eta, nu, x_d)] * (1 if kind == "internal" else 2)
    after = [(eta + 0.001 * k * np.r_[1, 1, 1, 0, 0, 1], nu, x_d) for k in range(20)]
    res = _lockstep(lp, setup, config, before + after, f"{vehicle}: {kind}, yaw {case}")
    restart = len(before)
    out, (x_r5, xr_ddot5) = res[restart]
    assert out["flags"] & FLAG_RECOVERED and out["flags"] & 0xFF == 0
    short = (psi_d - psi + np.pi) % (2 * np.pi) - np.pi        # the short way, |short| < pi
    assert x_r5 == eta[5]
    assert xr_ddot5 == pytest.approx(setup.omega[5] ** 2 * short, rel=1e-9)
    # and the reference keeps turning that way: it approaches psi + short, not psi_d itself
    assert np.sign(res[-1][1][0] - psi) == np.sign(short)


@pytest.mark.parametrize("safe", ["zero", "hold"])
@pytest.mark.parametrize("kind", list(FAULTS))
def test_fault_injection(loops, vehicle, kind, safe):
    lp = loops(vehicle)
    flag, corrupt = FAULTS[kind]
    lo, hi = (np.array([t[k] for t in lp.manifest["allocation"]["thrusters"]]) for k in ("thrust_min", "thrust_max"))
    n_lo, n_hi = (np.array([t["model"][k] for t in lp.manifest["allocation"]["thrusters"]]) for k in ("n_min", "n_max"))
    state = lp.new_state(lp.config(safe_output=safe, start_at_setpoint=1))
    x_d0 = SCENARIOS["mission"].setpoint(0.0)
    plant = lp.plant(x_d0)
    rng = np.random.default_rng(abs(hash((vehicle, kind, safe))) % 2**32)
    faulty = set(rng.choice(np.arange(50, 950), 8, replace=False).tolist())
    T = lp.period
    last_valid = None
    for k in range(1000):
        m = {"eta": np.array(plant.eta[:]), "nu": np.array(plant.nu[:])}
        sp = SCENARIOS["mission"].setpoint(k * T)
        if k in faulty:
            corrupt(m, sp)
        out = lp.step(state, m["eta"], m["nu"], sp)
        assert np.all(np.isfinite(out["n"])) and np.all(np.isfinite(out["f"]))
        assert np.all(out["n"] >= n_lo) and np.all(out["n"] <= n_hi)
        assert np.all(out["f"] >= lo - 1e-12) and np.all(out["f"] <= hi + 1e-12)
        if k in faulty:
            assert out["flags"] & 0xFF == flag and out["flags"] & FLAG_SAFE_OUTPUT
            if safe == "zero":
                assert not out["n"].any() and not out["f"].any()
            else:
                np.testing.assert_array_equal(out["n"], last_valid[0])
                np.testing.assert_array_equal(out["f"], last_valid[1])   # thrusts held too
        else:
            assert out["flags"] & 0xFF == 0
            if k - 1 in faulty:
                assert out["flags"] & FLAG_RECOVERED
                np.testing.assert_allclose(np.array(state.x_r[:]), m["eta"])  # bumpless restart
            last_valid = (out["n"].copy(), out["f"].copy())
        assert lp.plant_step(plant, out["n"], T) == 0
    # and the mission went on: the vehicle tracks the reference at the end
    assert np.abs(np.array(plant.eta[:3]) - np.array(state.x_r[:3])).max() < 0.2


@pytest.mark.parametrize("precision", ["double", "float"])
@pytest.mark.parametrize("margin", [0.05, 0.2, 1.5])
def test_pitch_check_is_the_cos_rule_at_every_pitch(loops, precision, margin):
    """FAULT_PITCH iff |cos theta| < sin(pitch_margin), also where the loop skips the cos
    (|theta| <= pi/2 - margin - 0.01): pitches packed around that bound and around the margin
    itself, both signs, wrapped by 2 pi; the rule evaluated in the build's own precision."""
    lp = loops(specmod.DEFAULT_VEHICLE, precision)
    real = np.float64 if precision == "double" else np.float32
    state = lp.new_state(lp.config(pitch_margin=margin))
    edges = [np.pi / 2 - margin - 0.01, np.pi / 2 - margin]
    near = np.concatenate([e + np.linspace(-3e-3, 3e-3, 61) for e in edges])
    pitches = np.concatenate([near, -near, near + 2 * np.pi, np.linspace(-3.2, 3.2, 201)])
    sin_margin = np.sin(real(margin), dtype=real)
    rounding = 1e-12 if precision == "double" else 1e-6   # where libm's cos may round either way
    disagree = []
    for theta in pitches.astype(real):
        cos = np.abs(np.cos(theta, dtype=real))
        if abs(float(cos) - float(sin_margin)) < rounding:
            continue
        out = lp.step(state, [0, 0, 1, 0, float(theta), 0], np.zeros(6), [0, 0, 1, 0, 0, 0])
        want = bool(cos < sin_margin)
        if bool(out["flags"] & FAULT_PITCH) != want:
            disagree.append(float(theta))
    assert not disagree, f"pitch check differs from |cos| < sin(margin) at theta = {disagree[:5]}"


def test_internal_fault_from_overflow(loops):
    lp = loops(specmod.DEFAULT_VEHICLE)
    state = lp.new_state(lp.config(max_position=1e308, max_linear_speed=1e308))
    out = lp.step(state, [0, 0, 1, 0, 0, 0], np.zeros(6), [0, 0, 1, 0, 0, 0])
    assert out["flags"] & 0xFF == 0
    out = lp.step(state, [1e300, 0, 1, 0, 0, 0], [1e300, 0, 0, 0, 0, 0], [0, 0, 1, 0, 0, 0])
    assert out["flags"] & FAULT_INTERNAL and not out["n"].any()
    assert np.all(np.isfinite(np.array(state.theta_hat[:])))


@pytest.mark.parametrize("field,value,message", [
    ("pitch_margin", 0.0, "pitch_margin"), ("pitch_margin", 2.0, "pitch_margin"),
    ("max_position", float("nan"), "max_position"), ("max_linear_speed", -1.0, "max_linear_speed"),
    ("max_angular_speed", 0.0, "max_angular_speed"), ("safe_output", 7, "safe_output"),
    ("adaptive", 2, "adaptive"), ("start_at_setpoint", -1, "start_at_setpoint"),
    ("diagnostics_every", -1, "diagnostics_every"),
])
def test_init_rejects_bad_config(loops, field, value, message):
    from codegen.bindings.clib import CLibError
    lp = loops(specmod.DEFAULT_VEHICLE)
    with pytest.raises(CLibError, match=message):
        lp.new_state(lp.config(**{field: value}))


def test_float_loop_uses_float_maths_only(generated_dirs, tmp_path):
    from test_generated_c import DOUBLE_LIBM, _undefined_symbols
    from codegen.bindings.loop import RUNTIME_DIR

    gen = generated_dirs[specmod.DEFAULT_VEHICLE] / "float"
    for src in ("uvac_loop.c", "uvac_sil.c"):
        obj = tmp_path / (src + ".o")
        subprocess.run(["gcc", "-std=c99", "-Wall", "-Wextra", "-Werror", "-pedantic", "-Wdouble-promotion", "-Wfloat-conversion",
                        "-O2", f"-I{gen}", f"-I{RUNTIME_DIR / 'include'}", "-c",
                        str(RUNTIME_DIR / "src" / src), "-o", str(obj)], check=True)
        assert not _undefined_symbols(obj) & DOUBLE_LIBM


RATE_NAN_HARNESS = r"""
#include <math.h>
#include <stdio.h>
#include "uvac_loop.h"
/* uvac_loop.c is compiled with its control_step renamed to this one: the generated law, then
 * one NaN in the adaptation rate alone (tau, sigma and e stay finite) */
int rate_nan_control_step(const uvac_real *eta, const uvac_real *nu, const uvac_real *x_r,
                          const uvac_real *xr_dot, const uvac_real *xr_ddot, const uvac_real *theta_hat,
                          uvac_real *tau, uvac_real *sigma, uvac_real *sigma_q, uvac_real *e,
                          uvac_real *rate) {
  int rc = UVAC_PREFIX(control_step)(eta, nu, x_r, xr_dot, xr_ddot, theta_hat, tau, sigma, sigma_q, e,
                                     rate);
  rate[UVAC_N_THETA_B - 1] = NAN;
  return rc;
}
int main(void) {
  static UVAC_PREFIX(state) st;
  UVAC_PREFIX(config) c;
  UVAC_PREFIX(measurement) m = {{0, 0, 1, 0, 0, 0}, {0.2, 0, 0, 0, 0, 0}};
  UVAC_PREFIX(setpoint) sp = {{1, 0, 1, 0, 0, 0}};
  UVAC_PREFIX(output) out;
  int i, finite = 1;
  UVAC_PREFIX(default_config)(&c);
  if (UVAC_PREFIX(init)(&st, &c) != 0) return 2;
  UVAC_PREFIX(step)(&st, &m, &sp, &out);
  for (i = 0; i < UVAC_N_THETA_B; ++i) finite &= isfinite(st.theta_hat[i]) != 0;
  printf("%u %d\n", out.flags, finite);
  return 0;
}
"""


@pytest.mark.parametrize("precision", ["double", "float"])
def test_nan_adaptation_rate_alone_faults(generated_dirs, tmp_path, precision):
    """A NaN in one adaptation rate with every other output finite: the tick goes to the safe
    output and commits no estimate (the check after the projected Euler step, nothing else)."""
    from codegen.bindings.loop import RUNTIME_DIR
    gen = generated_dirs[specmod.DEFAULT_VEHICLE] / precision
    prefix = specmod.DEFAULT_VEHICLE
    (tmp_path / "harness.c").write_text(RATE_NAN_HARNESS)
    exe = tmp_path / "harness"
    flags = ["-std=c99", "-O2", f"-I{gen}", f"-I{RUNTIME_DIR / 'include'}"]
    loop_obj = tmp_path / "loop.o"
    subprocess.run(["gcc", *flags, f"-D{prefix}_control_step=rate_nan_control_step", "-c",
                    str(RUNTIME_DIR / "src" / "uvac_loop.c"), "-o", str(loop_obj)], check=True)
    subprocess.run(["gcc", *flags, str(tmp_path / "harness.c"), str(loop_obj),
                    *map(str, gen.glob("*.c")), "-o", str(exe), "-lm"], check=True)
    flags_out, finite = map(int, subprocess.run([str(exe)], capture_output=True, text=True,
                                                check=True).stdout.split())
    assert flags_out & FAULT_INTERNAL and flags_out & FLAG_SAFE_OUTPUT
    assert finite == 1


def test_sil_run_into_a_given_log(loops):
    """sil_run writes into a log it is given (the same rows as into its own) and names the
    field and the rule when the log does not fit."""
    lp = loops(specmod.DEFAULT_VEHICLE)
    setpoints = np.tile([1.0, 0, 2.0, 0, 0, 0], (50, 1))
    runs, given = [], np.full((50, lp.log_cols), np.nan)
    for log in (None, given):
        state, plant = lp.new_state(lp.config(start_at_setpoint=1)), lp.plant(setpoints[0])
        runs.append(lp.sil_run(state, plant, setpoints, 5, log=log))
    np.testing.assert_array_equal(runs[0], runs[1])
    np.testing.assert_array_equal(given, runs[0])   # written in place, every row
    state, plant = lp.new_state(lp.config()), lp.plant(setpoints[0])
    with pytest.raises(ValueError, match=r"log: must be a C-contiguous float64 array of shape \(50,"):
        lp.sil_run(state, plant, setpoints, 5, log=np.zeros((49, lp.log_cols)))
