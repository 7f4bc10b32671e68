"""Access to compiled C from Python (ctypes): the generated library, the embedded loop with
its SIL plant, and the Eigen harness."""
