"""The bias group: a constant force (NED) and moment (body) adapted inside the paper's proof.

The identities are in tests/test_theorems.py and tests/test_oracle_control.py; here: the spec
rules, the box from the thrust authority (against the oracle's own allocation), and what it buys
in a current: station keeping without the offset the parameters alone leave.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from codegen import spec as specmod
from codegen.control.law import ControlModel
from codegen.export.pipeline import render, write_files
from codegen.oracle.setup import bias_half_widths
from codegen.oracle.vehicle import read_vehicle
from codegen.sim.simulator import SCENARIOS, SimConfig, Simulator
from codegen.spec import SpecError

DEFAULT = specmod.DEFAULT_VEHICLE
BIAS = ("b_north", "b_east", "b_down", "b_K", "b_M", "b_N")


def _spec_text(adapt: str, extra: str = "") -> str:
    text = specmod.resolve(DEFAULT).read_text()
    old = 'adapt = ["mass", "damping", "restoring", "bias"]'
    assert old in text
    return text.replace(old, f"adapt = {adapt}\n{extra}")


def _auv30_with_bias(tmp_path):
    """The 30 kg AUV of the tests (surge and sway authority differ, pitch not controlled)."""
    text = (Path(__file__).parent / "vehicles" / "auv30_six.toml").read_text()
    old = 'adapt = ["mass", "damping", "restoring"]'
    assert old in text
    path = tmp_path / "auv30_bias.toml"
    path.write_text(text.replace(old, 'adapt = ["mass", "damping", "restoring", "bias"]'))
    return path


@pytest.mark.parametrize("which", ["default", "auv30"])
def test_the_bias_comes_last_with_a_box_the_thrusters_can_cancel(tmp_path, which):
    path = specmod.resolve(DEFAULT) if which == "default" else _auv30_with_bias(tmp_path)
    cm = ControlModel(specmod.load_spec(path))
    assert cm.base.names[-6:] == BIAS and cm.base.groups[-6:] == ("bias",) * 6
    assert np.all(cm.base.P[-6:] == 0) and np.all(cm.theta_b_nominal[-6:] == 0)
    # the oracle's own allocation (KKT solve) gives the same half-widths
    want = bias_half_widths(read_vehicle(path))
    np.testing.assert_allclose(cm.upper[-6:], want, rtol=1e-9)
    np.testing.assert_allclose(cm.lower[-6:], -want, rtol=1e-9)
    np.testing.assert_allclose(cm.scale[-6:], want, rtol=1e-9)
    assert want[0] == want[1]
    # roll and pitch: the restoring group (adapted in both) models their constant moments;
    # auv30 does not control pitch either
    assert want[3] == want[4] == 0 and np.all(cm.gamma[-3:-1] == 0)
    assert np.all(np.delete(want, [3, 4]) > 0) and np.all(np.delete(cm.gamma[-6:], [3, 4]) > 0)


def test_roll_and_pitch_biases_adapt_when_the_restoring_terms_do_not(tmp_path):
    path = tmp_path / "no_restoring.toml"
    path.write_text(_spec_text('["mass", "damping", "bias"]'))
    cm = ControlModel(specmod.load_spec(path))
    want = bias_half_widths(read_vehicle(path))
    np.testing.assert_allclose(cm.upper[-6:], want, rtol=1e-9)
    assert np.all(want > 0) and np.all(cm.gamma[-6:] > 0)


@pytest.mark.parametrize("adapt,extra,field", [
    ('["mass", "damping"]', "bounds = { b_north = [-5.0, 5.0] }", "control.bounds.b_north"),
    ('["mass", "bias", "bias"]', "", "control.adapt"),
    ('["mass", "bais"]', "", "control.adapt"),
], ids=["bias-bound-without-bias", "duplicate", "misspelt"])
def test_bad_bias_settings_name_the_field(tmp_path, adapt, extra, field):
    path = tmp_path / "v.toml"
    path.write_text(_spec_text(adapt, extra).replace("bounds_percent = 50.0", "bounds_percent = 50.0"))
    with pytest.raises(SpecError) as exc:
        ControlModel(specmod.load_spec(path))
    assert field in str(exc.value)


def test_user_bias_bounds_replace_the_authority_box(tmp_path):
    path = tmp_path / "v.toml"
    text = _spec_text('["mass", "damping", "restoring", "bias"]')
    text = text.replace("bounds_percent = 50.0", "bounds_percent = 50.0\nbounds = { b_down = [-3.0, 4.0] }")
    path.write_text(text)
    cm = ControlModel(specmod.load_spec(path))
    k = cm.base.names.index("b_down")
    assert (cm.lower[k], cm.upper[k]) == (-3.0, 4.0)


@pytest.fixture(scope="module")
def without_bias(tmp_path_factory):
    root = tmp_path_factory.mktemp("nobias")
    path = root / "bluerov2_heavy.toml"
    path.write_text(_spec_text('["mass", "damping", "restoring"]'))
    spec = specmod.load_spec(path)
    write_files(render(spec), root / "gen")
    return root / "gen"


def _station_offset(gen_dir) -> float:
    cfg = SimConfig(duration=120.0, adaptive=True, param_error=0.3, current=np.array([0.2, 0.0, 0.0]))
    r = Simulator(gen_dir).run(SCENARIOS["station"], cfg, engine="c")
    return float(np.linalg.norm(r.stacked("e")[r.t >= 100.0, :3], axis=1).max())


def test_station_keeping_in_a_current_settles_without_offset(default_dir, without_bias):
    """0.2 m/s current, 30 % parameter error: the bias takes the offset the parameters leave."""
    with_b, without = _station_offset(default_dir), _station_offset(without_bias)
    print(f"station keeping, last 20 s: max |e_pos| {with_b:.2e} m with the bias, {without:.3f} m without")
    assert with_b <= 1e-3
    assert without > 0.05
