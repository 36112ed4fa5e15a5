"""Speed of the wrist's co-simulation FMU through fmpy: the event solver (parameter
`solver` = 0, the default) against the paper's RK4 at 0.2 ms (`solver` = 1), both axes, the
Fig. 7 settings (start values of the FMU), `--stop` simulated seconds at `--step`
communication steps.

The FMU is extracted and its model description read once; each timed run is one
`fmpy.simulate_fmu` call (instantiate, initialize, every `doStep`, terminate). Rows are
interleaved over `--rounds` rounds and the best wall time of each counts, so a noisy neighbour
on the machine slows both alike. Prints a markdown table and, with `--csv`, writes it.

    target/venv/bin/python benches/fmu_speed.py out/VibratoryWrist-fmi2.fmu --csv out/fmu_speed.csv

(`cargo run --release -p build-tools -- speed` runs it on both freshly built FMUs.)
"""

import argparse
import csv
import os
import tempfile
import time

# numpy's OpenBLAS threads spin-wait after each array operation fmpy's recorder does: on a
# 2-core machine they take a core from the FMU being timed.
os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")

import fmpy  # noqa: E402

ROWS = [("event solver, tolerance 1e-4", {"solver": 0}), ("RK4 0.2 ms", {"solver": 1})]


def timed_run(unzipdir, description, start_values, stop, step):
    begin = time.perf_counter()
    result = fmpy.simulate_fmu(
        unzipdir,
        validate=False,
        model_description=description,
        fmi_type="CoSimulation",
        start_values=start_values,
        stop_time=stop,
        output_interval=step,
        output=["x.position", "y.position"],
    )
    wall = time.perf_counter() - begin
    return wall, result


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("fmu", help="VibratoryWrist-fmi2.fmu or -fmi3.fmu")
    parser.add_argument("--stop", type=float, default=60.0, help="simulated seconds")
    parser.add_argument("--step", type=float, default=0.1, help="communication step, s")
    parser.add_argument("--rounds", type=int, default=5)
    parser.add_argument("--csv", help="also write the table to this CSV file")
    args = parser.parse_args()

    description = fmpy.read_model_description(args.fmu)
    unzipdir = fmpy.extract(args.fmu)
    best = {name: float("inf") for name, _ in ROWS}
    amplitude = {}
    for _ in range(args.rounds):
        for name, start_values in ROWS:
            wall, result = timed_run(
                unzipdir, description, start_values, args.stop, args.step
            )
            best[name] = min(best[name], wall)
            x = result["x.position"][len(result) // 2 :]
            amplitude[name] = 0.5 * (x.max() - x.min())
    rk4 = best["RK4 0.2 ms"]
    lines = [
        ["row", "wall (ms)", "simulated s per wall s", "speed-up over RK4 0.2 ms", "x amplitude (m)"]
    ]
    for name, _ in ROWS:
        wall = best[name]
        lines.append(
            [
                name,
                f"{wall * 1e3:.1f}",
                f"{args.stop / wall:.0f}",
                f"{rk4 / wall:.2f}",
                f"{amplitude[name]:.4e}",
            ]
        )
    print(f"{os.path.basename(args.fmu)}, {args.stop:g} s at {args.step:g} s steps, best of {args.rounds}")
    print("| " + " | ".join(lines[0]) + " |")
    print("|" + "---|" * len(lines[0]))
    for line in lines[1:]:
        print("| " + " | ".join(line) + " |")
    if args.csv:
        # Whole or not at all: written beside, then moved.
        folder = os.path.dirname(os.path.abspath(args.csv))
        with tempfile.NamedTemporaryFile("w", dir=folder, delete=False, newline="") as f:
            csv.writer(f).writerows(lines)
        os.replace(f.name, args.csv)


if __name__ == "__main__":
    main()
