"""The generated C: compiles strictly, float means float maths, and the structural identities
of the model hold in the compiled code (verification ladder rung 2)."""

from __future__ import annotations

import re
import shutil
import subprocess

import numpy as np
import pytest

STRICT = ["-std=c99", "-Wall", "-Wextra", "-Werror", "-pedantic"]
DOUBLE_LIBM = {"sin", "cos", "tan", "asin", "acos", "atan", "atan2", "sinh", "cosh", "tanh", "exp",
               "log", "sqrt", "fabs", "pow", "fmin", "fmax", "floor", "ceil", "fmod", "sincos",
               "hypot", "copysign", "round", "expm1", "log1p"}


@pytest.mark.parametrize("precision", ["double", "float"])
def test_compiles_with_strict_flags(generated_dirs, vehicle, precision, tmp_path):
    src = generated_dirs[vehicle] / precision
    for c_file in sorted(src.glob("*.c")):
        cmd = ["gcc", *STRICT, "-Wdouble-promotion", "-Wfloat-conversion", "-O2", f"-I{src}", "-c", str(c_file),
               "-o", str(tmp_path / (c_file.stem + ".o"))]
        proc = subprocess.run(cmd, capture_output=True, text=True)
        assert proc.returncode == 0, f"{' '.join(cmd)}\n{proc.stderr}"


@pytest.mark.skipif(shutil.which("clang") is None, reason="clang not installed (Debian: clang)")
@pytest.mark.parametrize("precision", ["double", "float"])
def test_compiles_with_clang_strict_flags(generated_dirs, vehicle, precision):
    """clang's -Wfloat-conversion also rejects a real used as a truth value (CasADi's `a&&b`)."""
    src = generated_dirs[vehicle] / precision
    for c_file in sorted(src.glob("*.c")):
        cmd = ["clang", *STRICT, "-Wdouble-promotion", "-Wfloat-conversion", "-ffp-contract=off",
               "-fsyntax-only", f"-I{src}", str(c_file)]
        proc = subprocess.run(cmd, capture_output=True, text=True)
        assert proc.returncode == 0, f"{' '.join(cmd)}\n{proc.stderr[:3000]}"


def _undefined_symbols(obj) -> set[str]:
    out = subprocess.run(["nm", "-u", str(obj)], capture_output=True, text=True, check=True).stdout
    return {line.split()[-1].split("@")[0] for line in out.splitlines() if line.strip()}


def test_float_build_uses_float_maths_only(generated_dirs, vehicle, tmp_path):
    src = generated_dirs[vehicle] / "float"
    symbols = set()
    for c_file in src.glob("*.c"):
        obj = tmp_path / (c_file.stem + ".o")
        subprocess.run(["gcc", *STRICT, "-O2", f"-I{src}", "-c", str(c_file), "-o", str(obj)], check=True)
        symbols |= _undefined_symbols(obj)
    assert not symbols & DOUBLE_LIBM, f"double maths in the float build: {sorted(symbols & DOUBLE_LIBM)}"
    assert symbols & {"sinf", "cosf", "sincosf"}, f"expected float trig, got {sorted(symbols)}"
    # and the double build does use double maths (the check above can tell them apart)
    dsrc = generated_dirs[vehicle] / "double"
    obj = tmp_path / "double_model.o"
    subprocess.run(["gcc", *STRICT, "-O2", f"-I{dsrc}", "-c", str(next(dsrc.glob('*_model.c'))),
                    "-o", str(obj)], check=True)
    assert _undefined_symbols(obj) & DOUBLE_LIBM


def test_float_source_has_no_double_literals(generated_dirs, vehicle):
    code = (generated_dirs[vehicle] / "float" / f"{vehicle}_model.c").read_text()
    body = "\n".join(l for l in code.splitlines() if not l.lstrip().startswith(("#", "/*", "*")))
    literal = re.compile(r"(?<![\w.])(\d+\.\d*(?:[eE][+-]?\d+)?)(?![\w.F])")
    assert not literal.findall(body)


def test_symbols_are_prefixed(libraries, generated_dirs, vehicle):
    lib_path = libraries(vehicle).gen_dir / "build" / "double" / f"lib{vehicle}.so"
    out = subprocess.run(["nm", "-D", "--defined-only", str(lib_path)], capture_output=True,
                         text=True, check=True).stdout
    exported = [l.split()[-1] for l in out.splitlines() if l.split()[1] in ("T", "D", "R", "B")]
    assert exported
    assert all(s.startswith(vehicle + "_") or s.startswith("_") for s in exported), \
        [s for s in exported if not s.startswith(vehicle + "_")]


# --- structural identities in the compiled double code -------------------------------------

