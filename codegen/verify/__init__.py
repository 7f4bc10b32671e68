"""The verification ladder (docs/design.md): rung 1 (generated C against the oracle, after the
spec-level checks), the Eigen rung and the targets (cross builds, PIL, footprint)."""
