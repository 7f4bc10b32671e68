# Two commands for a fresh machine: `make run` (main job) and `make test` (the tests).
# Both create the virtual environment and install what they need.

PYTHON ?= python3
VENV   := .venv
BIN    := $(VENV)/bin
STAMP  := $(VENV)/.installed
VEHICLE ?= bluerov2_heavy

# Debian packages some tests need (Eigen headers, ARM cross compiler, qemu, clang for the second
# host compiler, the aarch64 cross compiler and qemu-user for the companion computer's build,
# cmake for the folders' CMake routes and the STM32F405 firmware). `make test` installs them when
# it can (root + apt-get); otherwise those tests are skipped with the reason shown.
DEBS := libeigen3-dev gcc-arm-none-eabi libnewlib-arm-none-eabi qemu-system-arm clang \
        gcc-aarch64-linux-gnu libc6-dev-arm64-cross qemu-user cmake

.PHONY: run test test-slow golden verify verify-eigen report bench fuzz longrun mutate tune compare clean venv system-deps qp-witness fly-mission fly-table fly-bench identify-bench

venv: $(STAMP)

$(STAMP): pyproject.toml
	$(PYTHON) -m venv $(VENV)
	$(BIN)/pip install --quiet --upgrade pip
	$(BIN)/pip install --quiet -e '.[test]'
	touch $(STAMP)

## run: the main job: generate, build and verify the default vehicle, then fly the 120 s
## mission in C (adaptive and not) and write CSV, plot and summary into out/<vehicle>/
run: $(STAMP)
	$(BIN)/uvac generate $(VEHICLE)
	$(BIN)/uvac build $(VEHICLE)
	$(BIN)/uvac verify $(VEHICLE)
	$(BIN)/uvac mission $(VEHICLE)

## system-deps: install the Debian packages above if missing (no recommends)
system-deps:
	@missing=""; \
	if command -v dpkg >/dev/null 2>&1; then \
	  for p in $(DEBS); do dpkg -s $$p >/dev/null 2>&1 || missing="$$missing $$p"; done; \
	fi; \
	if [ -n "$$missing" ]; then \
	  if [ "$$(id -u)" = 0 ] && command -v apt-get >/dev/null 2>&1; then \
	    echo "installing Debian packages:$$missing (waiting up to 5 min for apt's lock)"; \
	    log=$$(mktemp); \
	    { apt-get -o DPkg::Lock::Timeout=300 update -qq \
	      && DEBIAN_FRONTEND=noninteractive apt-get -o DPkg::Lock::Timeout=300 install -y -qq \
	        --no-install-recommends $$missing; } >$$log 2>&1 \
	      || { tail -n 15 $$log; \
	           echo "NOTE: could not install$$missing (apt's last lines above); the tests that need them will be skipped"; }; \
	    rm -f $$log; \
	  else \
	    echo "NOTE: missing Debian packages:$$missing (needs root and apt-get); the tests that need them will be skipped"; \
	  fi; \
	fi

## test: the test suite without the tests marked slow (13 to 19 min on 2 cores: 1101 s for 1250 tests on a fresh clone, 782 s for 1234 the day before)
test: $(STAMP) system-deps
	$(BIN)/python -m pytest -m "not slow" --durations=10

## test-slow: the tests marked slow (tests/conftest.py SLOW): heaviest witnesses, other vehicles (25 to 40 min: 2338 s for 116 tests, 1493 s for 113 the day before)
test-slow: $(STAMP) system-deps
	$(BIN)/python -m pytest -m slow

## golden: regenerate generated/ for every shipped vehicle (the committed golden files)
golden: $(STAMP)
	$(BIN)/uvac golden --update

## verify: the long verification run of the default vehicle
verify: $(STAMP)
	$(BIN)/uvac verify $(VEHICLE) --samples 10000

## verify-eigen: C loop vs oracle vs Eigen<double|float|Q31.32|Q15.16> -> out/eigen-report.md
verify-eigen: $(STAMP) system-deps
	$(BIN)/uvac verify --eigen --all

