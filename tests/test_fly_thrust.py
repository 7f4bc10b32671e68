"""The maker's thrust tables in flight (issue 32 item 5, docs/thrust-tables.md): with the synthetic
sheets at 12 V and 16 V (tests/thrust_table_data.py) as the T200's ``pwm_table``, the bridge
sends ``pwm_for(out.f[i], V)`` at the battery voltage and the simulated vehicle gives
``thrust_at(pwm, V_sim)``; the thrust delivered matches the allocation's request within half a
PWM step's thrust at 12, 14 and 16 V (through the bridge's pulse function and the vehicle's ESC,
and end to end through MAVLink), and the mission flown at 12 V and at 16 V tracks alike.

`make test` flies 15 s at each voltage; the 120 s flights are slow (tests/conftest.py SLOW;
`make fly-table` prints their figures)."""

from __future__ import annotations

import copy
from dataclasses import replace

import numpy as np
import pytest

from codegen.fly.pwm import outputs_to_pwm
from codegen.fly.sim_vehicle import Esc
from codegen.fly.thrust_table import nominal_voltage, spec_tables
from codegen.spec import load_spec, parse_spec
from fly_rig import TABLE_FILES, TABLE_LIMIT, Flight, fly_folder, read_csv
from thrust_table_data import write_sheet

VOLTAGES = (12.0, 14.0, 16.0)
# RMS ||e|| at 12 V and 16 V within this fraction of each other: two flights at one voltage vary
# with the scheduler of a loaded 2-core machine (15 s at 12 V and 16 V measured 0.3 % and 15 %
# apart in two runs, the 120 s 6 %); a wrong thrust misses the bound first (check_flight)
ALIKE = 0.20


@pytest.fixture(scope="module")
def table_spec(tmp_path_factory):
    """The default vehicle with the synthetic sheets as the T200's pwm_table, thrusters 1, 4
    and 6 reversed (not generated: the pulse and thrust functions need only the spec)."""
    folder = tmp_path_factory.mktemp("table_spec")
    for file, volts in zip(TABLE_FILES, (12.0, 16.0)):
        write_sheet(folder / file, volts)
    data = copy.deepcopy(load_spec().data)
    data["thrust_models"]["T200"]["pwm_table"] = list(TABLE_FILES)
    for i, t in enumerate(data["thrusters"]):
        t.update(thrust_min=-TABLE_LIMIT, thrust_max=TABLE_LIMIT, reversed=i in (1, 4, 6))
    return parse_spec(data, folder / "bh_table.toml")


def escs(spec, tables, voltage):
    """The simulated vehicle's ESCs at ``voltage``, armed."""
    out = [Esc(p, table, t.model, voltage) for p, table, t in
           zip(spec.pwm, tables, spec.thrusters)]
    for esc in out:
        esc.armed = True
    return out


def delivered(spec, tables, f, bridge_voltage, vehicle_escs):
    """(pulses, thrust [N] per thruster, saturated): the bridge's pulses of the thrusts f at its
    voltage, what the simulated vehicle's ESCs make of them, through the plant's curve."""
    pulses, saturated, _ = outputs_to_pwm(np.zeros(len(f)), f, spec.pwm, tables, bridge_voltage)
    got = [t.model.thrust(esc.command(pulse, 0.0))
           for pulse, esc, t in zip(pulses, vehicle_escs, spec.thrusters)]
    return pulses, np.array(got), saturated


@pytest.mark.parametrize("V", VOLTAGES, ids=[f"{v:g}V" for v in VOLTAGES])
def test_the_vehicle_delivers_the_requested_thrust(table_spec, V):
    """Every thruster (three of them reversed) asked for 2,001 thrusts across its limits: the
    thrust the vehicle gives is the request within step_bound(V)/2 (the plant's curve turns the
    table's thrust into a command within 1e-6 N), never saturated within the limits."""
    tables = spec_tables(table_spec)
    table = tables[0]
    assert all(t is table for t in tables)        # one table per model, shared
    bound = table.step_bound(V) / 2 + 1e-6
    worst, vehicle = 0.0, escs(table_spec, tables, V)
    for f in np.linspace(-TABLE_LIMIT, TABLE_LIMIT, 2001):
        request = np.full(8, f)
        pulses, got, saturated = delivered(table_spec, tables, request, V, vehicle)
        assert saturated == 0
        worst = max(worst, float(np.max(np.abs(got - request))))
    print(f"\n{V:g} V: worst |delivered - requested| {worst:.4f} N, bound {bound:.4f} N "
          f"(table.bound / 2 = {table.bound / 2:.4f} N)")
    assert worst <= bound
    assert worst > 0.5 * bound        # the bound is met, not loose (whole-µs pulses)


def test_a_reversed_thruster_is_sent_its_own_reverse(table_spec):
    """Reversed thrusters push along -d for their own forward: +20 N along d is the table's
    -20 N (below neutral), not the mirror of +20 N's pulse (the sheets are not symmetric)."""
    tables = spec_tables(table_spec)
    pulses, got, _ = delivered(table_spec, tables, np.full(8, 20.0), 14.0,
                               escs(table_spec, tables, 14.0))
    assert np.all(np.abs(got - 20.0) <= tables[0].step_bound(14.0) / 2 + 1e-6)
    assert pulses[1] < 1500 < pulses[0] and pulses[1] != 3000 - pulses[0]
    assert pulses[1] == int(tables[0].pwm_for(-20.0, 14.0).pwm)


