"""The Eigen harness (c_runtime/eigen/uvac_tick.hpp): an independent C++ re-implementation of
the tick, templated on the scalar, against the C loop -- tick by tick over whole missions
(the C mission's measurements and set points replayed, as tests/test_loop.py does for the
oracle), under injected faults, and in float; plus its range recorder and fixed-point build."""

from __future__ import annotations

import numpy as np
import pytest

from codegen.bindings import eigen
from codegen import spec as specmod

_OK, _WHY = eigen.available()
if not _OK:
    pytest.skip(f"Eigen harness not buildable here: {_WHY}", allow_module_level=True)

from codegen.bindings.loop import (FAULT_INPUT, FAULT_PITCH, FAULT_RANGE,  # noqa: E402
                          FAULT_SETPOINT, FLAG_RECOVERED, FLAG_SAFE_OUTPUT, FLAG_SATURATED,
                          LoopLibrary)
from codegen import oracle as oracle_tick  # noqa: E402
from codegen.sim.simulator import SCENARIOS, SimConfig, Simulator  # noqa: E402

DEFAULT = specmod.DEFAULT_VEHICLE
MISSIONS = [("bluerov2_heavy", 120.0), ("bluerov2_heavy_wu2018", 30.0), ("bluerov2", 30.0)]
# double harness vs double C loop, every tick (floors: 1 N on tau and f); the bias estimate sums
# each side's rounding over the 120 s replay (integral action, no closed loop in a replay):
# measured 1.15e-10 with the bias adapted, 1e-11 without
DOUBLE_REL = 1e-9
N_ABS_T200, N_ABS_QUADRATIC = 1e-7, 1e-7  # one-Newton inverse (|dF| <= 1e-6 N); sqrt's slope at 0
# float harness vs float C loop over the first 10 s of the mission, both replaying the float run's inputs:
# two float computations whose estimates drift apart by rounding accumulated over 6000 Euler
# steps. Measured max 2.1e-3, median 5.4e-4 -- almost all of it the float C loop's own error:
# against the double harness the float C loop is at 2.1e-3 (median 5.5e-4), the float harness
# at 5.0e-4 (median 1.5e-5; its reference step is in increment form, exp(AT) - I stored).
FLOAT_TAU_BOUND = 1e-2
FLOAT_TAU_MEDIAN_BOUND = 1.5e-3
FLOAT_REPLAY = 10.0   # s


def _mission_cfg(duration):
    return SimConfig(duration=duration, adaptive=True, param_error=0.3,
                     current=np.array([0.15, -0.1, 0.0]))


@pytest.fixture(scope="module")
def missions(generated_dirs):
    """(vehicle, duration, precision) -> (Simulator, C log, measurements, set points, config)."""
    cache = {}

    def get(vehicle, duration, precision="double"):
        key = (vehicle, duration, precision)
        if key not in cache:
            sim = Simulator(generated_dirs[vehicle])
            if precision == "float":
                sim._loop = LoopLibrary(sim.lib.gen_dir, "float")
            r = sim.run(SCENARIOS["mission"], _mission_cfg(duration), engine="c")
            T = sim.control["period"]
            meas = np.column_stack([r.stacked("eta_meas"), r.stacked("nu_meas")])
            sps = np.array([SCENARIOS["mission"].setpoint(k * T) for k in range(len(r.t))])
            config = {"adaptive": True, "start_at_setpoint": True,
                      "theta_hat0": sim.initial_estimate(SimConfig(param_error=0.3))}
            cache[key] = (sim, r, meas, sps, config)
        return cache[key]

    return get


def _rel(a, b, floor):
    return np.linalg.norm(a - b, axis=1) / np.maximum(np.linalg.norm(b, axis=1), floor)


def _quadratic(manifest):
    return any(t["model"]["kind"] == "quadratic" for t in manifest["allocation"]["thrusters"])


def _columns(r, prefix):
    return np.column_stack([r[f"{prefix}_{n}"] for n in r.thrusters])


# --- build and API -----------------------------------------------------------------------------

