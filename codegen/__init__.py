"""uvac: optimal and adaptive underwater-vehicle control, from a vehicle spec to verified embedded C.

Data flows one way: spec -> model -> control -> export -> generated C -> verification.
"""

__version__ = "0.1.0"
