"""The robot-arm example: an FMU built with another tool (pythonfmu) co-simulated with the
wrist FMU by the example's master; the coupling moves the wrist as the physics says.

The physics assertions take the signals of any master (`assert_...`), so that test_ssp.py
holds the SSP engines to the same ones.
"""

import csv
import pathlib
import subprocess
import sys

import numpy as np
import pytest

ROOT = pathlib.Path(__file__).resolve().parents[2]
EXAMPLE = ROOT / "examples" / "robot_arm"
sys.path.insert(0, str(EXAMPLE))

from cosimulate import cosimulate  # noqa: E402


def test_pythonfmu_arm_validates(arm_fmu):
    from fmpy.validation import validate_fmu

    assert validate_fmu(str(arm_fmu)) == []


def smooth(signal, samples):
    """Moving average over one PWM carrier period: the wrist's mean position."""
    return np.convolve(signal, np.ones(samples) / samples, mode="same")


CARRIER = {"x": 14.0, "y": 16.0}  # default carrier frequencies of the wrist FMU, Hz
STEP = 1e-3


def mean_position(signals, axis):
    return smooth(signals[f"{axis}.position"], round(1 / CARRIER[axis] / STEP))


def inner(signals):
    # Skip the start-up and the ends of the moving average.
    t = signals["time"]
    return (t > 0.3) & (t < t[-1] - 0.1)


# Arm parameters of the two experiments: references at zero, so that only the d'Alembert
# force of the accelerating tip acts; no inertial load (masses 0 in the arm), so that the
# wrist is told only to make up the arm's lag.
LOAD_ONLY = {"follow_error": 0.0}
REFERENCE_ONLY = {"mass_x": 0.0, "mass_y": 0.0}


def assert_the_load_pushes_the_wrist_along_the_load(s, label):
    inside = inner(s)
    for axis in "xy":
        assert np.abs(s[f"{axis}.ref"]).max() == 0.0
        assert np.abs(s[f"{axis}.load"]).max() > 5.0  # m * r * (2 pi f)^2, about 8-10 N
        r = np.corrcoef(mean_position(s, axis)[inside], s[f"{axis}.load"][inside])[0, 1]
        print(f"{label} {axis}: corr(mean position, load) = {r:.3f}")
        assert r > 0.8, (axis, r)


def lagged_correlation(follower, leader, max_lag):
    """(best correlation, lag in samples) of `follower` against `leader` delayed by 0..max_lag."""
    n = len(leader)
    return max((np.corrcoef(follower[lag:], leader[: n - lag])[0, 1], lag) for lag in range(max_lag))


def assert_the_wrist_follows_the_arms_tracking_error(s, label):
    inside = inner(s)
    for axis in "xy":
        assert np.abs(s[f"{axis}.load"]).max() == 0.0
        ref = s[f"{axis}.ref"][inside]
        assert np.abs(ref).max() > 0.5e-3  # the servo lag, |p''| / omega^2, about 1.4 mm
        # The wrist follows with a delay (valve delays, chamber filling, the soft P loop of
        # Kp = 1.54): its mean position is the reference delayed by some tens of ms.
        r, lag = lagged_correlation(mean_position(s, axis)[inside], ref, 200)
        print(f"{label} {axis}: mean position = reference delayed by {lag} ms (corr {r:.4f})")
        assert r > 0.95 and 10 <= lag < 200, (axis, r, lag)
    # ...and so the end effector (tip + wrist) is closer to the circle than the tip alone.
    for axis in "xy":
        arm_error = s[f"desired.{axis}"] - s[f"tip.{axis}"]
        effector_error = arm_error - mean_position(s, axis)
        rms = lambda e: np.sqrt(np.mean(e[inside] ** 2))
        print(f"{label} {axis}: rms error arm {rms(arm_error):.2e} m, arm + wrist {rms(effector_error):.2e} m")
        assert rms(effector_error) < 0.85 * rms(arm_error)


@pytest.mark.parametrize("wrist", ["fmu2", "fmu3"])
def test_the_tip_load_pushes_the_wrist_along_the_load(wrist, request, arm_fmu):
    s = cosimulate(request.getfixturevalue(wrist), arm_fmu, arm_parameters=LOAD_ONLY)
    assert_the_load_pushes_the_wrist_along_the_load(s, wrist)


def test_the_wrist_follows_the_arms_tracking_error(fmu2, arm_fmu):
    s = cosimulate(fmu2, arm_fmu, arm_parameters=REFERENCE_ONLY)
    assert_the_wrist_follows_the_arms_tracking_error(s, "fmu2")


def test_the_example_writes_csv_and_png(fmu2, arm_fmu, tmp_path):
    subprocess.run([sys.executable, str(EXAMPLE / "cosimulate.py"), "--wrist", str(fmu2),
                    "--arm", str(arm_fmu), "--out", str(tmp_path), "--stop", "0.5"], check=True)
    with open(tmp_path / "robot_arm.csv") as f:
        rows = list(csv.DictReader(f))
    assert len(rows) == 501
    assert {"time", "x.ref", "x.load", "x.position", "effector.x"} <= set(rows[0])
    png = (tmp_path / "robot_arm.png").read_bytes()
    assert png[:8] == b"\x89PNG\r\n\x1a\n" and len(png) > 10_000
