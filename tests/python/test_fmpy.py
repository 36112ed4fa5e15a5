"""Both FMUs in fmpy: validated with no problem, simulated with input signals for x.ref and
x.load, compared with the native simulator (`wrist simulate --input`), and with each other.

The communication step is 1/1024 s: a binary fraction, so that fmpy's communication times
(t_k + h) and the native output times (k T / n) are the same numbers to the last bit. (With
h = 1 ms they differ by an ulp now and then, and a valve switching that falls on the RK4
grid then moves by one RK4 step; see `test_step_end_rounding_is_the_only_difference`.)
"""

import csv
import subprocess

import numpy as np
import pytest
from fmpy import simulate_fmu
from fmpy.validation import validate_fmu

STOP = 2.0
STEP = 1.0 / 1024
OUTPUTS = ["x.position", "y.position", "x.p1", "x.p2"]


def signal(rows):
    return np.array(
        rows, dtype=[("time", np.float64), ("x.ref", np.float64), ("x.load", np.float64)]
    )


def run_fmpy(fmu, rows, step=STEP):
    return simulate_fmu(
        str(fmu),
        start_time=0.0,
        stop_time=STOP,
        output_interval=step,
        input=signal(rows),
        output=OUTPUTS,
    )


def run_native(wrist, tmp_path, rows, step=STEP):
    inputs = tmp_path / "inputs.csv"
    with open(inputs, "w", newline="") as f:
        w = csv.writer(f)
        w.writerow(["time", "x.ref", "x.load"])
        w.writerows(rows)
    out = tmp_path / "native.csv"
    subprocess.run(
        [str(wrist), "simulate", "--input", str(inputs), "--duration", repr(STOP),
         "--output-interval", repr(step), "--output", str(out)],
        check=True,
    )
    return np.genfromtxt(out, delimiter=",", names=True, deletechars="")


@pytest.mark.parametrize("which", ["fmu2", "fmu3"])
def test_fmpy_validates_the_fmu_without_problems(which, request):
    fmu = request.getfixturevalue(which)
    assert validate_fmu(str(fmu)) == []


# Constant input signals (x.ref = 0.5 mm, x.load = 5 N): a master holds inputs over each
# step and the native simulator interpolates them, which is the same for a constant.
CONSTANT = [(0.0, 0.5e-3, 5.0), (STOP, 0.5e-3, 5.0)]


@pytest.mark.parametrize("which", ["fmu2", "fmu3"])
def test_fmu_in_fmpy_reproduces_the_native_simulator_exactly(which, request, wrist, tmp_path):
    fmu = run_fmpy(request.getfixturevalue(which), CONSTANT)
    native = run_native(wrist, tmp_path, CONSTANT)
    assert len(fmu) == len(native) == 2049
    assert np.array_equal(fmu["time"], native["time"])
    for name in OUTPUTS:
        assert np.abs(fmu[name] - native[name]).max() <= (1e-12 if "position" in name else 1e-6), name
    # The inputs acted: x sits near its 0.5 mm reference, pushed further up by the load.
    x = fmu["x.position"][fmu["time"] > 1.0]
    assert 0.3e-3 < x.mean() < 1.5e-3


# A reference ramp to 1 mm and a 10 N load step, breakpoints on the communication grid.
CHANGING = [
    (0.0, 0.0, 0.0),
    (0.25, 0.0, 0.0),
    (0.625, 1.0e-3, 0.0),
    (1.25, 1.0e-3, 0.0),
    (1.25 + 1e-9, 1.0e-3, 10.0),
    (STOP, 1.0e-3, 10.0),
]


def window_mean(result, t0, t1, name="x.position"):
    t = result["time"]
    return result[name][(t >= t0) & (t < t1)].mean()


