"""A second, independent master and a second validator: ecospy (the Ecos co-simulation
engine, FMI 2.0 and 3.0 through fmi4c) steps both FMUs and reproduces the native simulator;
fmutool (FMU Manipulation Toolbox) checks both FMUs against the standards.
"""

import subprocess
import sys
import pathlib

import numpy as np
import pytest

from test_fmpy import CONSTANT, STEP, STOP, run_native


def ecos_run(fmu, steps, parameters, changes=()):
    """Steps `fmu` with ecospy; `changes` are (step index, variable, value) set on the way."""
    from ecospy import EcosSimulation, EcosSimulationStructure

    structure = EcosSimulationStructure()
    structure.add_model("wrist", str(fmu))
    structure.add_parameter_set("start", {f"wrist::{k}": v for k, v in parameters.items()})
    sim = EcosSimulation(structure=structure, step_size=STEP)
    sim.init(parameter_set="start")
    times, xs = [], []
    for k in range(steps):
        for index, name, value in changes:
            if index == k:
                sim.set_real(f"wrist::{name}", value)
        sim.step()
        times.append(sim.get_time())
        xs.append(sim.get_real("wrist::x.position"))
    sim.terminate()
    sim.free()
    return np.array(times), np.array(xs)


@pytest.mark.parametrize("which", ["fmu2", "fmu3"])
def test_ecospy_steps_the_fmu_like_the_native_simulator(which, request, wrist, tmp_path):
    fmu = request.getfixturevalue(which)
    steps = round(STOP / STEP)
    parameters = {"x.ref": CONSTANT[0][1], "x.load": CONSTANT[0][2]}
    times, xs = ecos_run(fmu, steps, parameters)
    native = run_native(wrist, tmp_path, CONSTANT)
    assert np.array_equal(times, native["time"][1:])
    assert np.abs(xs - native["x.position"][1:]).max() <= 1e-12


@pytest.mark.parametrize("which", ["fmu2", "fmu3"])
def test_ecospy_input_changes_move_the_wrist_as_the_physics_says(which, request):
    fmu = request.getfixturevalue(which)
    steps = 2048
    # A +20 N load from t = 1 s pushes the P-controlled x axis towards +x.
    times, xs = ecos_run(fmu, steps, {"x.kp": 1.54}, changes=[(1024, "x.load", 20.0)])
    before = xs[(times > 0.5) & (times <= 1.0)].mean()
    after = xs[times > 1.5].mean()
    assert after - before > 1e-4, (before, after)


@pytest.mark.parametrize("which", ["fmu2", "fmu3"])
def test_fmutool_checks_the_fmu_without_error(which, request):
    fmu = request.getfixturevalue(which)
    fmutool = pathlib.Path(sys.executable).with_name("fmutool")
    run = subprocess.run([str(fmutool), "-input", str(fmu), "-check"], capture_output=True, text=True)
    report = run.stdout + run.stderr
    print(report)
    assert run.returncode == 0, report
    version = "FMI-2.0" if which == "fmu2" else "FMI-3.0"
    assert f"This FMU seems to be compliant with {version}" in report, report
    assert "No semantic error" in report, report
    assert "ERROR" not in report, report