def test_build_is_cached_and_sizes_match(generated_dirs):
    gen = generated_dirs[DEFAULT]
    lib = eigen.build(gen)
    stamp = lib.stat().st_mtime_ns
    assert eigen.build(gen) == lib and lib.stat().st_mtime_ns == stamp  # fresh: not rebuilt
    t = eigen.EigenTick(gen, "double")
    assert t.n_b == len(t.manifest["control"]["theta_b"])
    assert t.m == len(t.manifest["allocation"]["thrusters"])
    assert len(t.signals) == len(set(t.signals)) > 40
    with pytest.raises(ValueError, match="scalar"):
        eigen.EigenTick(gen, "half")


@pytest.mark.parametrize("field,value,message", [
    ("pitch_margin", 0.0, "pitch_margin"), ("pitch_margin", 2.0, "pitch_margin"),
    ("max_position", float("nan"), "max_position"), ("max_linear_speed", -1.0, "max_linear_speed"),
    ("max_angular_speed", 0.0, "max_angular_speed"), ("safe_output", 7, "safe_output"),
    ("adaptive", 2, "adaptive"), ("start_at_setpoint", -1, "start_at_setpoint"),
    ("theta_hat0", [float("nan")] * 37, "theta_hat0"),
])
def test_config_rejected_like_the_c_loop(generated_dirs, field, value, message):
    t = eigen.EigenTick(generated_dirs[DEFAULT], "double")
    with pytest.raises(ValueError, match=message):
        t.configure({field: value})


def test_command_inversion_accuracy(generated_dirs, vehicle):
    """The harness's inverse (closed form / bisection + Newton in the scalar) against the
    oracle's bisection down to adjacent doubles, over the thrust range."""
    gen = generated_dirs[vehicle]
    t = eigen.EigenTick(gen, "double")
    thrusters = t.manifest["allocation"]["thrusters"]
    worst_n = worst_f = 0.0
    for i, th in enumerate(thrusters):
        for f in np.linspace(th["thrust_min"], th["thrust_max"], 301):
            n = t.command(i, f)
            worst_n = max(worst_n, abs(n - oracle_tick.command(th["model"], f)))
            worst_f = max(worst_f, abs(oracle_tick.thrust(th["model"], n) - f))
    print(f"{vehicle}: bisection iterations {t.bisection_iterations}, max |n - n_oracle| "
          f"{worst_n:.1e}, max |F(n) - f| {worst_f:.1e} N")
    # both at the rounding of F itself (~5e-14 N for the T200 polynomial), measured 3e-15
    assert worst_n <= 1e-14 and worst_f <= 1e-13


# --- double: equal to the C loop at every tick of whole missions --------------------------------

@pytest.mark.parametrize("vehicle,duration", MISSIONS)
def test_double_equals_c_loop_tick_by_tick(missions, vehicle, duration):
    sim, r, meas, sps, config = missions(vehicle, duration)
    o = eigen.replay(sim.lib.gen_dir, "double", meas, sps, config)
    tau_rel = _rel(o["tau"], r.stacked("tau"), 1.0)
    f_rel = _rel(o["f"], _columns(r, "f"), 1.0)
    n_err = np.abs(o["n"] - _columns(r, "n")).max()
    xr_err = np.abs(o["x_r"] - r.stacked("xr")).max()
    flags = r["flags"].astype(int)
    print(f"{vehicle}: {len(r.t)} ticks, max rel tau {tau_rel.max():.2e} (median "
          f"{np.median(tau_rel):.1e}), f {f_rel.max():.2e}, max |dn| {n_err:.2e}, "
          f"max |dx_r| {xr_err:.1e}, saturated ticks {(flags & FLAG_SATURATED > 0).sum()}")
    assert np.array_equal(o["flags"], flags)
    assert tau_rel.max() <= DOUBLE_REL and f_rel.max() <= DOUBLE_REL
    assert n_err <= (N_ABS_QUADRATIC if _quadratic(sim.lib.manifest) else N_ABS_T200)
    assert xr_err <= 1e-11
    np.testing.assert_allclose(o["scale"], r["saturation_scale"], rtol=DOUBLE_REL, atol=0)
    np.testing.assert_allclose(o["wrench_error"], r["wrench_error"], rtol=0, atol=1e-9)
    assert o["overflows"][-1] == 0 and not o["saturated_constants"]


# --- projection, a full linear damping (DL_ij) and other reference dampings ------------------------

