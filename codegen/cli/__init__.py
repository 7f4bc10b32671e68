"""`uvac`: the command line (codegen/cli/main.py parses; each command calls one layer function)."""

from codegen.cli.main import main

__all__ = ["main"]
