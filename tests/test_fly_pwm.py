"""Commands to PWM and back (codegen/fly/pwm.py): ends, neutral, deadband, reversal, clamping."""

import numpy as np
import pytest

from codegen.fly.pwm import channel_values, command_to_pwm, neutral, pwm_to_command
from codegen.spec.types import ThrusterPwm

STD = ThrusterPwm()                                  # 1100 / 1500 / 1900, deadband 30
REV = ThrusterPwm(reversed=True)
ODD = ThrusterPwm(1000.0, 1480.0, 2000.0, 20.0, False, 3)   # unequal sides


@pytest.mark.parametrize("pwm", [STD, REV, ODD], ids=["standard", "reversed", "unequal-sides"])
def test_ends_and_neutral(pwm):
    hi, lo = (pwm.pwm_min, pwm.pwm_max) if pwm.reversed else (pwm.pwm_max, pwm.pwm_min)
    assert command_to_pwm(1.0, pwm) == hi and command_to_pwm(-1.0, pwm) == lo
    assert command_to_pwm(0.0, pwm) == pwm.pwm_neutral
    assert command_to_pwm(5.0, pwm) == hi and command_to_pwm(-5.0, pwm) == lo      # clamped
    assert command_to_pwm(float("nan"), pwm) == pwm.pwm_neutral


def test_reversal_mirrors_about_neutral():
    for n in (0.1, 0.5, -0.7):
        assert command_to_pwm(n, REV) - 1500 == -(command_to_pwm(n, STD) - 1500)
    assert command_to_pwm(0.5, STD) > 1500 and command_to_pwm(0.5, REV) < 1500


def test_a_small_command_jumps_the_deadband():
    """Any command that asks for thrust leaves the ESC's deadband: 0.01 of full thrust is
    1500 + 30 + 0.01 * 370 = 1534 us (without the jump it would be 1504: no thrust)."""
    assert command_to_pwm(0.01, STD) == 1534 and command_to_pwm(-0.01, STD) == 1466
    for n in np.linspace(0.003, 1, 50):
        assert abs(command_to_pwm(n, STD) - 1500) > STD.pwm_deadband


@pytest.mark.parametrize("pwm", [STD, REV, ODD], ids=["standard", "reversed", "unequal-sides"])
def test_round_trip_within_half_a_microsecond(pwm):
    for n in np.linspace(-1, 1, 401):
        side = (pwm.pwm_max - pwm.pwm_neutral) if n * (-1 if pwm.reversed else 1) > 0 else \
            (pwm.pwm_neutral - pwm.pwm_min)
        back = pwm_to_command(command_to_pwm(n, pwm), pwm)
        assert abs(back - n) <= 0.5 / (side - pwm.pwm_deadband) + 1e-12, n


def test_inverse_gives_nothing_inside_the_deadband():
    assert [pwm_to_command(v, STD) for v in (1470, 1485, 1500, 1530)] == [0.0] * 4
    assert pwm_to_command(1531, STD) > 0 > pwm_to_command(1469, STD)
    assert pwm_to_command(1531, REV) < 0


def test_channels_and_neutral():
    pwms = [ThrusterPwm(channel=c) for c in (3, 1, 18)]
    assert channel_values([1600, 1400, 1550], pwms) == \
        [1400, 65535, 1600] + [65535] * 14 + [1550]
    assert neutral(pwms) == [1500, 1500, 1500]