def _variant_spec(tmp_dir):
    """The default vehicle with projection on (20 % bounds, so the +-30 % initial estimates
    start clamped), a full symmetric 6x6 D_L (67 base parameters DL_ij), zeta of 0.7 .. 2
    (under- and over-damped reference) and the restoring group known (gamma = 0)."""
    import re
    text = specmod.resolve(DEFAULT).read_text()
    D_L = [[13.7, 0.4, 0, 0, 0, 0.2], [0.4, 15.0, 0, 0.1, 0, 0], [0, 0, 33.0, 0, 0.3, 0],
           [0, 0.1, 0, 0.9, 0, 0], [0, 0, 0.3, 0, 0.8, 0], [0.2, 0, 0, 0, 0, 0.6]]
    for pattern, repl in [(r'^name = "bluerov2_heavy"', 'name = "eigen_variant"'),
                          (r"^linear = \[.*?\]", f"linear = {D_L}"),
                          (r"^projection = \w+", "projection = true"),
                          (r"^bounds_percent = 50.0", "bounds_percent = 20.0"),
                          (r"^zeta = \[.*?\]", "zeta = [0.7, 1.0, 1.3, 0.9, 1.0, 2.0]"),
                          (r"^adapt = \[.*?\]", 'adapt = ["mass", "damping"]')]:
        text, n = re.subn(pattern, repl, text, count=1, flags=re.M)
        assert n == 1, pattern
    path = tmp_dir / "eigen_variant.toml"
    path.write_text(text)
    return path


def test_projection_and_full_damping_equal_c_loop(tmp_path_factory):
    from codegen.export.generate import render, write_files

    tmp = tmp_path_factory.mktemp("eigen_variant")
    gen = tmp / "eigen_variant"
    write_files(render(specmod.load_spec(_variant_spec(tmp))), gen)
    sim = Simulator(gen)
    names = [p["name"] for p in sim.control["theta_b"]]
    assert sim.control["projection"] and len(names) == 67 and "DL_12" in names
    r = sim.run(SCENARIOS["mission"], _mission_cfg(40.0), engine="c")
    T = sim.control["period"]
    meas = np.column_stack([r.stacked("eta_meas"), r.stacked("nu_meas")])
    sps = np.array([SCENARIOS["mission"].setpoint(k * T) for k in range(len(r.t))])
    config = {"adaptive": True, "start_at_setpoint": True,
              "theta_hat0": sim.initial_estimate(SimConfig(param_error=0.3))}
    o = eigen.replay(gen, "double", meas, sps, config)
    tau_rel = _rel(o["tau"], r.stacked("tau"), 1.0)
    lo = np.array([p["lower"] for p in sim.control["theta_b"]])
    hi = np.array([p["upper"] for p in sim.control["theta_b"]])
    on_bound = (o["theta_hat"] <= lo) | (o["theta_hat"] >= hi)
    print(f"variant: max rel tau {tau_rel.max():.2e}, estimates that reached a bound "
          f"{on_bound.any(axis=0).sum()}, bound contacts changing at "
          f"{(np.diff(on_bound.sum(axis=1)) != 0).sum()} ticks")
    assert np.array_equal(o["flags"], r["flags"].astype(int))
    assert tau_rel.max() <= DOUBLE_REL
    assert np.abs(o["n"] - _columns(r, "n")).max() <= N_ABS_T200
    assert np.all(o["theta_hat"] >= lo) and np.all(o["theta_hat"] <= hi)
    assert on_bound.any(axis=0).sum() >= 5  # the clamp and the stop on a bound were exercised
    known = [k for k, p in enumerate(sim.control["theta_b"]) if p["gamma"] == 0]
    assert known and np.array_equal(o["theta_hat"][-1, known],
                                    np.clip(config["theta_hat0"][known], lo[known], hi[known]))


# --- float: within a measured bound of the float C loop ----------------------------------------

