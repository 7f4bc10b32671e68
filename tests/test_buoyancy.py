"""Impossible is an error, not a warning: a vehicle its thrusters cannot hold at depth is refused
by `uvac check` (and so by generate and every command after it); the SIL plant has a sea
surface (a run stops, named, when the vehicle rises above it); run health names each fault
kind it counts."""

from __future__ import annotations

import tomllib

import numpy as np
import pytest

from codegen import spec as specmod
from codegen.cli.main import main
from codegen.facts import FLAGS
from codegen.sim.health import run_health
from codegen.sim.results import SimResult
from codegen.sim.simulator import SCENARIOS, SimConfig, Simulator
from codegen.spec import dump_toml


def _floating(tmp_path, extra_volume: float):
    """The default vehicle with more displaced volume [m^3]: B - W = rho g extra_volume."""
    data = tomllib.loads(specmod.resolve(specmod.DEFAULT_VEHICLE).read_text())
    data["restoring"]["volume"] += extra_volume
    path = tmp_path / "floating.toml"
    path.write_text(dump_toml(data))
    return path


def test_a_vehicle_that_cannot_dive_is_refused(tmp_path, capsys):
    """12,380 N of buoyancy above the weight against 122 N of vertical thrust: check and
    generate exit 2, saying the vehicle cannot hold depth; nothing is generated."""
    path = _floating(tmp_path, 1.2606)      # rho g dV = 1000 * 9.82 * 1.2606 = 12,379 N
    assert main(["check", str(path)]) == 2
    err = capsys.readouterr().err
    assert "cannot hold depth" in err and "T5" in err and "W - B = -12" in err
    assert main(["generate", str(path), "-o", str(tmp_path / "gen")]) == 2
    assert "cannot hold depth" in capsys.readouterr().err
    assert not (tmp_path / "gen").exists()


def test_a_vehicle_that_can_just_hold_is_accepted(tmp_path, capsys):
    """Most of the vertical authority taken by buoyancy: a warning, not an error."""
    path = _floating(tmp_path, 90.0 / 9820.0)   # B - W = 89 N of 122 N
    assert main(["check", str(path)]) == 0
    assert "vertical authority" in capsys.readouterr().err


@pytest.mark.parametrize("engine", ["c", "python"])
def test_the_plant_stops_at_the_sea_surface(default_dir, engine):
    """A lift the thrusters cannot hold down (an external 2 kN upwards, a lost ballast weight):
    the station run rises from 2 m and stops at the surface, named; no logged pose is above it."""
    sim = Simulator(default_dir)
    r = sim.run(SCENARIOS["station"], SimConfig(duration=30.0, external=[0, 0, -2000.0, 0, 0, 0]),
                engine)
    assert r.stopped == "SURFACED"
    z = r.stacked("eta")[:, 2]
    assert z.min() >= 0 and z[-1] < 0.1 and r.t[-1] < 29.0
    warnings = run_health(r, sim.control).warnings
    assert any("stopped at t =" in w and "above the sea surface" in w for w in warnings), warnings


def test_the_continuous_law_stops_at_the_sea_surface(default_dir):
    sim = Simulator(default_dir)
    r = sim.run(SCENARIOS["station"], SimConfig(duration=30.0, control_period=0.0,
                                                external=[0, 0, -2000.0, 0, 0, 0]))
    assert r.stopped == "SURFACED" and r.stacked("eta")[:, 2].min() >= 0


def test_health_names_each_fault_kind(default_dir):
    sim = Simulator(default_dir)
    r = sim.run(SCENARIOS["station"], SimConfig(duration=1.0))
    flags = np.zeros(len(r.t), dtype=int)
    flags[3:7] = FLAGS["FAULT_RANGE"][0]
    flags[9] = FLAGS["FAULT_INPUT"][0] | FLAGS["FAULT_RANGE"][0]
    faulted = SimResult(dict(r.columns, flags=flags.astype(float)), r.adapted, r.thrusters)
    [line] = [w for w in run_health(faulted, sim.control).warnings if "faulted" in w]
    assert line.startswith("5 tick(s) faulted (safe output): ")
    assert "INPUT 1 (eta or nu has NaN/Inf)" in line
    assert "RANGE 5 (a position or speed beyond the configured limits" in line
