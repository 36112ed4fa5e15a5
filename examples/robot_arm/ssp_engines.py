"""Runs `WristOnArm.ssp` (made by `cargo run --release -p build-tools -- all`) in SSP engines
that nobody here wrote, and writes the signals as CSV in the columns of `cosimulate.py`:

    python examples/robot_arm/ssp_engines.py --engine libcosim --ssp out/WristOnArm.ssp \
        --out out/system/libcosim.csv [--variant Calibrated.ssd] [--set arm.follow_error=0]

Engines:
- `libcosim` (libcosimpy, the Open Simulation Platform): loads the package, its parameter
  binding and its master algorithm (the OSP annotation of the default experiment);
- `fmpy` (`fmpy.ssp.simulation.simulate_ssp`): reads and validates the SSD, but applies no
  parameter binding itself, so the bound parameter set is passed to it;
- `ecos` (ecospy): loads the package and applies the bound parameter set, chosen by its
  name.

Every engine returns the signals at t = h, 2h, ..., stop (the values after each step); the
in-house master also records t = 0.
"""

import argparse
import contextlib
import pathlib
import shutil
import tempfile
import zipfile

import numpy as np

from cosimulate import ARM_TO_WRIST, RECORDED_ARM, WRIST_TO_ARM, write_csv

WRIST, ARM = "wrist", "arm"
DEFAULT_VARIANT = "SystemStructure.ssd"
# (component, variable) of every recorded signal; a signal is named like in cosimulate.py.
RECORDED = [(ARM, name) for name in ARM_TO_WRIST + RECORDED_ARM] + [(WRIST, n) for n in WRIST_TO_ARM]


def step_of(ssp, variant=DEFAULT_VARIANT):
    """The communication step of the package's default experiment (OSP annotation), s."""
    from lxml import etree

    with zipfile.ZipFile(ssp) as z:
        root = etree.fromstring(z.read(variant))
    (step,) = root.xpath("//*[local-name()='FixedStepAlgorithm']/@baseStepSize")
    return float(step)


@contextlib.contextmanager
def as_default(ssp, variant=DEFAULT_VARIANT):
    """A path to the package with `variant` as its SystemStructure.ssd: fmpy and ecos read
    the default variant of a package only."""
    if variant == DEFAULT_VARIANT:
        yield pathlib.Path(ssp)
        return
    with tempfile.TemporaryDirectory() as tmp:
        copy = pathlib.Path(tmp) / pathlib.Path(ssp).name
        with zipfile.ZipFile(ssp) as source, zipfile.ZipFile(copy, "w") as target:
            names = source.namelist()
            if variant not in names:
                raise ValueError(f"{ssp}: no variant {variant} (it has {[n for n in names if n.endswith('.ssd')]})")
            for name in names:
                if name != "SystemStructure.ssd":
                    target.writestr(name if name != variant else "SystemStructure.ssd", source.read(name))
        yield copy


def bound_parameters(ssp):
    """{component: {name: (type, value text)}} of the parameter sets the package's default
    SSD binds, read and validated against the SSP 1.0 schemas by fmpy."""
    from fmpy.ssp.ssd import read_ssd

    ssd = read_ssd(str(ssp), validate=True)  # also reads and validates each bound .ssv
    sets = {}
    for component in ssd.system.elements:
        values = {}
        for binding in component.parameterBindings:
            for parameter_set in binding.parameterValues:
                values.update({p.name: (p.type, p.value) for p in parameter_set.parameters})
        sets[component.name] = values
    return sets


def _signals(times, columns):
    return {"time": np.asarray(times, dtype=float), **{k: np.asarray(v) for k, v in columns.items()}}


def run_libcosim(ssp, stop=2.0, overrides=None, variant=DEFAULT_VARIANT):
    """libcosim: the package (a variant: its .ssd in the unpacked package, the path libcosim
    takes for one), with `overrides` {(component, name): value} as initial values."""
    from libcosimpy.CosimEnums import CosimVariableType
    from libcosimpy.CosimExecution import CosimExecution
    from libcosimpy.CosimLogging import CosimLogLevel, log_output_level
    from libcosimpy.CosimObserver import CosimObserver

    log_output_level(CosimLogLevel.WARNING)
    tmp = tempfile.mkdtemp()
    try:
        if variant == DEFAULT_VARIANT:
            path = str(ssp)
        else:
            zipfile.ZipFile(ssp).extractall(tmp)
            path = str(pathlib.Path(tmp) / variant)
        execution = CosimExecution.from_ssp_file(path)
        index = {c: execution.slave_index_from_instance_name(c) for c in (WRIST, ARM)}
        reference = {
            c: {v.name.decode(): v.reference for v in execution.slave_variables(i)}
            for c, i in index.items()
        }
        for (component, name), value in (overrides or {}).items():
            assert execution.real_initial_value(index[component], reference[component][name], value)
        observer = CosimObserver.create_time_series()
        execution.add_observer(observer)
        for component, name in RECORDED:
            observer.start_time_series(index[component], reference[component][name], CosimVariableType.REAL)
        step = step_of(ssp, variant)
        steps = round(stop / step)
        assert execution.simulate_until(round(stop * 1e9)), "libcosim stopped before the end"
        columns = {}
        for component, name in RECORDED:
            # From step 1: libcosimpy trims samples by counting zero step numbers, so
            # asking from step 0 would cost the last sample.
            t, numbers, values = observer.time_series_real_samples(
                index[component], reference[component][name], from_step=1, sample_count=steps
            )
            assert list(numbers) == list(range(1, steps + 1)), (name, numbers[:3], len(numbers))
            columns[name] = values
        return _signals(np.asarray(t) * 1e-9, columns)
    finally:
        shutil.rmtree(tmp, ignore_errors=True)


