"""The package's exceptions: one base, so the command line maps every one to its exit status in
one place (``exit_code``: 2 for bad input, 1 for a failed build, call or check)."""

from __future__ import annotations

import pathlib


class UvacError(Exception):
    """Base of every error uvac raises on purpose."""

    exit_code = 1


class SpecError(UvacError, ValueError):
    """An invalid vehicle spec. ``problems`` holds one ``"field.path: rule (got ...)"`` per problem.

    ``str(err)`` lists all problems, one per line; ``path`` is the file, if any.
    """

    exit_code = 2

    def __init__(self, problems: list[str] | str, path: pathlib.Path | None = None):
        self.problems = [problems] if isinstance(problems, str) else list(problems)
        self.path = path
        super().__init__("\n".join(self.problems))


class UsageError(UvacError):
    """Bad command-line input; printed without a traceback, exit status 2."""

    exit_code = 2


class InputError(UvacError, ValueError):
    """Bad input given to a library call where it is read (a run's settings, a generated folder
    that cannot serve the call): the user's to fix, exit status 2."""

    exit_code = 2


class CLibError(UvacError, RuntimeError):
    """The generated C could not be built or loaded, or a call failed."""


class EigenUnavailable(CLibError):
    """Eigen headers or a C++17 compiler are missing on this machine."""


class TargetError(UvacError, RuntimeError):
    """A cross build, a qemu run or a footprint measurement failed."""


class CodegenError(UvacError, RuntimeError):
    """CasADi's generated C no longer matches a rewrite of codegen/export/casadi_backend.py (a
    CasADi other than the supported one): the C would not be what uvac verifies."""