def test_float_within_measured_bound_of_float_c_loop(missions):
    sim, r, meas, sps, config = missions(DEFAULT, 60.0, "float")
    gen = sim.lib.gen_dir
    # the first FLOAT_REPLAY seconds: past them the open-loop replay sums each side's rounding
    # of x_r into the bias estimate (integral action) with no closed loop to pull it back
    # (the closed-loop comparison is in uvac verify --eigen)
    k = int(round(FLOAT_REPLAY / sim.control["period"])) + 1
    r, meas, sps = r.head(k), meas[:k], sps[:k]
    o = eigen.replay(gen, "float", meas, sps, config)
    d = eigen.replay(gen, "double", meas, sps, config)
    tau_c = r.stacked("tau")
    rel = _rel(o["tau"], tau_c, 1.0)
    rel_h = _rel(o["tau"], d["tau"], 1.0)       # float harness vs double harness
    rel_c = _rel(tau_c, d["tau"], 1.0)          # float C loop vs double harness
    flags = r["flags"].astype(int)
    differ = np.flatnonzero(o["flags"] != flags)
    print(f"float harness vs float C: max rel tau {rel.max():.2e}, median {np.median(rel):.1e}; "
          f"vs double harness: float harness {rel_h.max():.2e} (median {np.median(rel_h):.1e}), "
          f"float C {rel_c.max():.2e} (median {np.median(rel_c):.1e}); flags differ at "
          f"{differ.size} ticks")
    assert rel.max() <= FLOAT_TAU_BOUND and np.median(rel) <= FLOAT_TAU_MEDIAN_BOUND
    assert rel.max() > 1e-9  # it is a float computation
    # the two float loops may disagree only on FLAG_SATURATED, and only where a thrust sits at
    # its limit (saturation scale within 1 % of 1 in either)
    assert np.all((o["flags"][differ] ^ flags[differ]) == FLAG_SATURATED)
    near = np.minimum(o["scale"][differ], r["saturation_scale"][differ]) >= 0.99
    assert near.all()


# --- faults: the same flags and safe outputs as the C loop --------------------------------------

FAULTS = {
    "nan-eta": (FAULT_INPUT, lambda m, sp: m["eta"].__setitem__(1, np.nan)),
    "inf-nu": (FAULT_INPUT, lambda m, sp: m["nu"].__setitem__(4, np.inf)),
    "nan-setpoint": (FAULT_SETPOINT, lambda m, sp: sp.__setitem__(5, np.nan)),
    "nan-eta-and-setpoint": (FAULT_INPUT | FAULT_SETPOINT,
                             lambda m, sp: (m["eta"].__setitem__(0, np.nan),
                                            sp.__setitem__(2, np.inf))),
    "position-range": (FAULT_RANGE, lambda m, sp: m["eta"].__setitem__(0, 5000.0)),
    "speed-range": (FAULT_RANGE, lambda m, sp: m["nu"].__setitem__(0, 12.0)),
    "rate-range": (FAULT_RANGE, lambda m, sp: m["nu"].__setitem__(5, -9.0)),
    "pitch": (FAULT_PITCH, lambda m, sp: m["eta"].__setitem__(4, np.radians(85.0))),
    "pitch-and-range": (FAULT_PITCH | FAULT_RANGE,
                        lambda m, sp: (m["eta"].__setitem__(4, np.radians(-88.0)),
                                       m["nu"].__setitem__(1, -7.0))),
}


@pytest.fixture(scope="module")
def c_loops(generated_dirs):
    cache = {}

    def get(vehicle):
        if vehicle not in cache:
            cache[vehicle] = LoopLibrary(generated_dirs[vehicle], "double")
        return cache[vehicle]

    return get


def _compare_outputs(a, b, quadratic, where):
    assert a["flags"] == b["flags"], where
    for key in ("tau", "tau_achieved", "f"):
        scale = max(np.linalg.norm(b[key]), 1.0)
        assert np.linalg.norm(a[key] - b[key]) <= DOUBLE_REL * scale, (where, key)
    assert np.abs(a["n"] - b["n"]).max() <= (N_ABS_QUADRATIC if quadratic else N_ABS_T200), where
    for key in ("V", "L", "sigma_norm", "scale"):
        assert abs(a[key] - b[key]) <= DOUBLE_REL * max(abs(b[key]), 1.0), (where, key)
    assert abs(a["wrench_error"] - b["wrench_error"]) <= 1e-9, where


