"""The FMI cross-check package that build-tools writes (target/cross-check under
`cargo run --release -p build-tools -- test`, out/cross-check under `-- all`): every model
folder passes fmpy's validation of a vendor repository's test FMUs, and fmpy's simulation of
each FMU from its `_in.csv` and `_ref.opt` lies inside the cross-check's tolerance band
around `_ref.csv`, the native simulator's result, by fmpy's own comparison
(`fmpy.cross_check.validate_result`). A reference with a position shifted by 15 % of its
range is rejected by the same comparison: the check can fail (10 %, the band's own
half-width, is on its edge; see SHIFT).
"""

import functools
import os
import pathlib
import subprocess
import tomllib

import numpy as np
import pytest
from fmpy import read_model_description, simulate_fmu
from fmpy.cross_check import validate_result, validate_signal
from fmpy.cross_check.validate_vendor_repo import read_csv, validate_test_fmu
from fmpy.util import read_ref_opt_file

from conftest import ROOT

CROSS_CHECK_DIR = pathlib.Path(
    os.environ.get("WRIST_CROSS_CHECK_DIR", ROOT / "target" / "cross-check")
)
MODEL = "VibratoryWrist"
FILES = {f"{MODEL}.fmu", f"{MODEL}_in.csv", f"{MODEL}_ref.csv", f"{MODEL}_ref.opt", "ReadMe.txt"}
FMI_TYPE = {"cs": "CoSimulation", "me": "ModelExchange"}

# fmpy 0.3.32's band imports scipy.ndimage.filters, deprecated (not removed) in SciPy 1.x.
pytestmark = pytest.mark.filterwarnings("ignore:Please import `m:DeprecationWarning")


def model_folders():
    """fmus/<FMI version>/<cs|me>/<platform>/<tool>/<tool version>/<model>/"""
    return sorted(p.parent for p in CROSS_CHECK_DIR.glob(f"fmus/*/*/*/*/*/{MODEL}/{MODEL}.fmu"))


FOLDERS = model_folders()


def folder_id(folder):
    return "/".join(folder.relative_to(CROSS_CHECK_DIR / "fmus").parts[:2])


def files(folder):
    return {name: folder / name for name in FILES}


def test_every_fmu_has_its_folders_in_the_cross_check_layout():
    # A missing package is a failure, not an empty (skipped) parametrisation below.
    found = {folder.relative_to(CROSS_CHECK_DIR / "fmus").parts for folder in FOLDERS}
    with open(ROOT / "Cargo.toml", "rb") as manifest:
        version = tomllib.load(manifest)["package"]["version"]
    expected = {
        (fmi, interface, "linux64", "vibratory-wrist", version, MODEL)
        for fmi in ("2.0", "3.0")
        for interface in ("cs", "me")
    }
    assert {f[:2] for f in found} >= {("2.0", "cs"), ("3.0", "cs")}, (CROSS_CHECK_DIR, found)
    assert found <= expected, found
    for folder in FOLDERS:
        assert {p.name for p in folder.iterdir()} == FILES, folder
        # An interface type has its folder exactly when the FMU declares it.
        description = read_model_description(str(folder / f"{MODEL}.fmu"))
        for interface, declared in [("cs", description.coSimulation), ("me", description.modelExchange)]:
            assert (folder.parents[4] / interface).is_dir() == (declared is not None), folder


@pytest.mark.parametrize("folder", FOLDERS, ids=folder_id)
def test_fmpy_finds_no_problem_in_the_folder(folder):
    problems = validate_test_fmu(str(folder))
    print(f"{folder_id(folder)}: {len(problems)} problems")
    assert problems == []


