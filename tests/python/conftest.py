"""Shared fixtures of the Python tests: where the FMUs, the SSP package and the `wrist`
command are.

The FMUs, the robot-arm FMU (pythonfmu) and `WristOnArm.ssp` are built by `cargo run
--release -p build-tools -- test` (or `-- ssp --out target/fmu`) before pytest runs, with the
code the main job builds out/ with; a missing file is a failure, never a skip.
"""

import os
import pathlib

import pytest

ROOT = pathlib.Path(__file__).resolve().parents[2]
FMU_DIR = pathlib.Path(os.environ.get("WRIST_FMU_DIR", ROOT / "target" / "fmu"))
WRIST = ROOT / "target" / "release" / "wrist"


def _existing(path: pathlib.Path) -> pathlib.Path:
    if not path.is_file():
        pytest.fail(
            f"{path} is missing: build it with `cargo run --release -p build-tools -- ssp --out {FMU_DIR}`"
        )
    return path


@pytest.fixture(scope="session")
def fmu2() -> pathlib.Path:
    return _existing(FMU_DIR / "VibratoryWrist-fmi2.fmu")


@pytest.fixture(scope="session")
def fmu3() -> pathlib.Path:
    return _existing(FMU_DIR / "VibratoryWrist-fmi3.fmu")


@pytest.fixture(scope="session")
def wrist() -> pathlib.Path:
    return _existing(WRIST)


@pytest.fixture(scope="session")
def arm_fmu() -> pathlib.Path:
    """The robot arm of examples/robot_arm, an FMU made by another tool (pythonfmu)."""
    return _existing(FMU_DIR / "RobotArm.fmu")


@pytest.fixture(scope="session")
def ssp() -> pathlib.Path:
    """WristOnArm.ssp: the wrist and the robot arm as an SSP 1.0 system."""
    return _existing(FMU_DIR / "WristOnArm.ssp")


@pytest.fixture(scope="session")
def calibrated_rig() -> pathlib.Path:
    """The `wrist identify --calibrated` output the package's calibrated variant is made of."""
    return _existing(FMU_DIR / "system" / "calibrated.toml")
