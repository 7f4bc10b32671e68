"""Shared fixtures: freshly generated and compiled code for each shipped vehicle."""

from __future__ import annotations

import shutil

import pytest

from codegen import spec as specmod
from codegen.bindings.clib import Library
from codegen.verify.generation import generate

VEHICLES = specmod.shipped_vehicles()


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