@pytest.mark.parametrize("folder", FOLDERS, ids=folder_id)
def test_the_files_follow_the_cross_check_conventions(folder):
    f = files(folder)
    with open(f[f"{MODEL}_in.csv"]) as csv:
        header = csv.readline().rstrip("\n")
    assert header == '"time","x.ref","x.load","y.ref","y.load"'
    inputs = read_csv(f[f"{MODEL}_in.csv"])
    reference = read_csv(f[f"{MODEL}_ref.csv"])
    opts = read_ref_opt_file(f[f"{MODEL}_ref.opt"])
    assert reference.dtype.names == ("time", "x.position", "y.position", "x.p1", "x.p2", "y.p1", "y.p2")
    # A step is two rows at one time: a reference and a load step on both axes, each on
    # the communication grid.
    t = inputs["time"]
    steps = t[1:][np.diff(t) == 0]
    assert len(steps) == 4
    for name in ["x.ref", "x.load", "y.ref", "y.load"]:
        changes = np.flatnonzero(np.diff(inputs[name]))
        assert len(changes) == 1 and t[changes[0]] == t[changes[0] + 1], name
    grid = steps / opts["StepSize"]
    assert np.allclose(grid, np.round(grid), rtol=0, atol=1e-9), steps
    # The reference covers StartTime..StopTime on the StepSize grid.
    n = round((opts["StopTime"] - opts["StartTime"]) / opts["StepSize"])
    assert len(reference) == n + 1
    assert reference["time"][0] == opts["StartTime"] and reference["time"][-1] == opts["StopTime"]
    assert np.allclose(np.diff(reference["time"]), opts["StepSize"], rtol=0, atol=1e-12)


# build-tools' NATIVE_STEP_WIDTH: the native input reader wants increasing times, so the
# reference was computed with each step of `_in.csv` as a ramp this long.
NATIVE_STEP_WIDTH = 1e-9


def test_the_reference_is_the_native_simulators(wrist, tmp_path):
    # The reference is `wrist simulate`'s result to the last digit, not an importer's: what
    # fmpy is compared with below is independent of fmpy.
    folder = FOLDERS[0]
    opts = read_ref_opt_file(files(folder)[f"{MODEL}_ref.opt"])
    lines = files(folder)[f"{MODEL}_in.csv"].read_text().splitlines()
    native, last = [lines[0]], -np.inf
    for line in lines[1:]:
        time, rest = line.split(",", 1)
        time = float(time) if float(time) > last else last + NATIVE_STEP_WIDTH
        native.append(f"{time!r},{rest}")
        last = time
    inputs, out = tmp_path / "inputs.csv", tmp_path / "native.csv"
    inputs.write_text("\n".join(native) + "\n")
    subprocess.run(
        [str(wrist), "simulate", "--input", str(inputs), "--duration", repr(opts["StopTime"]),
         "--output-interval", repr(opts["StepSize"]), "--output", str(out)],
        check=True,
    )
    result = np.genfromtxt(out, delimiter=",", names=True, deletechars="")
    reference = read_csv(files(folder)[f"{MODEL}_ref.csv"])
    for name in reference.dtype.names:
        assert np.array_equal(result[name], reference[name]), name


def test_the_reference_follows_its_inputs():
    # The native reference is physics, not a flat line: each axis vibrates about its new
    # reference after its step, and its load step pushes the mean along the load (a P
    # controller: Ki = 0 by default, so the offset stays).
    folder = FOLDERS[0]
    reference = read_csv(files(folder)[f"{MODEL}_ref.csv"])
    inputs = read_csv(files(folder)[f"{MODEL}_in.csv"])
    t = reference["time"]

    def mean(name, t0, t1):
        return reference[name][(t >= t0) & (t < t1)].mean()

    def step_time(name):
        i = np.flatnonzero(np.diff(inputs[name]))[0]
        return inputs["time"][i], inputs[name][-1]

    stop = t[-1]
    for axis in "xy":
        t_ref, ref = step_time(f"{axis}.ref")
        t_load, load = step_time(f"{axis}.load")
        # Windows of whole carrier periods or more, after the start transient and after
        # each step's first swing.
        before = mean(f"{axis}.position", t_ref - 0.25, t_ref)
        settled = mean(f"{axis}.position", t_ref + 0.2, t_load)
        loaded = mean(f"{axis}.position", t_load + 0.2, stop)
        assert abs(before) < 0.2e-3, (axis, before)
        assert abs(settled - ref) < 0.5 * abs(ref), (axis, settled, ref)
        assert (loaded - settled) * load > 0, (axis, settled, loaded)
        # Vibration at the carrier: the position swings well beyond the solver's noise.
        x = reference[f"{axis}.position"][(t >= t_ref + 0.2) & (t < t_load)]
        assert x.max() - x.min() > 0.1e-3, axis


