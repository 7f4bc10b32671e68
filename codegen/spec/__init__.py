"""Vehicle spec: a TOML file -> a validated, immutable :class:`VehicleSpec`, the single
description of a vehicle; the format key by key in docs/spec.md, the conventions (SI, SNAME body
axes, NED, added mass and damping in *matrix* sign) in docs/design.md.

Validation collects every problem before raising one :class:`SpecError` (docs/spec.md, "uvac
check", says what a problem names). Validation is pure: it reads, it never writes.

Modules: schema (tables, keys, tolerances), readers (values and their problems), tables,
thrusters, control_table (the parsers), physics (M_RB, B), types (VehicleSpec), files (parse,
load, resolve, dump), summary.
"""

from codegen.errors import SpecError
from codegen.facts import DOF_NAMES
from codegen.spec.files import dump_toml, load_spec, parse_spec, resolve, shipped_vehicles
from codegen.spec.schema import ADAPT_GROUPS, DEFAULT_VEHICLE, SI_UNITS, THRUST_KINDS, schema_keys
from codegen.spec.summary import summary
from codegen.spec.types import (ControlSpec, Thruster, ThrustModel, VehicleSpec,
                                base_parameter_names)

__all__ = ["SpecError", "DOF_NAMES", "DEFAULT_VEHICLE", "SI_UNITS", "THRUST_KINDS", "ADAPT_GROUPS",
           "ControlSpec", "Thruster", "ThrustModel", "VehicleSpec", "base_parameter_names",
           "parse_spec", "load_spec", "resolve", "shipped_vehicles", "dump_toml", "summary",
           "schema_keys"]