## report: flash, RAM, stack and instructions per tick on Cortex-M4F / M7 (qemu) -> out/<vehicle>/report.md
report: $(STAMP) system-deps
	$(BIN)/uvac report $(VEHICLE)

## bench: the tick against CasADi, numpy and Pinocchio and the op-count floor -> out/bench/report.md
bench: $(STAMP) system-deps
	$(BIN)/pip install --quiet 'pin>=3'
	$(BIN)/python tests/bench/run_bench.py

## fly-mission: the full 120 s main mission through MAVLink (uvac fly against uvac sim-vehicle,
## two processes over UDP) against the SIL's, figures printed (docs/fly.md)
fly-mission: $(STAMP)
	$(BIN)/python -m pytest -q -s -p no:warnings "tests/test_fly_mission.py::test_mission_through_mavlink_tracks_like_the_sil[120s]"

## fly-table: the 120 s main mission through MAVLink with the maker's thrust tables, the
## simulated vehicle at 12 V and at 16 V, figures printed (docs/thrust-tables.md)
fly-table: $(STAMP)
	$(BIN)/python -m pytest -q -s -p no:warnings "tests/test_fly_thrust.py::test_the_mission_at_12_and_16_volts_tracks_alike[120s]"

## fly-bench: the bridge's tick-start jitter at 100 Hz with pytest runs beside it -> out/bench/fly_jitter.md
fly-bench: $(STAMP)
	$(BIN)/python tests/bench/fly_jitter.py

## identify-bench: identification end to end (a plant 30 % off, the excitation run, uvac identify, the missions, uvac diff, an hour of log timed) -> out/bench/identify.md
identify-bench: $(STAMP)
	$(BIN)/python tests/bench/identify_bench.py

## fuzz: 50,000 cases per property (model functions, step()), 20,000 spec mutations and 500
## drawn vehicles through the whole pipeline (tests/spec_space.py; about 1 h on 2 cores)
fuzz: $(STAMP) system-deps
	UVAC_FUZZ_CASES=50000 $(BIN)/python -m pytest -q -p no:warnings tests/test_fuzz.py
	UVAC_FUZZ_CASES=20000 $(BIN)/python -m pytest -q -p no:warnings tests/test_spec_fuzz.py
	UVAC_SPEC_SPACE_CASES=500 $(BIN)/python -m pytest -q -p no:warnings tests/test_spec_space.py -k drawn_specs_fly

## qp-witness: the constrained allocation's box QP in C against the oracle's BVLS, 12,000 random
## cases per precision (wrenches beyond the authority, random limits, every single failure)
qp-witness: $(STAMP)
	UVAC_QP_CASES=12000 $(BIN)/python -m pytest -q -s -p no:warnings tests/test_allocation_qp.py -k witness

## longrun: 1 h noisy runs, pure adaptive law vs projection -> out/<vehicle>/longrun/report.md
longrun: $(STAMP)
	$(BIN)/uvac longrun $(VEHICLE) --hours 1

## tune: the tuning procedure of `uvac compare` for every law of the default vehicle (~1 h on
## 2 cores) -> codegen/sim/tuned_gains.json (committed)
tune: $(STAMP)
	$(BIN)/uvac compare $(VEHICLE) --tune

## compare: the paper's law against ArduSub's PID, Fossen's nonlinear PID and sliding mode, with a
## campaign of 20 sampled plants per law -> out/<vehicle>/compare/ (docs/compare.md)
compare: $(STAMP)
	$(BIN)/uvac compare $(VEHICLE) --campaign 20

## mutate: plant each bug of tests/mutation/mutants.py in a scratch copy, run its tests (caught/survived)
mutate: $(STAMP) system-deps
	$(BIN)/python tests/mutation/run_mutants.py

clean:
	rm -rf $(VENV) generated/*/build out .pytest_cache
