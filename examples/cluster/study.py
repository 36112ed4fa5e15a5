"""A parameter study of the vibratory-wrist FMU as Dask tasks: each task loads the FMU with
fmpy and simulates one case at a fixed communication step; the study is the table of the
x axis' vibration over the cases.

    python examples/cluster/study.py --fmu out/VibratoryWrist-fmi2.fmu --out out/cluster/grid.csv
    python examples/cluster/study.py --fmu out/VibratoryWrist-fmi2.fmu --out out/cluster/mc.csv \
        --monte-carlo 64 --seed 7 --rig out/system/calibrated.toml
    python examples/cluster/study.py ... --scheduler tcp://scheduler-host:8786   # a real cluster
    python examples/cluster/study.py ... --serial                                 # no Dask

- Grid (default): carrier frequency x moving mass x orifice area of the x axis (Fig. 6 of
  the paper swept carrier frequency at two masses and orifices).
- `--monte-carlo N --seed S`: a sensitivity study of a rig (e.g. the calibrated one of
  `wrist identify --calibrated`): N cases with the x friction (Coulomb, stiction, viscous)
  drawn uniformly within +-10 % of the rig's. The draws are made here, before any task runs,
  from a seeded generator: the cases do not depend on which worker runs what.

Without `--scheduler` the study runs on a LocalCluster of `--workers` processes on this
machine. On a real cluster only the scheduler address changes: the FMU travels to the
workers as a task result (`fmu_task`), so no shared file system is needed, and the code of
this module travels by value; the workers need the same Python packages (fmpy, numpy).
A task whose worker dies is run again on another one (Dask reschedules the tasks of a lost
worker; the FMU task is recomputed from its bytes if it was lost too). A case is a pure
function of its inputs (fixed step, the FMU's own fixed solver settings), so the study's
table is the serial one bit for bit wherever its tasks ran.
"""

import argparse
import csv
import hashlib
import io
import itertools
import os
import pathlib
import shutil
import sys
import tempfile
import tomllib
import zipfile

import numpy as np

STOP = 1.0  # s
STEP = 1.0 / 1024  # s, a binary fraction: communication times k * STEP are exact
SETTLED_FROM = 0.5  # s: after the start transient (about 0.3 s)
GRID = {
    "x.carrier_frequency": [10.0, 14.0, 18.0],  # Hz
    "x.mass": [1.5, 2.15, 3.0],  # kg
    "x.orifice_area": [5.089e-8, 8.461e-8],  # m2 (the paper's x and y orifices)
}
MONTE_CARLO = ["x.coulomb_friction", "x.stiction_friction", "x.viscous_friction"]
SPREAD = 0.1
RESULTS = ["x_peak_to_peak", "x_rms", "x_mean"]


def grid_cases(grid=GRID):
    """Every combination of the grid's values, in a fixed order."""
    names = list(grid)
    return [dict(zip(names, values)) for values in itertools.product(*(grid[n] for n in names))]


def rig_parameters(path):
    """The `[parameters]` of a rig TOML (docs/formats.md section 2), keyed by FMU name."""
    with open(path, "rb") as f:
        document = tomllib.load(f)
    if "parameters" not in document:
        raise ValueError(f"{path}: no [parameters] table")
    return {k: float(v) for k, v in document["parameters"].items()}


def monte_carlo_cases(base, n, seed, names=MONTE_CARLO, spread=SPREAD):
    """`n` cases of `base` with `names` scaled by factors drawn uniformly in 1 +- spread."""
    missing = [name for name in names if name not in base]
    if missing:
        raise ValueError(f"the rig has no {', '.join(missing)}")
    rng = np.random.default_rng(seed)
    factors = rng.uniform(1 - spread, 1 + spread, size=(n, len(names)))
    return [{**base, **{name: base[name] * float(f) for name, f in zip(names, row)}} for row in factors]


def fmu_task(data):
    """The FMU's bytes as a Dask task result: a lost copy is recomputed from the task's
    arguments, which the scheduler keeps (scattered data would be gone with its workers)."""
    return data


