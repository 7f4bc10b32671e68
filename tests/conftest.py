"""Shared fixtures: freshly generated and compiled code for each shipped vehicle."""

from __future__ import annotations

import os
import shutil

# One BLAS thread, set before numpy loads: the suite's matrices are small, and on the 2-core
# machine OpenBLAS's threads only contend, worst in the process pools forked after them
# (tests/spec_space.py: a 240 x 47 SVD took 50 ms instead of 0.3 ms, and two drawn specs 756 s
# each instead of 7 s, in one `make test`).
os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")

import pytest

from codegen import spec as specmod
from codegen.bindings.clib import Library
from codegen.verify.generation import generate

VEHICLES = specmod.shipped_vehicles()

# What `make test` leaves to `make test-slow` (CI runs both): the heaviest witness builds, and
# the repeats of a check over the vehicles beyond the default one, which `make test` still runs
# for the default vehicle. Together about half of the suite's time (~10 of ~19 min on the
# 2-core machine). Prefixes of node ids below tests/.
SLOW = (
    "test_identify.py::test_a_flight_through_mavlink",        # 300 s through MAVLink, real time
    "test_identify.py::test_identified_controller_flies",     # two folders generated, 3 missions
    "test_fixed_point.py::",                                  # the fixed-point Eigen program
    "test_hil.py::test_the_whole_120_s_mission",              # two 120 s HIL flights (4 min)
    "test_eigen.py::test_command_inversion_accuracy",         # bisection over the thrust range
    "test_eigen.py::test_build_is_cached_and_sizes_match",    # two clean harness builds
    "test_eigen.py::test_projection_and_full_damping_equal_c_loop",  # two extra vehicles
    "test_eigen.py::test_a_harness_rebuilt_with_more_scalars_is_loaded_anew",  # two builds
    "test_sanitizers.py::test_asan_ubsan_clean[bluerov2-",
    "test_sanitizers.py::test_asan_ubsan_clean[bluerov2_heavy_wu2018-",
    "test_sanitizers.py::test_asan_ubsan_clean[bluerov2_heavy-float]",
    "test_targets.py::test_pil_matches_host[bluerov2-",
    "test_targets.py::test_pil_matches_host[bluerov2_heavy_wu2018-",
    "test_targets.py::test_pil_comparison_catches_a_perturbed_output",
    "test_targets.py::test_report",
    "test_operator.py::test_the_shipped_default_missions_are_healthy[bluerov2]",
    "test_operator.py::test_the_shipped_default_missions_are_healthy[bluerov2_heavy_wu2018]",
    "test_operator.py::test_the_auv30_mission_is_flagged_and_strict_fails",
    "test_variety.py::",                                      # two extra specs, generated and flown
    "test_diff.py::test_golden_prints_the_verdict_when_bytes_differ",
    "test_compare.py::test_compare_command_short_run",
    "test_compare.py::test_the_integral_removes_a_constant_offset[FossenPID",
    "test_oracle_control.py::test_bias_in_the_plant_along_a_continuous_run[r0.3",
    "test_eigen.py::test_double_equals_c_loop_tick_by_tick[bluerov2-",
    "test_eigen.py::test_double_equals_c_loop_tick_by_tick[bluerov2_heavy_wu2018-",
    # the two other shipped vehicles' harness builds (~40 s each); the default vehicle's stay
    "test_eigen.py::test_fault_injection_same_as_c_loop[bluerov2-",
    "test_eigen.py::test_fault_injection_same_as_c_loop[bluerov2_heavy_wu2018-",
    "test_eigen.py::test_range_recorder_finite_for_all_signals[bluerov2]",
    "test_eigen.py::test_range_recorder_finite_for_all_signals[bluerov2_heavy_wu2018]",
    "test_generated_c.py::test_float_build_uses_float_maths_only[bluerov2]",
    "test_generated_c.py::test_float_build_uses_float_maths_only[bluerov2_heavy_wu2018]",
    "test_generated_c.py::test_compiles_with_strict_flags[bluerov2_heavy_wu2018-",
    "test_verify.py::test_generated_c_matches_oracle[bluerov2]",
    "test_verify.py::test_generated_c_matches_oracle[bluerov2_heavy_wu2018]",
    "test_loop.py::test_c_loop_equals_oracle_tick_by_tick[bluerov2-",
    "test_loop.py::test_c_loop_equals_oracle_tick_by_tick[bluerov2_heavy_wu2018-",
    "test_golden.py::test_generation_is_deterministic_across_processes",  # two fresh processes
    "test_targets.py::test_pil_comparison_catches_a_wrong_flag",
    "test_check.py::test_make_check_passes_on_a_copy_outside_the_repository[clang",
    "test_quaternion_sim.py::",                               # 75-240 s flights, ~1 min
    "test_spec_space.py::test_drawn_specs_fly[odd]",          # half of the 25 drawn specs, ~1 min
    "test_eigen_verify.py::test_eigen_verification_of_a_quaternion_folder",  # a harness build
    "test_targets.py::test_pil_matches_host_in_quaternion_attitude[cortex-m7]",
    "test_selftest_literals.py::test_every_corrupted_literal_fails_make_check",  # ~300 builds
    "test_fly_mission.py::test_mission_through_mavlink_tracks_like_the_sil[120s]",  # 2.5 min, real time
    "test_fly_thrust.py::test_the_mission_at_12_and_16_volts_tracks_alike[120s]",  # 2 x 2.3 min
    # to keep `make test` near 10 min: the second instance of a check whose first stays, or a
    # long flight the fast slice covers otherwise
    "test_spec_space.py::test_the_explicit_cases_fly",        # 8 vehicles (the 25 drawn stay)
    "test_selftest_literals.py::test_a_sample_of_corrupted_literals_fails_make_check",  # subset of the above
    "test_targets.py::test_pil_matches_host_in_quaternion_attitude[cortex-m4f]",
    "test_compare.py::test_the_integral_removes_a_constant_offset[ArduSub",
    "test_check.py::test_make_check_passes_on_a_copy_outside_the_repository[gcc",
    "test_sim.py::test_theorem2_along_a_simulation[projection]",
    "test_targets.py::test_pil_matches_host[bluerov2_heavy-cortex-m7]",
    "test_bias.py::test_station_keeping_in_a_current_settles_without_offset",
    "test_longrun.py::test_projection_prevents_the_drift_of_the_pure_law",
    # the second instance of a drill or a flight through MAVLink (real time, two processes)
    "test_fly_drills.py::test_a_signal_gives_neutral_then_restores_the_functions[SIGTERM]",
    "test_fly_drills.py::test_a_bad_message_is_neutral_on_its_tick_only[repeated-timestamp]",
    "test_fly_drills.py::test_a_bad_message_is_neutral_on_its_tick_only[out-of-order]",
    "test_fly_mission.py::test_a_quaternion_folder_flies_through_mavlink",
    "test_fly_thrust.py::test_the_mission_at_12_and_16_volts_tracks_alike[15s]",
    "test_fly_drills.py::test_overrides_from_a_wrong_system_are_ignored_and_reported",  # 20 s; the rule: test_fly_vehicle
    "test_fly_drills.py::test_disarm_mid_mission_is_neutral",  # 15 s; the reason: test_fly_supervisor
    # the failure's four missions side by side, and every single failure of three vehicles
    # against the oracle (the recovery, the lost DOF and the witness's failures stay)
    "test_failure.py::test_mission_side_by_side_with_a_failure",
    "test_allocation_qp.py::test_every_single_failure_reports_the_oracles_lost_dofs",
)