@pytest.mark.parametrize("which", ["fmu2", "fmu3"])
def test_fmu_in_fmpy_follows_changing_inputs_like_the_native_simulator(which, request, wrist, tmp_path):
    fmu = run_fmpy(request.getfixturevalue(which), CHANGING)
    native = run_native(wrist, tmp_path, CHANGING)
    # The master holds each input over a step where the native simulator interpolates the
    # ramp: the references differ by at most slope * h = 2.7e-3 m/s * 1/1024 s = 2.6e-6 m,
    # and the load step starts one RK4 stage apart. The y axis has the same inputs in both,
    # but the event solver integrates both axes in one step sequence, so the x axis' input
    # kinks (time events natively, step boundaries in the FMU) move y's steps too: y agrees
    # to the solver's tolerance (measured 1.2e-6 m), not bit for bit.
    assert np.abs(fmu["y.position"] - native["y.position"]).max() <= 5e-6
    dx = np.abs(fmu["x.position"] - native["x.position"])
    print(f"{which}: max |dx| = {dx.max():.3e} m")
    assert dx.max() <= 2e-5
    for t0, t1 in [(0.0, 0.25), (0.9, 1.25), (1.6, 2.0)]:
        assert abs(window_mean(fmu, t0, t1) - window_mean(native, t0, t1)) <= 1e-5
    # As the physics says: x follows the reference to about 1 mm, and the +10 N load
    # pushes its mean further towards +x (Ki = 0: a P controller keeps an offset).
    before, after = window_mean(fmu, 0.9, 1.25), window_mean(fmu, 1.6, 2.0)
    assert 0.5e-3 < before < 1.5e-3, before
    assert after - before > 5e-5, (before, after)


def test_fmi2_and_fmi3_agree_bit_for_bit(fmu2, fmu3):
    a = run_fmpy(fmu2, CHANGING)
    b = run_fmpy(fmu3, CHANGING)
    assert np.array_equal(a["time"], b["time"])
    for name in OUTPUTS:
        assert np.array_equal(a[name], b[name]), name


def test_step_end_rounding_is_the_only_difference(fmu2, wrist, tmp_path):
    # With h = 1 ms, fmpy's t_k + h and the native k T / n differ in the last bit now and
    # then; constant inputs, so nothing else differs. The runs stay close (well below the
    # ~1 mm vibration) but not identical: documented, not hidden.
    fmu = run_fmpy(fmu2, CONSTANT, step=1e-3)
    native = run_native(wrist, tmp_path, CONSTANT, step=1e-3)
    assert np.allclose(fmu["time"], native["time"], rtol=0, atol=1e-15)
    dx = np.abs(fmu["x.position"] - native["x.position"]).max()
    print(f"h = 1 ms: max |dx| = {dx:.3e} m")
    assert dx <= 1e-4


@pytest.mark.parametrize("which", ["fmu2", "fmu3"])
def test_the_integer_solver_parameter_selects_the_papers_rk4(which, request, wrist, tmp_path):
    # `solver` is an Integer (FMI 2) / Int32 (FMI 3) parameter: 1 selects the paper's RK4,
    # which must then match `wrist simulate --solver rk4` bit for bit, and differ from the
    # default event solver by RK4's O(h) error (tens of micrometres, never zero).
    fmu = request.getfixturevalue(which)
    rk4 = simulate_fmu(str(fmu), start_time=0.0, stop_time=STOP, output_interval=STEP,
                       input=signal(CONSTANT), output=OUTPUTS, start_values={"solver": 1})
    event = run_fmpy(fmu, CONSTANT)
    inputs = tmp_path / "inputs.csv"
    with open(inputs, "w", newline="") as f:
        csv.writer(f).writerows([["time", "x.ref", "x.load"], *CONSTANT])
    out = tmp_path / "native.csv"
    subprocess.run(
        [str(wrist), "simulate", "--solver", "rk4", "--input", str(inputs), "--duration",
         repr(STOP), "--output-interval", repr(STEP), "--output", str(out)],
        check=True,
    )
    native = np.genfromtxt(out, delimiter=",", names=True, deletechars="")
    for name in OUTPUTS:
        assert np.array_equal(rk4[name], native[name]), name
    difference = np.abs(rk4["x.position"] - event["x.position"]).max()
    assert 1e-7 < difference < 1e-4, difference