def run_fmpy(ssp, stop=2.0, overrides=None, variant=DEFAULT_VARIANT):
    """fmpy.ssp: the bound parameter set and `overrides` passed as its parameter set (names
    prefixed by the component, as simulate_ssp takes them)."""
    from fmpy.ssp.simulation import simulate_ssp
    from fmpy.ssp.ssd import Parameter, ParameterSet

    step = step_of(ssp, variant)
    steps = round(stop / step)
    with as_default(ssp, variant) as package:
        parameters = ParameterSet(name="bound")
        for component, values in bound_parameters(package).items():
            for name, (kind, value) in values.items():
                parameters.parameters.append(Parameter(name=f"{component}.{name}", type=kind, value=value))
        for (component, name), value in (overrides or {}).items():
            parameters.parameters.append(Parameter(name=f"{component}.{name}", type="Real", value=value))
        result = simulate_ssp(str(package), stop_time=stop, step_size=step, parameter_set=parameters)
    # simulate_ssp labels each row with the start of its step but records the values after
    # it, and may take one step more (its time is a running sum of the step).
    result = result[:steps]
    columns = {name: result[f"{component}.{name}"] for component, name in RECORDED}
    return _signals(step * np.arange(1, steps + 1), columns)


def run_ecos(ssp, stop=2.0, overrides=None, variant=DEFAULT_VARIANT):
    """ecos: the package with the parameter set the variant binds (ecos applies a bound set
    when it is chosen by its name). A simulation made from a package sets values only once
    it runs (after `init`), too late for an FMU's fixed parameters, so it takes no overrides."""
    from ecospy import EcosSimulation
    from fmpy.ssp.ssd import read_ssd

    if overrides:
        raise ValueError("ecos sets values of a package's simulation only after init: no overrides of parameters")
    step = step_of(ssp, variant)
    steps = round(stop / step)
    with as_default(ssp, variant) as package:
        (set_name,) = {
            parameter_set.name
            for component in read_ssd(str(package)).system.elements
            for binding in component.parameterBindings
            for parameter_set in binding.parameterValues
        }
        sim = EcosSimulation(ssp_path=str(package), step_size=step)
        try:
            sim.init(parameter_set=set_name)
            times, rows = [], []
            for _ in range(steps):
                sim.step()
                times.append(sim.get_time())
                rows.append([sim.get_real(f"{c}::{n}") for c, n in RECORDED])
            sim.terminate()
        finally:
            sim.free()
    rows = np.array(rows)
    return _signals(times, {name: rows[:, k] for k, (_, name) in enumerate(RECORDED)})


ENGINES = {"libcosim": run_libcosim, "fmpy": run_fmpy, "ecos": run_ecos}


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--engine", choices=sorted(ENGINES), default="libcosim")
    parser.add_argument("--ssp", required=True, type=pathlib.Path)
    parser.add_argument("--out", required=True, type=pathlib.Path)
    parser.add_argument("--stop", type=float, default=2.0)
    parser.add_argument("--variant", default=DEFAULT_VARIANT, help="another .ssd of the package, e.g. Calibrated.ssd")
    parser.add_argument("--set", action="append", default=[], metavar="COMPONENT.NAME=VALUE",
                        help="initial value, e.g. arm.follow_error=0")
    args = parser.parse_args()
    overrides = {}
    for item in args.set:
        key, _, value = item.partition("=")
        component, _, name = key.partition(".")
        if not (name and value):
            parser.error(f"--set {item}: expected COMPONENT.NAME=VALUE")
        overrides[(component, name)] = float(value)
    signals = ENGINES[args.engine](args.ssp, args.stop, overrides, variant=args.variant)
    args.out.parent.mkdir(parents=True, exist_ok=True)
    write_csv(args.out, signals)
    print(f"wrote {args.out}")


if __name__ == "__main__":
    main()
