"""Parsers of the PWM keys of each ``[[thrusters]]`` entry and of the ``[fly]`` table (the
companion-side bridge of docs/fly.md): every problem names its field and its rule."""

from __future__ import annotations

from codegen.spec.readers import _fmt, _hint, _number
from codegen.spec.schema import (ARDUSUB_MODES, FLY_DEFAULTS, MAX_CHANNELS, PWM_DEFAULTS,
                                 PWM_LIMITS)
from codegen.spec.types import FlySpec, ThrusterPwm

_PWM_KEYS = tuple(PWM_DEFAULTS)


def _integer(p, v, where, lo, hi, what=""):
    if isinstance(v, bool) or not isinstance(v, int):
        p.add(where, f"must be an integer in {lo}..{hi}{what} (got {_fmt(v)})")
    elif not lo <= v <= hi:
        p.add(where, f"must be in {lo}..{hi}{what} (got {v})")
    else:
        return int(v)
    return None


def _pwm_numbers(p, t, w):
    """{key: value} of the four PWM numbers (defaults where absent; None where invalid)."""
    vals = dict(PWM_DEFAULTS)
    lo, hi = PWM_LIMITS
    for key in _PWM_KEYS:
        if key not in t:
            continue
        v = _number(p, t[key], f"{w}.{key}")
        if v is not None and key != "pwm_deadband" and not lo <= v <= hi:
            p.add(f"{w}.{key}", f"must be a pulse width in [{lo:g}, {hi:g}] us (got {v:g})")
            v = None
        vals[key] = v
    return vals


def _parse_thruster_pwm(p, t, i):
    """The ThrusterPwm of thrusters[i] (None if any of its keys is invalid, reported)."""
    w = f"thrusters[{i}]"
    before = len(p)
    v = _pwm_numbers(p, t, w)
    mn, ne, mx, db = (v[k] for k in _PWM_KEYS)
    if mn is not None and mx is not None and not mn < mx:
        p.add(f"{w}.pwm_max", f"the PWM range must increase, pwm_min < pwm_max (got pwm_min = "
                              f"{mn:g}, pwm_max = {mx:g} us)")
    elif None not in (mn, ne, mx) and not mn < ne < mx:
        p.add(f"{w}.pwm_neutral", f"must lie inside the PWM range, pwm_min < pwm_neutral < "
                                  f"pwm_max (got {ne:g} outside [{mn:g}, {mx:g}] us)")
    elif None not in (mn, ne, mx, db) and not 0 <= db < min(ne - mn, mx - ne):
        p.add(f"{w}.pwm_deadband", f"must be >= 0 and below the smaller side of the range, "
                                   f"{min(ne - mn, mx - ne):g} us (got {db:g})")
    rev = t.get("reversed", False)
    if not isinstance(rev, bool):
        p.add(f"{w}.reversed", f"must be true or false (got {_fmt(rev)})")
    channel = i + 1
    if "channel" in t:
        channel = _integer(p, t["channel"], f"{w}.channel", 1, MAX_CHANNELS,
                           " (1-based output channel; RC_CHANNELS_OVERRIDE has 18)")
    if len(p) != before:
        return None
    return ThrusterPwm(mn, ne, mx, db, rev, channel)


def _parse_pwm(p, entries):
    """(ThrusterPwm or None per [[thrusters]] entry), two thrusters on one channel reported."""
    out = [_parse_thruster_pwm(p, t, i) if isinstance(t, dict) else None
           for i, t in enumerate(entries)]
    seen = {}
    for i, pwm in enumerate(out):
        if pwm is None:
            continue
        if pwm.channel in seen:
            p.add(f"thrusters[{i}].channel", f"two thrusters on one channel: channel "
                  f"{pwm.channel} is also thrusters[{seen[pwm.channel]}]'s; give each its own")
        else:
            seen[pwm.channel] = i
    return out


def _parse_fly(p, t) -> FlySpec | None:
    """The [fly] table (defaults where absent); None if a key is invalid (reported)."""
    vals = dict(FLY_DEFAULTS)
    if t is None:
        return FlySpec(**vals)
    before = len(p)
    if "stale_periods" in t:
        vals["stale_periods"] = _integer(p, t["stale_periods"], "fly.stale_periods", 1, 1000,
                                         " control periods")
    if "gcs_system_id" in t:
        vals["gcs_system_id"] = _integer(p, t["gcs_system_id"], "fly.gcs_system_id", 1, 255,
                                         " (MAVLink system id, SYSID_MYGCS)")
    for key, lo, hi, unit in (("esc_arming_hold", 0.0, 60.0, "s"), ("state_rate", 1.0, 1000.0,
                                                                     "Hz"),
                              ("overrun_periods", 0.1, 100.0, "control periods")):
        if key in t:
            v = _number(p, t[key], f"fly.{key}")
            if v is not None and not lo <= v <= hi:
                p.add(f"fly.{key}", f"must be in [{lo:g}, {hi:g}] {unit} (got {v:g})")
            vals[key] = v
    if "mode" in t:
        m = t["mode"]
        if m not in ARDUSUB_MODES:
            p.add("fly.mode", f"must be an ArduSub mode, one of {', '.join(ARDUSUB_MODES)} "
                              f"(got {_fmt(m)}){_hint(str(m), ARDUSUB_MODES)}")
        vals["mode"] = m
    return FlySpec(**vals) if len(p) == before else None