@pytest.mark.parametrize("safe", ["zero", "hold"])
@pytest.mark.parametrize("kind", list(FAULTS))
def test_fault_injection_same_as_c_loop(c_loops, generated_dirs, vehicle, kind, safe):
    """The C loop flies against the SIL plant with faults injected at random ticks; the harness
    sees the same (corrupted) inputs and must give the same flags and outputs at every tick."""
    lp = c_loops(vehicle)
    flag, corrupt = FAULTS[kind]
    state = lp.new_state(lp.config(safe_output=safe, start_at_setpoint=1))
    h = eigen.EigenTick(generated_dirs[vehicle], "double",
                        {"safe_output": safe, "start_at_setpoint": True})
    quadratic = _quadratic(lp.manifest)
    plant = lp.plant(SCENARIOS["mission"].setpoint(0.0))
    rng = np.random.default_rng(abs(hash((vehicle, kind, safe))) % 2**32)
    faulty = set(rng.choice(np.arange(50, 950), 8, replace=False).tolist())
    faulty |= {400, 401, 402}  # consecutive faults too
    T = lp.period
    for k in range(1000):
        m = {"eta": np.array(plant.eta[:]), "nu": np.array(plant.nu[:])}
        sp = SCENARIOS["mission"].setpoint(k * T)
        if k in faulty:
            corrupt(m, sp)
        out_c = lp.step(state, m["eta"], m["nu"], sp)
        out_e = h.step(m["eta"], m["nu"], sp)
        _compare_outputs(out_e, out_c, quadratic, (k, kind))
        if k in faulty:
            assert out_e["flags"] & 0xFF == flag and out_e["flags"] & FLAG_SAFE_OUTPUT
        elif k - 1 in faulty:
            assert out_e["flags"] & FLAG_RECOVERED
            np.testing.assert_array_equal(h.state()["x_r"], m["eta"])  # bumpless restart
        st = h.state()
        np.testing.assert_allclose(st["x_r"], np.array(state.x_r[:]), rtol=0, atol=1e-12)
        assert st["faulted"] == bool(state.faulted) and st["started"] == bool(state.started)
        assert lp.plant_step(plant, out_c["n"], T) == 0


def test_internal_fault_from_overflow(c_loops, generated_dirs):
    lp = c_loops(DEFAULT)
    cfg = {"max_position": 1e308, "max_linear_speed": 1e308}
    state = lp.new_state(lp.config(**cfg))
    h = eigen.EigenTick(generated_dirs[DEFAULT], "double", cfg)
    for eta, nu in [([0, 0, 1, 0, 0, 0], np.zeros(6)),
                    ([1e300, 0, 1, 0, 0, 0], [1e300, 0, 0, 0, 0, 0]),
                    ([0, 0, 1, 0, 0, 0], np.zeros(6))]:
        out_c = lp.step(state, eta, nu, [0, 0, 1, 0, 0, 0])
        out_e = h.step(eta, nu, [0, 0, 1, 0, 0, 0])
        assert out_e["flags"] == out_c["flags"]
        np.testing.assert_allclose(out_e["n"], out_c["n"], rtol=0, atol=N_ABS_T200)
    assert out_e["flags"] & FLAG_RECOVERED  # restarted after the internal fault
    assert np.all(np.isfinite(h.state()["theta_hat"]))


def _c_replay(lp, meas, sps, cfg):
    state = lp.new_state(lp.config(adaptive=int(cfg["adaptive"]),
                                   start_at_setpoint=int(cfg["start_at_setpoint"]),
                                   theta_hat0=cfg["theta_hat0"]))
    outs = [lp.step(state, m[:6], m[6:], sp) for m, sp in zip(meas, sps)]
    return ({k: np.array([o[k] for o in outs]) for k in outs[0]},
            np.array(state.theta_hat[:]))


@pytest.mark.parametrize("change", [{"adaptive": False}, {"start_at_setpoint": False}])
def test_other_config_branches_equal_c_loop(missions, c_loops, change):
    """No adaptation (theta_hat frozen), reference starting at the measured pose: 30 s."""
    sim, r, meas, sps, config = missions(DEFAULT, 120.0)
    meas, sps = meas[:3001], sps[:3001]
    cfg = {**config, **change}
    o = eigen.replay(sim.lib.gen_dir, "double", meas, sps, cfg)
    c, theta_c = _c_replay(c_loops(DEFAULT), meas, sps, cfg)
    assert np.array_equal(o["flags"], c["flags"])
    assert _rel(o["tau"], c["tau"], 1.0).max() <= DOUBLE_REL
    assert np.abs(o["n"] - c["n"]).max() <= N_ABS_T200
    np.testing.assert_allclose(o["V"], c["V"], rtol=DOUBLE_REL, atol=1e-12)
    np.testing.assert_allclose(o["L"], c["L"], rtol=DOUBLE_REL, atol=1e-12)
    np.testing.assert_allclose(o["theta_hat"][-1], theta_c, rtol=1e-9, atol=1e-9)
    if not cfg["adaptive"]:
        assert np.array_equal(o["theta_hat"][-1], np.asarray(cfg["theta_hat0"]))