def _unzipped(data):
    """The FMU unzipped once per machine, under a name of its content's hash."""
    directory = pathlib.Path(tempfile.gettempdir()) / f"vibratory-wrist-{hashlib.sha256(data).hexdigest()[:16]}"
    if not directory.is_dir():
        staging = pathlib.Path(tempfile.mkdtemp(prefix=directory.name + "."))
        with zipfile.ZipFile(io.BytesIO(data)) as z:
            z.extractall(staging)
        try:
            os.rename(staging, directory)
        except OSError:  # another process was first: its copy is the same
            shutil.rmtree(staging, ignore_errors=True)
    return directory


def run_case(fmu, case, stop=STOP, step=STEP):
    """One case: the FMU (bytes, or a path) simulated with fmpy with the case's start values;
    the x axis' vibration over the settled part ({name: value} of RESULTS)."""
    from fmpy import simulate_fmu

    data = fmu if isinstance(fmu, bytes) else pathlib.Path(fmu).read_bytes()
    result = simulate_fmu(str(_unzipped(data)), stop_time=stop, output_interval=step,
                          start_values=case, output=["x.position"])
    x = result["x.position"][result["time"] >= SETTLED_FROM]
    return {
        "x_peak_to_peak": float(np.ptp(x)),
        "x_rms": float(np.sqrt(np.mean((x - x.mean()) ** 2))),
        "x_mean": float(x.mean()),
    }


def run_serial(fmu, cases):
    """The study here, case after case: the results of `run_case`, in the order of `cases`."""
    return [run_case(fmu, case) for case in cases]


def submit(client, fmu, cases):
    """One task per case on the cluster of `client`: their futures, in the order of `cases`."""
    if __name__ != "__main__":
        # Imported (as the tests do): send this module's code along by value, so that the
        # workers need not have it.
        import cloudpickle

        cloudpickle.register_pickle_by_value(sys.modules[__name__])
    data = pathlib.Path(fmu).read_bytes()
    fmu_bytes = client.submit(fmu_task, data, key=f"fmu-{hashlib.sha256(data).hexdigest()[:16]}")
    return client.map(run_case, [fmu_bytes] * len(cases), cases, pure=False)


def run_dask(client, fmu, cases):
    """The study on the cluster of `client`: what `run_serial` returns."""
    return client.gather(submit(client, fmu, cases))


def write_csv(path, rows):
    path = pathlib.Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    with open(path, "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=list(rows[0]))
        w.writeheader()
        # repr: the shortest text that reads back as the same float.
        w.writerows({k: repr(v) for k, v in row.items()} for row in rows)


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--fmu", required=True, type=pathlib.Path, help="the FMI 2.0 or 3.0 wrist FMU")
    parser.add_argument("--out", required=True, type=pathlib.Path)
    parser.add_argument("--scheduler", help="address of a running Dask scheduler (default: a LocalCluster)")
    parser.add_argument("--workers", type=int, default=2, help="LocalCluster worker processes")
    parser.add_argument("--serial", action="store_true", help="run the cases here, one after the other")
    parser.add_argument("--monte-carlo", type=int, metavar="N", help="N random cases instead of the grid")
    parser.add_argument("--seed", type=int, default=0)
    parser.add_argument("--rig", type=pathlib.Path, help="rig TOML the Monte-Carlo cases vary around")
    args = parser.parse_args()
    if args.monte_carlo:
        if not args.rig:
            parser.error("--monte-carlo needs --rig RIG.toml")
        cases = monte_carlo_cases(rig_parameters(args.rig), args.monte_carlo, args.seed)
        shown = MONTE_CARLO  # a case holds every parameter of the rig; the table the drawn ones
    else:
        cases = grid_cases()
        shown = list(GRID)
    if args.serial:
        rows = run_serial(args.fmu, cases)
    else:
        from dask.distributed import Client, LocalCluster

        if args.scheduler:
            with Client(args.scheduler) as client:
                rows = run_dask(client, args.fmu, cases)
        else:
            with LocalCluster(n_workers=args.workers, threads_per_worker=1, processes=True,
                              dashboard_address=None) as cluster, Client(cluster) as client:
                rows = run_dask(client, args.fmu, cases)
    write_csv(args.out, [{**{k: case[k] for k in shown}, **row} for case, row in zip(cases, rows)])
    print(f"wrote {args.out}: {len(rows)} cases")


if __name__ == "__main__":
    main()