def _random_state(rng):
    eta = np.concatenate([rng.uniform(-10, 10, 3), rng.uniform(-np.pi, np.pi, 2) * [1, 0.45],
                          rng.uniform(-np.pi, np.pi, 1)])
    nu = rng.normal(0, 1, 6)
    return eta, nu


def test_mass_matrix_symmetric_positive_definite(libraries, vehicle):
    out = libraries(vehicle).call("mass_matrix")
    for name in ("M", "M_RB", "M_A"):
        np.testing.assert_array_equal(out[name], out[name].T, err_msg=name)
    assert np.linalg.eigvalsh(out["M"]).min() > 0
    assert np.linalg.eigvalsh(out["M_A"]).min() >= -1e-12 * np.abs(out["M_A"]).max()
    np.testing.assert_allclose(out["M"], out["M_RB"] + out["M_A"], rtol=0, atol=1e-14)


def test_coriolis_skew_symmetric(libraries, vehicle):
    lib, rng = libraries(vehicle), np.random.default_rng(1)
    for _ in range(50):
        _, nu = _random_state(rng)
        C = lib.call("coriolis", nu=nu)["C"]
        np.testing.assert_allclose(C + C.T, 0, atol=1e-13 * np.abs(C).max())
        assert abs(nu @ C @ nu) <= 1e-13 * np.abs(C).max() * (nu @ nu)


def test_J_times_J_inv_is_identity(libraries, vehicle):
    lib, rng = libraries(vehicle), np.random.default_rng(2)
    for _ in range(50):
        eta, nu = _random_state(rng)
        out = lib.call("kinematics", eta=eta, nu=nu)
        np.testing.assert_allclose(out["J"] @ out["J_inv"], np.eye(6), atol=1e-13)


def test_J_inv_dot_against_finite_differences(libraries, vehicle):
    lib, rng = libraries(vehicle), np.random.default_rng(3)
    h = 1e-6
    for _ in range(50):
        eta, nu = _random_state(rng)
        out = lib.call("kinematics", eta=eta, nu=nu)
        eta_dot = out["J"] @ nu
        plus = lib.call("kinematics", eta=eta + h * eta_dot)["J_inv"]
        minus = lib.call("kinematics", eta=eta - h * eta_dot)["J_inv"]
        fd = (plus - minus) / (2 * h)
        np.testing.assert_allclose(out["J_inv_dot"], fd, atol=1e-7 * max(1.0, np.abs(fd).max()))


@pytest.mark.parametrize("with_current", [False, True], ids=["still-water", "current"])
def test_forward_of_inverse_is_identity(libraries, vehicle, with_current):
    lib, rng = libraries(vehicle), np.random.default_rng(4)
    for _ in range(50):
        eta, nu = _random_state(rng)
        nu_dot = rng.normal(0, 1, 6)
        nu_c = np.r_[rng.normal(0, 0.5, 3), 0, 0, 0] if with_current else np.zeros(6)
        tau = lib.call("inverse_dynamics", eta=eta, nu=nu, nu_dot=nu_dot, nu_c=nu_c)["tau"]
        back = lib.call("forward_dynamics", eta=eta, nu=nu, tau=tau, nu_c=nu_c)["nu_dot"]
        np.testing.assert_allclose(back, nu_dot, atol=1e-10 * max(1.0, np.abs(tau).max()))


def test_restoring_at_rest_is_weight_minus_buoyancy(libraries, vehicle):
    from codegen import spec as specmod
    s = specmod.load_spec(vehicle)
    g = libraries(vehicle).call("restoring", eta=np.zeros(6))["g"]
    # upright: heave force W - B acts down (z positive) as -g_z, moments from CG/CB offsets
    np.testing.assert_allclose(g[2], -(s.W - s.B), rtol=1e-14)
    np.testing.assert_allclose(g[3], -(s.r_g[1] * s.W - s.r_b[1] * s.B), atol=1e-12)
    np.testing.assert_allclose(g[4], s.r_g[0] * s.W - s.r_b[0] * s.B, atol=1e-12)


def test_float_library_close_to_double(libraries, vehicle):
    rng = np.random.default_rng(5)
    eta, nu = _random_state(rng)
    tau = rng.normal(0, 20, 6)
    d = libraries(vehicle, "double").call("forward_dynamics", eta=eta, nu=nu, tau=tau)["nu_dot"]
    f = libraries(vehicle, "float").call("forward_dynamics", eta=eta, nu=nu, tau=tau)["nu_dot"]
    assert np.linalg.norm(f - d) <= 1e-5 * np.linalg.norm(d)
    assert not np.array_equal(f, d)  # it really is a float computation