# --- range recorder ------------------------------------------------------------------------------

def test_range_recorder_finite_for_all_signals(missions, vehicle):
    sim, r, meas, sps, config = missions(vehicle, 120.0 if vehicle == DEFAULT else 30.0)
    t = eigen.EigenTick(sim.lib.gen_dir, "double", config)
    t.run(meas, sps)
    table = t.range_table()
    assert set(table) == set(t.signals)
    for name, v in table.items():
        assert v["count"] > 0, name
        assert np.isfinite(v["min"]) and np.isfinite(v["max"]) and v["min"] <= v["max"], name
        assert v["nonfinite"] == 0 and v["overflows"] == 0, name
    ranges = t.ranges()
    lo, hi = ranges["tau"]
    tau = r.stacked("tau")
    assert lo <= tau.min() + 1e-9 and hi >= tau.max() - 1e-9
    assert ranges["n"][0] >= min(th["model"]["n_min"] for th in t.manifest["allocation"]["thrusters"])
    assert -1.0 <= ranges["R"][0] and ranges["R"][1] <= 1.0
    # per instance: a fresh instance has recorded nothing
    fresh = eigen.EigenTick(sim.lib.gen_dir, "double", config)
    assert all(v["count"] == 0 for v in fresh.range_table().values())
    t.reset_ranges()
    assert all(v["count"] == 0 for v in t.range_table().values())


# --- fixed point (fixed_point.hpp) ---------------------------------------------------------------

@pytest.mark.skipif(not eigen.has_fixed_point(), reason="c_runtime/eigen/fixed_point.hpp missing")
def test_a_harness_rebuilt_with_more_scalars_is_loaded_anew(tmp_path):
    """A process that loaded a harness built without the fixed-point half, then asks for Q64:
    the build compiles it in, and the process calls the new library (dlopen alone hands back
    the one it has loaded by that name, which holds no Q64)."""
    from codegen.verify.generation import generate
    gen = tmp_path / "v"
    generate(specmod.load_spec(specmod.resolve(DEFAULT)), gen)
    eigen.build(gen, scalars=("double", "float"))
    first = eigen.EigenTick(gen, "double")
    assert not first._lib.uvac_eigen_has_scalar(b"q64")
    assert eigen.EigenTick(gen, "q64")._lib.uvac_eigen_has_scalar(b"q64")


@pytest.mark.skipif(not eigen.has_fixed_point(), reason="c_runtime/eigen/fixed_point.hpp missing")
def test_fixed_point_builds_and_reports(missions):
    """Q64 (Q31.32) follows the double harness closely over 30 s of the mission; Q32 (Q15.16)
    runs, and reports what does not fit: the largest adaptation gains saturate."""
    sim, r, meas, sps, config = missions(DEFAULT, 120.0)
    meas, sps = meas[:3001], sps[:3001]
    gen = sim.lib.gen_dir
    d = eigen.replay(gen, "double", meas, sps, config)
    q64 = eigen.replay(gen, "q64", meas, sps, config)
    rel = _rel(q64["tau"], d["tau"], 1.0)
    print(f"Q64 vs double: max rel tau {rel.max():.2e}, median {np.median(rel):.1e}, "
          f"overflows {q64['overflows'][-1]}")
    assert rel.max() <= 1e-3
    assert q64["overflows"][-1] == 0 and not q64["saturated_constants"]
    assert np.array_equal(q64["flags"], d["flags"])
    q32 = eigen.replay(gen, "q32", meas, sps, config)
    print(f"Q32: saturated constants {q32['saturated_constants']}, overflows "
          f"{q32['overflows'][-1]}, max rel tau {_rel(q32['tau'], d['tau'], 1.0).max():.2e}")
    assert {"gamma[DQ_1]", "gamma[DQ_2]", "gamma[DQ_3]"} <= set(q32["saturated_constants"])
    assert np.all(np.isfinite(q32["n"]))
    t = eigen.EigenTick(gen, "q32", config)
    assert t.bisection_iterations < eigen.EigenTick(gen, "q64", config).bisection_iterations
