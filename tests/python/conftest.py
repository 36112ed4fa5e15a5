"""Shared fixtures of the Python tests: where the FMUs and the `wrist` command are.

The FMUs are built by `cargo run --release -p build-tools -- test` (or `-- fmu --out
target/fmu`) before pytest runs; a missing FMU is a failure, never a skip.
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
            f"{path} is missing: build it with `cargo run --release -p build-tools -- fmu --out {FMU_DIR}`"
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
