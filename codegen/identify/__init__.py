"""Identification from logs (`uvac identify`, docs/identify.md): the base parameters of the law,
estimated by least squares on logged runs, and written back into a spec."""