def test_the_voltage_matters(table_spec):
    """The pulse of 14 V delivered at 12 V misses by far more than the bound: the bridge must
    follow BATTERY_STATUS (a check that the tests above can tell a wrong voltage)."""
    tables = spec_tables(table_spec)
    _, got, _ = delivered(table_spec, tables, np.full(8, 20.0), 14.0,
                          escs(table_spec, tables, 12.0))
    assert np.all(np.abs(got - 20.0) > 10 * tables[0].bound)
    assert nominal_voltage(tables) == 14.0 and nominal_voltage([None]) is None


# --- through MAVLink: two processes, the table folder -----------------------------------------

@pytest.fixture(scope="module")
def gen(tmp_path_factory):
    return fly_folder(tmp_path_factory.mktemp("fly_table"), "bh_table", table=True)


def fly_at(tmp_path, gen, voltage: float, duration: float) -> dict:
    """The mission flown with the vehicle at ``voltage``: the bridge's summary, its CSV rows and
    the vehicle's log rows."""
    from codegen.sim.mission import MISSION
    flight = Flight(tmp_path, gen)
    current = ",".join(f"{v:g}" for v in MISSION["current"])
    try:
        flight.start_vehicle("--current", current, "--voltage", voltage, duration=duration + 60)
        flight.start_bridge("--param-error", MISSION["param_error"], duration=duration)
        assert flight.wait_bridge(duration + 120) == 0, flight.output("bridge")
    finally:
        flight.close()
    return {"summary": flight.summary(), "bridge": read_csv(flight.bridge_csv),
            "vehicle": read_csv(flight.vehicle_log), "output": flight.output("bridge")}


def matched_misses(run, names, voltage: float) -> np.ndarray:
    """|thrust the vehicle applied - thrust the allocation asked| [N], per thruster, at every
    vehicle tick whose servo pulses are those of exactly one clean bridge tick read at
    ``voltage`` (the two logs share no clock; a pulse vector names its tick)."""
    requests: dict = {}
    for r in run["bridge"]:
        if int(r["reasons"]) == 0 and r["voltage"] and float(r["voltage"]) == voltage:
            key = tuple(int(r[f"pwm_{n}"]) for n in names)
            requests.setdefault(key, []).append([float(r[f"f_{n}"]) for n in names])
    channels = [k for k in run["vehicle"][0] if k.startswith("servo")]
    misses = []
    for r in run["vehicle"]:
        key = tuple(int(r[c]) for c in channels)
        if len(requests.get(key, ())) == 1 and int(r["escs_armed"]) == 255:
            got = np.array([float(r[f"f_{n}"]) for n in names])
            misses.append(np.abs(got - requests[key][0]))
    return np.array(misses)


def check_flight(run, gen, voltage: float) -> dict:
    """The figures of one flight and the checks every flight passes."""
    s = run["summary"]
    names = [k[4:] for k in run["bridge"][0] if k.startswith("pwm_")]
    assert s["trips"] <= 0.01 * s["ticks"], s["reasons"]   # a starved process trips, rarely
    assert s["voltage"] == voltage and s["table_ticks"] == {"saturated": 0, "voltage_clamped": 0}
    assert "the tables' at 14 V, the middle of the maker's sheets" in run["output"]
    assert f"BATTERY_STATUS says {voltage:g} V" in run["output"]
    misses = matched_misses(run, names, voltage)
    table = spec_tables(load_spec(gen / "spec.toml"))[0]
    bound = table.step_bound(voltage) / 2 + 1e-4          # the logs' 5 decimals of a newton
    assert len(misses) >= 100, len(misses)
    assert misses.max() <= bound, (misses.max(), bound)
    return {"rms": s["rms"], "worst_miss": float(misses.max()), "bound": bound,
            "matched": len(misses), "trips": s["trips"]}


@pytest.mark.parametrize("duration", [15.0, 120.0], ids=["15s", "120s"])
def test_the_mission_at_12_and_16_volts_tracks_alike(tmp_path_factory, gen, duration):
    """The vehicle at 12 V and at 16 V (40 % more thrust per pulse at full forward): the thrust
    it applies is what the allocation asked within the bound at each voltage, matched tick by
    tick through MAVLink, and RMS ||e|| at 12 V and 16 V within ALIKE of each other."""
    assert (gen / TABLE_FILES[0]).is_file()       # the folder holds its copy of the tables
    fig = {}
    for voltage in (12.0, 16.0):
        run = fly_at(tmp_path_factory.mktemp(f"at{voltage:g}V"), gen, voltage, duration)
        fig[voltage] = check_flight(run, gen, voltage)
    print(f"\nmission {duration:g} s through MAVLink with the maker's tables: {fig}")
    rms12, rms16 = fig[12.0]["rms"], fig[16.0]["rms"]
    assert abs(rms12 - rms16) <= ALIKE * min(rms12, rms16), fig


def test_a_sheet_without_reverse_thrust_stops_the_start(table_spec, tmp_path):
    """The fit's own rule (thrust of both signs) is checked when the fly commands read the
    tables: one ThrustTableError (exit status 2) naming the field."""
    from codegen.errors import InputError
    from thrust_table_data import PWM, raw_kgf
    force = np.where(PWM < 1500, 0.0, raw_kgf(12.0))
    write_sheet(tmp_path / "t200_12V.csv", 12.0, force=force)
    write_sheet(tmp_path / "t200_16V.csv", 16.0)
    spec = parse_spec(copy.deepcopy(table_spec.data), tmp_path / "v.toml")
    with pytest.raises(InputError) as info:
        spec_tables(spec)
    assert str(info.value).startswith("thrust_models.T200.pwm_table: ")
    assert "the fit gives no reverse thrust" in str(info.value)
    assert info.value.exit_code == 2