@functools.cache
def simulate(folder):
    """The FMU of `folder` in fmpy, the way a cross-check importer runs it: the inputs of
    `_in.csv`, start, stop and step of `_ref.opt` (the communication step of a
    co-simulation), the outputs of `_ref.csv`."""
    f = files(folder)
    opts = read_ref_opt_file(f[f"{MODEL}_ref.opt"])
    reference = read_csv(f[f"{MODEL}_ref.csv"])
    fmi_type = FMI_TYPE[folder.parents[3].name]
    # Model exchange: the samples on the StepSize grid only, not the two fmpy adds at each
    # event (before and after it), so that the result has the reference's times.
    events = {"record_events": False} if fmi_type == "ModelExchange" else {}
    result = simulate_fmu(
        str(f[f"{MODEL}.fmu"]),
        fmi_type=fmi_type,
        **events,
        start_time=opts["StartTime"],
        stop_time=opts["StopTime"],
        output_interval=opts["StepSize"],
        relative_tolerance=opts["RelTol"],
        input=read_csv(f[f"{MODEL}_in.csv"]),
        output=list(reference.dtype.names[1:]),
    )
    return result, reference, opts


@pytest.mark.parametrize("folder", FOLDERS, ids=folder_id)
def test_fmpy_reproduces_the_reference_within_the_cross_check_band(folder):
    result, reference, opts = simulate(folder)
    start, stop = opts["StartTime"], opts["StopTime"]
    problem = validate_result(result, reference, start, stop)
    assert problem is None, problem
    # Far inside the band, not just within its 10 % of outliers: the importer applies the
    # same inputs at the same instants, so the FMU's solver retraces the native one up to
    # its tolerance (RelTol 1e-4, measured: 8.6e-6 m on x.position just after its load
    # step, 1.8e-3 of its range; 1.5 kPa on x.p2, 5.6e-3 of its range; with the tolerance
    # at 1e-6 the position deviation falls to 1.3e-7 m). ReadMe.txt promises 2 %.
    assert np.array_equal(result["time"], reference["time"])
    for name in reference.dtype.names[1:]:
        *_, outliers = validate_signal(
            result["time"], result[name], reference["time"], reference[name], start, stop
        )
        deviation = np.abs(result[name] - reference[name]).max()
        span = np.ptp(reference[name])
        print(f"{folder_id(folder)} {name}: max deviation {deviation:.3e} ({deviation / span:.1e} of its range)")
        assert not outliers.any(), name
        assert deviation <= 2e-2 * span, name


# The band's half-width is 10 % of the reference's range (plus its minimum and maximum over
# 1 % of the duration either side), so a reference shifted by exactly 10 % has the
# importer's result on the band's edge: fmpy's verdict there depends on the signal
# (measured: 25 % of the y.position samples outside, rejected; 4.5 % of x.position's,
# accepted). 15 % is past the edge for both (25 % and 35 % outside; the limit is 10 %).
SHIFT = 0.15


@pytest.mark.parametrize("folder", FOLDERS, ids=folder_id)
@pytest.mark.parametrize("name", ["x.position", "y.position"])
def test_a_reference_with_a_shifted_position_is_rejected(folder, name):
    result, reference, opts = simulate(folder)
    shifted = reference.copy()
    shifted[name] += SHIFT * np.ptp(reference[name])
    problem = validate_result(result, shifted, opts["StartTime"], opts["StopTime"])
    assert problem == f'More than 10% of the samples outside epsilon band for variable "{name}"'