def pytest_collection_modifyitems(config, items):
    for item in items:
        if item.nodeid.split("/")[-1].startswith(SLOW):
            item.add_marker(pytest.mark.slow)


@pytest.fixture(scope="session")
def generated_dirs(tmp_path_factory):
    """{vehicle: folder} regenerated from the shipped specs into a temporary folder, once (with
    the oracle's reference vectors, as `uvac generate` writes it)."""
    root = tmp_path_factory.mktemp("generated")
    dirs = {}
    for name in VEHICLES:
        spec = specmod.load_spec(name)
        generate(spec, root / spec.name)
        dirs[name] = root / spec.name
    return dirs


def quaternion_spec_text() -> str:
    """The default vehicle with ``[control] attitude = "quaternion"``, named bh_quat."""
    text = specmod.resolve(specmod.DEFAULT_VEHICLE).read_text()
    assert "\nprojection = true" in text and f'name = "{specmod.DEFAULT_VEHICLE}"' in text
    return text.replace("\nprojection = true", '\nattitude = "quaternion"\nprojection = true', 1) \
        .replace(f'name = "{specmod.DEFAULT_VEHICLE}"', 'name = "bh_quat"', 1)


@pytest.fixture(scope="session")
def quaternion_dir(tmp_path_factory):
    """The generated folder of the default vehicle in quaternion attitude (once per session)."""
    root = tmp_path_factory.mktemp("quaternion")
    path = root / "bh_quat.toml"
    path.write_text(quaternion_spec_text())
    generate(specmod.load_spec(path), root / "bh_quat")
    return root / "bh_quat"


@pytest.fixture(scope="session")
def libraries(generated_dirs):
    """{(vehicle, precision): Library}, built with the generated Makefiles on first use."""
    cache = {}

    def get(vehicle, precision="double"):
        key = (vehicle, precision)
        if key not in cache:
            cache[key] = Library(generated_dirs[vehicle], precision)
        return cache[key]

    return get


@pytest.fixture(params=VEHICLES)
def vehicle(request):
    return request.param


@pytest.fixture
def default_dir(generated_dirs):
    return generated_dirs[specmod.DEFAULT_VEHICLE]


def have(tool: str) -> bool:
    return shutil.which(tool) is not None
