"""Planted bugs for the mutation check (``make mutate``, tests/mutation/run_mutants.py).

Each mutant is one small, plausible edit: ``old`` must occur exactly once in ``file`` (so the list
cannot silently go stale), ``tests`` are the pytest arguments of the tests that guard against it,
and ``verify`` says that ``uvac verify`` on a fresh generation must fail too. The golden-file test
is left out on purpose: it notices every change to generated text by construction, and the point
here is whether the *verification* notices.
"""

from __future__ import annotations

from dataclasses import dataclass


@dataclass(frozen=True)
class Mutant:
    name: str
    layer: str
    what: str
    file: str
    old: str
    new: str
    tests: tuple[str, ...]
    verify: bool = False


VERIFY = ("tests/test_verify.py", "-k", "matches_oracle")
LOOP = "tests/test_loop.py"

MUTANTS = (
    # --- the six of the issue -----------------------------------------------------------------
    Mutant("cg-cb-swapped", "model", "CG and CB swapped in the nominal restoring entries of theta",
           "codegen/model/parameters.py",
           "spec.r_g[k] * W - spec.r_b[k] * B)", "spec.r_b[k] * W - spec.r_g[k] * B)",
           VERIFY, verify=True),
    Mutant("t11-no-sqrt", "control", "t11 = r1 q1 (the square root of (13) dropped)",
           "codegen/control/gains.py",
           "t11 = float(np.sqrt(r1 * q1))", "t11 = float(r1 * q1)", VERIFY, verify=True),
    Mutant("restart-yaw-unwrapped", "control", "reference acceleration (the loop's restart) takes "
           "ssa(x_d[5]) instead of x_r[5] + ssa(x_d[5] - x_r[5])", "codegen/control/reference.py",
           "    x_d = ca.vertcat(x_d[0:5], x_r[5] + ssa(x_d[5] - x_r[5], ca))\n    return W * W",
           "    x_d = ca.vertcat(x_d[0:5], ssa(x_d[5], ca))\n    return W * W",
           (LOOP, "-k", "restart")),
    Mutant("nan-check-skips-nu5", "loop", "the NaN/Inf input check skips nu[5]",
           "c_runtime/src/uvac_loop.c", "!all_finite(m->nu, 6)", "!all_finite(m->nu, 5)",
           (LOOP, "-k", "every_input")),
    Mutant("allocation-weights-ignored", "allocation", "allocation weights ignored (W = I)",
           "codegen/control/allocation.py",
           "W_inv = np.diag(1.0 / np.asarray(spec.allocation_weights, float))",
           "W_inv = np.eye(len(spec.thrusters))",
           ("tests/test_variety.py", "-k", "verifies")),
    Mutant("float-build-double-sin", "export", "a leftover double sin() in the float build",
           "codegen/export/casadi_backend.py", '_MATH = ("sin", "cos", ', '_MATH = ("cos", ',
           ("tests/test_generated_c.py", "-k", "strict_flags")),
    # --- our own ------------------------------------------------------------------------------
    Mutant("parallel-axis-sign", "spec", "parallel-axis theorem with the wrong sign",
           "codegen/spec/tables.py", "I_co = I_cg - mass * _skew(r_g) @ _skew(r_g)",
           "I_co = I_cg + mass * _skew(r_g) @ _skew(r_g)",
           ("tests/test_variety.py", "-k", "verifies")),
    Mutant("coriolis-block-sign", "model", "one block of m2c with the wrong sign",
           "codegen/model/dynamics.py",
           "ca.horzcat(Z, -Smtrx(a)), ca.horzcat(-Smtrx(a), -Smtrx(b))",
           "ca.horzcat(Z, -Smtrx(a)), ca.horzcat(Smtrx(a), -Smtrx(b))", VERIFY),
    Mutant("damping-ignores-current", "model", "quadratic damping at nu instead of nu - nu_c",
           "codegen/model/dynamics.py", "return (ca.mtimes(C_RB, nu) + ca.mtimes(C_A, nu_r)\n"
           "            + ca.mtimes(damping(p, nu_r), nu_r)",
           "return (ca.mtimes(C_RB, nu) + ca.mtimes(C_A, nu_r)\n"
           "            + ca.mtimes(damping(p, nu), nu_r)", VERIFY),
    Mutant("adaptation-without-t11", "control", "adaptive law (27) without its t11 factor",
           "codegen/control/law.py", "rate = -self.gains.t11 * ca.DM(self.gamma)",
           "rate = -ca.DM(self.gamma)", VERIFY),
    Mutant("reference-half-period", "control", "reference model discretised for half the period",
           "codegen/control/reference.py", "for p in transition(omega, zeta, h))",
           "for p in transition(omega, zeta, h / 2))", VERIFY),
    Mutant("float-double-literals", "export", "float build keeps double literals",
           "codegen/export/casadi_backend.py",
           "line = _DOUBLE_LITERAL.sub(lambda m: float_literal(m.group(1)), line)",
           "line = _DOUBLE_LITERAL.sub(lambda m: m.group(1), line)",
           ("tests/test_generated_c.py", "-k", "strict_flags or double_literals")),
    Mutant("column-major-outputs", "export", "matrix outputs left column-major",
           "codegen/export/casadi_backend.py", "[ca.densify(o.T) for o in outs]",
           "[ca.densify(o) for o in outs]", VERIFY),
    Mutant("projection-clamp-missing", "loop", "projection: the lower clamp dropped",
           "c_runtime/src/uvac_loop.c",
           "t = t < UVAC_PREFIX(theta_b_lower)[i] ? UVAC_PREFIX(theta_b_lower)[i] : t;",
           "", ("tests/test_variety.py", "-k", "tick_by_tick")),
    Mutant("safe-hold-gives-zero", "loop", "SAFE_HOLD outputs zero thrust instead of the last",
           "c_runtime/src/uvac_loop.c", "out->f[i] = on ? st->f_last[i] : 0;",
           "out->f[i] = 0;", (LOOP, "-k", "fault_injection")),
    Mutant("euler-step-doubled", "loop", "adaptation Euler step of two periods",
           "c_runtime/src/uvac_loop.c", "uvac_real t = theta + UVAC_PERIOD * rate;",
           "uvac_real t = theta + 2 * UVAC_PERIOD * rate;", (LOOP, "-k", "tick_by_tick")),
    Mutant("saturation-ignores-min", "allocation", "saturation ignores the negative limits",
           "codegen/export/templates/allocation.c.j2",
           "if (f[i] < {{ prefix }}_thrust_min[i] && {{ prefix }}_thrust_min[i] / f[i] < s) s = "
           "{{ prefix }}_thrust_min[i] / f[i];", "",
           (LOOP, "-k", "saturation_keeps_limits")),
    Mutant("inversion-no-newton", "allocation", "thrust inversion without its Newton steps",
           "codegen/control/allocation.py",
           "            return InverseTable(model.name, float(f_lo), float(f_hi), n, slope, F, dF, steps,",
           "            return InverseTable(model.name, float(f_lo), float(f_hi), n, slope, F, dF, 0,",
           VERIFY),
    Mutant("eigen-restoring-pitch", "eigen", "the Eigen harness's pitch restoring moment with "
           "cos instead of sin", "c_runtime/eigen/uvac_tick.hpp",
           "Z * sth + X * cth * cphi, -X * cth * sphi", "Z * cth + X * cth * cphi, -X * cth * sphi",
           ("tests/test_eigen.py", "-k", "double_equals_c_loop")),
    Mutant("diagnostics-every-ignored", "loop", "V, L computed at every tick whatever "
           "diagnostics_every says", "c_runtime/src/uvac_loop.c",
           "diagnose = c->diagnostics_every > 0 && st->ticks", "diagnose = 1 || st->ticks",
           (LOOP, "-k", "diagnostics_every")),
    Mutant("diagnostics-rate-error-sign", "control", "the diagnostics' e_dot from sigma + T12 e",
           "codegen/control/law.py", "e_dot = (sigma - ca.DM(self.gains.T12) * e)",
           "e_dot = (sigma + ca.DM(self.gains.T12) * e)", VERIFY, verify=True),
    Mutant("bias-roll-pitch-adapted", "control", "roll and pitch biases adapted beside the "
           "restoring group", "codegen/control/bounds.py", "    if restoring_adapted:",
           "    if False:", ("tests/test_bias.py", "-k", "box")),
    # --- the quaternion variant -----------------------------------------------------------
    Mutant("quaternion-tolerance-ignored", "loop", "any finite quaternion accepted as unit "
           "(attitude = quaternion)", "c_runtime/src/uvac_loop.c",
           "return UVAC_FABS(n2 - UVAC_R(1.0)) <= UVAC_QUATERNION_TOLERANCE;", "return n2 == n2;",
           ("tests/test_quaternion_loop.py",)),
    Mutant("quaternion-sil-not-normalised", "sil", "the quaternion SIL plant's q not normalised "
           "after the RK4 step", "codegen/model/functions.py",
           "step[0] = ca.vertcat(step[0][0:3], step[0][3:7] / ca.norm_2(step[0][3:7]))",
           "step[0] = ca.vertcat(step[0][0:3], step[0][3:7])",
           ("tests/test_quaternion_sil.py", "-k", "plant_is or engines")),
    Mutant("eigen-quaternion-T-solve-sign", "eigen", "the Eigen quaternion tick's closed-form "
           "T_e^-1 with the cross product's sign flipped", "c_runtime/eigen/uvac_tick_quaternion.hpp",
           "const V3 x = eta * y - eps.cross(y)", "const V3 x = eta * y + eps.cross(y)",
           ("tests/test_eigen_quaternion.py", "-k", "double_equals")),
    # --- the lean tick and the overlapped pipeline ------------------------------------------
    Mutant("pitch-clear-too-wide", "loop", "the pitch check skips its cos up to "
           "pi/2 - margin + 0.01 (inside the margin)", "c_runtime/src/uvac_loop.c",
           "c->pitch_margin - UVAC_R(0.01);", "c->pitch_margin + UVAC_R(0.01);",
           (LOOP, "-k", "pitch_check")),
    Mutant("inversion-newton-from-wrong-guess", "allocation", "each thruster's Newton step "
           "starts from the first thruster's guess", "codegen/export/templates/allocation.c.j2",
           "newton_{{ t.cname }}(guess[{{ t.index }}], f[{{ t.index }}],",
           "newton_{{ t.cname }}(guess[0], f[{{ t.index }}],",
           (LOOP, "-k", "command_inversion_is_exact"), verify=True),
    Mutant("finite-check-odd-skipped", "loop", "the finiteness check skips every second value",
           "c_runtime/src/uvac_loop.c", "z1 += x[i + 1] - x[i + 1];", "z1 += 0;",
           (LOOP, "-k", "fault_injection or nan")),
    Mutant("estimate-remainder-skipped", "loop", "the odd last estimate keeps no Euler step",
           "c_runtime/src/uvac_loop.c",
           "for (; i < N_B; ++i) theta[i] = euler_projected(st->theta_hat[i], rate[i], i);",
           "for (; i < N_B; ++i) theta[i] = st->theta_hat[i];", (LOOP, "-k", "tick_by_tick")),
    Mutant("estimates-nan-unchecked", "loop", "a NaN estimate after the Euler step is committed",
           "c_runtime/src/uvac_loop.c", "if (!all_finite(theta, N_B)) rc = -1;", "",
           (LOOP, "-k", "nan_adaptation_rate")),
    Mutant("hermite-slope-sign", "allocation", "the Hermite guess with the far slope's sign "
           "flipped in its t^2 coefficient", "codegen/export/templates/allocation.c.j2",
           "3 * d - 2 * m0 - m1", "3 * d - 2 * m0 + m1", (LOOP, "-k", "command_inversion_is_exact"),
           verify=True),
    Mutant("unused-above-8-thrusters", "export", "an unused variable in the allocation of a "
           "vehicle with more than 8 thrusters (only an unusual spec shows it: -Werror)",
           "codegen/export/templates/allocation.c.j2",
           "int {{ prefix }}_allocate(const real *tau, real *f) {\n",
           "int {{ prefix }}_allocate(const real *tau, real *f) {\n"
           "{% if alloc.m > 8 %}  int spare;\n{% endif %}",
           ("tests/test_spec_space.py", "-k", "drawn_specs_fly")),
    # --- the SIL's realism (thruster dynamics, delay) and the bias regressor --------------------
    Mutant("sil-lag-end-thrust", "sil", "the rigid body sees the thrust at the end of the step, "
           "not its mean under the lag", "c_runtime/src/uvac_sil.c",
           "mean = target[i] + (f - target[i]) * decay / x;", "mean = f_new;",
           (LOOP, "-k", "engines_agree")),
    Mutant("sil-ramp-mean-end", "sil", "a rate-limited thrust's mean over the step taken at the "
           "ramp's end", "c_runtime/src/uvac_sil.c", "mean = f + step / 2;", "mean = f + step;",
           (LOOP, "-k", "engines_agree")),
    Mutant("sil-deadband-ignored", "sil", "the thrusters' deadband ignored",
           "c_runtime/src/uvac_sil.c", "if (UVAC_FABS(n[i]) < p->deadband[i]) target[i] = 0;", "",
           (LOOP, "-k", "engines_agree")),
    Mutant("sil-delay-one-short", "sil", "the measurement one tick younger than the delay",
           "c_runtime/src/uvac_sil.c", "long back = p->ticks < p->delay ? p->ticks : p->delay;",
           "long back = p->ticks < p->delay ? p->ticks : p->delay - (p->delay > 0);",
           (LOOP, "-k", "engines_agree")),
    Mutant("bias-force-not-rotated-back", "control", "the bias force enters the body through R "
           "instead of R^T", "codegen/control/law.py", "return ca.diagcat(err.R.T, ca.SX.eye(3))",
           "return ca.diagcat(err.R, ca.SX.eye(3))", VERIFY, verify=True),
    Mutant("stale-vectors-kept", "verify", "uvac verify writes the new code without deleting the "
           "old reference vectors first", "codegen/verify/generation.py",
           "(Path(gen_dir) / VECTORS_FILE).unlink(missing_ok=True)", "None",
           ("tests/test_cli.py", "-k", "stale_vectors")),
    Mutant("qp-multiplier-sign", "loop", "the box QP reads the multiplier of a bound with the "
           "wrong sign (frees the thrusters that should stay at their limit)",
           "c_runtime/src/uvac_loop.c", "lambda = active[i] < 0 ? grad : -grad;",
           "lambda = active[i] < 0 ? -grad : grad;",
           ("tests/test_allocation_qp.py", "-k", "witness and double")),
    Mutant("failed-box-ignored", "loop", "a failed thruster keeps its limits (the failure mask "
           "reaches the flags but not the allocation)", "c_runtime/src/uvac_loop.c",
           "lo[i] = off ? 0 : UVAC_PREFIX(thrust_min)[i];", "lo[i] = UVAC_PREFIX(thrust_min)[i];",
           ("tests/test_allocation_qp.py", "-k", "single_failure")),
    Mutant("windup-factor-ignored", "loop", "the adaptation integrates the full rate (27) on a "
           "tick the thrusters did not deliver (the anti_windup factor computed, never applied)",
           "c_runtime/src/uvac_loop.c", "for (i = 0; i < N_B; ++i) rate[i] *= k;",
           "for (i = 0; i < N_B; ++i) rate[i] *= 1;", ("tests/test_windup.py",)),
    Mutant("sil-failure-keeps-thrust", "sil", "the SIL plant reports a failed thruster but "
           "keeps giving its thrust (the plant's half of a failure missing)",
           "c_runtime/src/uvac_sil.c",
           "    if (p->failed >> i & 1u) target[i] = 0; /* a failed thruster gives no thrust (its lag decays) */",
           "", ("tests/test_failure.py", "-k", "silent")),
)
