"""The ctypes loader refuses a library that disagrees with its manifest."""

from __future__ import annotations

import json
import shutil
import tomllib

import numpy as np
import pytest

from codegen.bindings.clib import CLibError, Library


@pytest.fixture
def copy_of_default(default_dir, tmp_path):
    dst = tmp_path / default_dir.name
    shutil.copytree(default_dir, dst, ignore=shutil.ignore_patterns("build"))
    return dst


def test_real_size_mismatch_is_refused(copy_of_default):
    man_path = copy_of_default / "manifest.json"
    man = json.loads(man_path.read_text())
    man["precisions"]["double"]["real_size"] = 4
    man_path.write_text(json.dumps(man))
    with pytest.raises(CLibError, match="real_size"):
        Library(copy_of_default, "double")


def test_theta_count_mismatch_is_refused(copy_of_default):
    man_path = copy_of_default / "manifest.json"
    man = json.loads(man_path.read_text())
    man["theta"] = man["theta"][:-1]
    man_path.write_text(json.dumps(man))
    with pytest.raises(CLibError, match="n_theta"):
        Library(copy_of_default, "double")


def test_missing_manifest(tmp_path):
    with pytest.raises(CLibError, match="uvac generate"):
        Library(tmp_path, "double")


def test_call_checks_inputs(libraries):
    from codegen.spec import DEFAULT_VEHICLE
    lib = libraries(DEFAULT_VEHICLE)
    with pytest.raises(CLibError, match="required"):
        lib.call("restoring")
    with pytest.raises(CLibError, match="6 elements"):
        lib.call("restoring", eta=np.zeros(5))
    with pytest.raises(CLibError, match="not in the manifest"):
        lib.call("nope")


def test_nominal_theta_matches_manifest(libraries):
    from codegen.spec import DEFAULT_VEHICLE
    lib = libraries(DEFAULT_VEHICLE)
    want = np.array([p["nominal"] for p in lib.manifest["theta"]])
    np.testing.assert_array_equal(lib.theta_nominal, want)


def test_null_inputs_read_as_their_defaults(libraries):
    """The wrappers substitute zeros (or the nominal values) for a NULL input: the generated
    CasADi code reads every input element without a NULL test of its own."""
    from codegen.spec import DEFAULT_VEHICLE
    lib = libraries(DEFAULT_VEHICLE)
    eta = np.array([1.0, -2.0, 3.0, 0.2, -0.3, 1.1])
    x_r = eta + 0.1
    nominal = np.array([p["nominal"] for p in lib.manifest["control"]["theta_b"]])
    given = lib.call("control_step", eta=eta, nu=np.zeros(6), x_r=x_r, xr_dot=np.zeros(6),
                     xr_ddot=np.zeros(6), theta_hat=nominal)
    defaulted = lib.call("control_step", eta=eta, x_r=x_r)
    assert given.keys() == defaulted.keys()
    for k in given:
        np.testing.assert_array_equal(given[k], defaulted[k], err_msg=k)
    assert np.abs(given["tau"]).max() > 0


def test_a_folder_rebuilt_in_the_same_process_is_loaded_anew(tmp_path):
    """Regenerate a folder for a heavier vehicle and rebuild it: the process that loaded the
    first build calls the second (dlopen alone would hand back the first by its name)."""
    from codegen import spec as specmod
    from codegen.spec import dump_toml
    from codegen.verify.generation import generate
    data = tomllib.loads(specmod.resolve("bluerov2").read_text())
    folder = tmp_path / "v"
    m, volume = data["rigid_body"]["mass"], data["restoring"]["volume"]
    M11 = []
    for k in (1, 2):    # twice the mass and the volume (still neutral enough to hold depth)
        data["rigid_body"]["mass"], data["restoring"]["volume"] = k * m, k * volume
        (tmp_path / "v.toml").write_text(dump_toml(data))
        generate(specmod.load_spec(tmp_path / "v.toml"), folder)
        M11.append(float(np.ravel(Library(folder, "double").call("mass_matrix")["M"])[0]))
    assert M11[1] - M11[0] == pytest.approx(m)   # M_RB,11 = m: the new build answers
