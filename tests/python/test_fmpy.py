"""Both FMUs in fmpy: validated with no problem, simulated with input signals for x.ref and
x.load, compared with the native simulator (`wrist simulate --input`), and with each other.
"""

import csv
import subprocess

import numpy as np
import pytest
from fmpy import simulate_fmu
from fmpy.validation import validate_fmu

STOP = 2.0
STEP = 1e-3

# Input signal: a ramp of the x reference to 1 mm and a ramp of the x load to 10 N, both
# with breakpoints on the communication grid.
BREAKS = [
    # time, x.ref (m), x.load (N)
    (0.0, 0.0, 0.0),
    (0.2, 0.0, 0.0),
    (0.6, 1.0e-3, 0.0),
    (1.0, 1.0e-3, 0.0),
    (1.2, 1.0e-3, 10.0),
    (STOP, 1.0e-3, 10.0),
]


def input_signal():
    return np.array(
        BREAKS, dtype=[("time", np.float64), ("x.ref", np.float64), ("x.load", np.float64)]
    )


def run_fmpy(fmu, **options):
    return simulate_fmu(
        str(fmu),
        start_time=0.0,
        stop_time=STOP,
        output_interval=STEP,
        input=input_signal(),
        output=["x.position", "y.position", "x.p1"],
        **options,
    )


def run_native(wrist, tmp_path):
    inputs = tmp_path / "inputs.csv"
    with open(inputs, "w", newline="") as f:
        w = csv.writer(f)
        w.writerow(["time", "x.ref", "x.load"])
        w.writerows(BREAKS)
    out = tmp_path / "native.csv"
    subprocess.run(
        [str(wrist), "simulate", "--input", str(inputs), "--duration", str(STOP),
         "--output-interval", str(STEP), "--output", str(out)],
        check=True,
    )
    return np.genfromtxt(out, delimiter=",", names=True, deletechars="")


@pytest.mark.parametrize("which", ["fmu2", "fmu3"])
def test_fmpy_validates_the_fmu_without_problems(which, request):
    fmu = request.getfixturevalue(which)
    assert validate_fmu(str(fmu)) == []


def test_fmi2_with_input_derivatives_reproduces_the_native_simulator(fmu2, wrist, tmp_path):
    # With set_input_derivatives fmpy hands the FMU the slope of the input ramps, so the
    # FMU sees the same linearly interpolated inputs as the native simulator.
    fmu = run_fmpy(fmu2, set_input_derivatives=True)
    native = run_native(wrist, tmp_path)
    assert len(fmu) == len(native) == round(STOP / STEP) + 1
    assert np.allclose(fmu["time"], native["time"], rtol=0, atol=1e-12)
    compare(fmu, native)


def compare(fmu, native):
    dx = np.abs(fmu["x.position"] - native["x.position"])
    dy = np.abs(fmu["y.position"] - native["y.position"])
    print(f"max |dx| = {dx.max():.3e} m, max |dy| = {dy.max():.3e} m")
    assert dx.max() <= TOLERANCE and dy.max() <= TOLERANCE
    # The inputs took effect as the physics says: the reference moves x by about 1 mm and
    # the +10 N load pushes its mean further towards +x (PI control with Ki = 0 leaves an
    # offset under load).
    t = fmu["time"]
    before = fmu["x.position"][(t > 0.8) & (t < 1.0)].mean()
    after = fmu["x.position"][(t > 1.6)].mean()
    assert 0.5e-3 < before < 1.5e-3, before
    assert after > before, (before, after)


# The native simulator and a master agree to the last bit only when they compute the same
# communication times; fmpy computes t_k + h where `wrist simulate` computes k * T / n. A
# one-ulp shift of a step end moves valve switchings that fall on the RK4 grid by one RK4
# step (0.2 ms) and the position by up to ~3e-5 m (the vibration itself is ~1 mm peak to
# peak). The tolerance is well below the load's effect checked in `compare`.
TOLERANCE = 1e-4


def test_fmi3_reproduces_the_native_simulator(fmu3, wrist, tmp_path):
    fmu = run_fmpy(fmu3)
    native = run_native(wrist, tmp_path)
    compare(fmu, native)


def test_fmi2_and_fmi3_agree_bit_for_bit(fmu2, fmu3):
    a = run_fmpy(fmu2)
    b = run_fmpy(fmu3)
    for name in ["x.position", "y.position", "x.p1"]:
        assert np.array_equal(a[name], b[name]), name
