"""`python -m codegen.cli ...` is `uvac ...`."""

from codegen.cli.main import main

raise SystemExit(main())
