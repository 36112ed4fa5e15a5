"""Couples the robot-arm FMU (pythonfmu) with the vibratory-wrist FMU at a fixed
communication step and writes the signals as CSV and a PNG.

    python examples/robot_arm/cosimulate.py --wrist out/VibratoryWrist-fmi2.fmu \
        --arm RobotArm.fmu --out out/robot_arm

Each communication step (Jacobi): the arm's `x.ref`, `y.ref`, `x.load`, `y.load` go to the
wrist's inputs of the same names, the wrist's `x.position`, `y.position` to the arm's inputs,
then both FMUs step from t to t + h. The wrist may be the FMI 2.0 or the FMI 3.0 FMU.
"""

import argparse
import csv
import pathlib
import shutil
import tempfile

import numpy as np
from fmpy import extract, read_model_description
from fmpy.fmi2 import FMU2Slave
from fmpy.fmi3 import FMU3Slave

ARM_TO_WRIST = ["x.ref", "y.ref", "x.load", "y.load"]
WRIST_TO_ARM = ["x.position", "y.position"]
RECORDED_ARM = ["desired.x", "desired.y", "tip.x", "tip.y", "effector.x", "effector.y"]


class Unit:
    """One FMU instance behind a uniform get/set/step interface."""

    def __init__(self, path, name, start=0.0, stop=None):
        self.md = read_model_description(str(path))
        self.dir = extract(str(path))
        self.vr = {v.name: v.valueReference for v in self.md.modelVariables}
        self.integer = {v.name for v in self.md.modelVariables if v.type in ("Integer", "Int32")}
        identifier = self.md.coSimulation.modelIdentifier
        self.fmi3 = self.md.fmiVersion.startswith("3")
        cls = FMU3Slave if self.fmi3 else FMU2Slave
        self.fmu = cls(guid=self.md.guid, unzipDirectory=self.dir, modelIdentifier=identifier,
                       instanceName=name)
        self.fmu.instantiate()
        if self.fmi3:
            self.start, self.stop = start, stop
        else:
            self.fmu.setupExperiment(startTime=start, stopTime=stop)

    def enter_initialization(self):
        if self.fmi3:
            self.fmu.enterInitializationMode(startTime=self.start, stopTime=self.stop)
        else:
            self.fmu.enterInitializationMode()

    def set(self, values):
        reals = [n for n in values if n not in self.integer]
        integers = [n for n in values if n in self.integer]
        set_real = self.fmu.setFloat64 if self.fmi3 else self.fmu.setReal
        set_integer = self.fmu.setInt32 if self.fmi3 else self.fmu.setInteger
        if reals:
            set_real([self.vr[n] for n in reals], [float(values[n]) for n in reals])
        if integers:
            set_integer([self.vr[n] for n in integers], [int(values[n]) for n in integers])

    def get(self, names):
        vrs = [self.vr[n] for n in names]
        values = self.fmu.getFloat64(vrs) if self.fmi3 else self.fmu.getReal(vrs)
        return dict(zip(names, values))

    def step(self, t, h):
        self.fmu.doStep(currentCommunicationPoint=t, communicationStepSize=h)

    def close(self):
        self.fmu.terminate()
        self.fmu.freeInstance()
        shutil.rmtree(self.dir, ignore_errors=True)


def cosimulate(wrist_fmu, arm_fmu, stop=2.0, step=1e-3, arm_parameters=None, wrist_parameters=None):
    """The coupled run: a dict of equally long arrays, one per signal, with `time`."""
    arm = Unit(arm_fmu, "arm", stop=stop)
    wrist = Unit(wrist_fmu, "wrist", stop=stop)
    for unit in (arm, wrist):
        unit.enter_initialization()
    if arm_parameters:
        arm.set(arm_parameters)
    if wrist_parameters:
        wrist.set(wrist_parameters)
    arm.fmu.exitInitializationMode()
    wrist.set(arm.get(ARM_TO_WRIST))
    wrist.fmu.exitInitializationMode()
    rows = []
    n = round(stop / step)
    for k in range(n + 1):
        t = k * step
        from_arm = arm.get(ARM_TO_WRIST + RECORDED_ARM)
        from_wrist = wrist.get(WRIST_TO_ARM)
        rows.append({"time": t, **from_arm, **from_wrist})
        if k == n:
            break
        wrist.set({name: from_arm[name] for name in ARM_TO_WRIST})
        arm.set(from_wrist)
        arm.step(t, step)
        wrist.step(t, step)
    arm.close()
    wrist.close()
    return {name: np.array([row[name] for row in rows]) for name in rows[0]}


def write_csv(path, signals):
    names = list(signals)
    with open(path, "w", newline="") as f:
        w = csv.writer(f)
        w.writerow(names)
        w.writerows(zip(*(signals[n] for n in names)))


def plot(path, signals):
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    t = signals["time"]
    fig, axes = plt.subplots(3, 1, figsize=(9, 9), sharex=True)
    for axis, ax in zip("xy", axes[:2]):
        ax.plot(t, 1e3 * signals[f"{axis}.ref"], label=f"{axis}.ref: arm's tracking error")
        ax.plot(t, 1e3 * signals[f"{axis}.position"], lw=0.7, label=f"{axis}.position: wrist")
        ax.set_ylabel("mm")
        ax.legend(loc="upper right")
        ax.grid(True)
    axes[2].plot(t, signals["x.load"], label="x.load")
    axes[2].plot(t, signals["y.load"], label="y.load")
    axes[2].set_ylabel("N (inertial load of the tip)")
    axes[2].set_xlabel("time (s)")
    axes[2].legend(loc="upper right")
    axes[2].grid(True)
    fig.suptitle("Robot arm (pythonfmu) carrying the vibratory wrist (FMU), co-simulated")
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--wrist", required=True, type=pathlib.Path)
    parser.add_argument("--arm", required=True, type=pathlib.Path)
    parser.add_argument("--out", required=True, type=pathlib.Path)
    parser.add_argument("--stop", type=float, default=2.0)
    parser.add_argument("--step", type=float, default=1e-3)
    parser.add_argument("--follow-error", type=float, default=1.0)
    args = parser.parse_args()
    signals = cosimulate(args.wrist, args.arm, args.stop, args.step,
                         {"follow_error": args.follow_error})
    args.out.mkdir(parents=True, exist_ok=True)
    write_csv(args.out / "robot_arm.csv", signals)
    plot(args.out / "robot_arm.png", signals)
    print(f"wrote {args.out / 'robot_arm.csv'} and {args.out / 'robot_arm.png'}")


if __name__ == "__main__":
    main()
