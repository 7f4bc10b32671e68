# Two commands for a fresh machine: `make run` (main job) and `make test` (the tests).
# Both create the virtual environment and install what they need.

PYTHON ?= python3
VENV   := .venv
BIN    := $(VENV)/bin
STAMP  := $(VENV)/.installed
VEHICLE ?= bluerov2_heavy

.PHONY: run test golden verify clean venv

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

## test: the test suite (what CI runs)
test: $(STAMP)
	$(BIN)/python -m pytest

## golden: regenerate generated/ for every shipped vehicle (the committed golden files)
golden: $(STAMP)
	$(BIN)/uvac golden --update

## verify: the long verification run of the default vehicle
verify: $(STAMP)
	$(BIN)/uvac verify $(VEHICLE) --samples 10000

clean:
	rm -rf $(VENV) generated/*/build out .pytest_cache
