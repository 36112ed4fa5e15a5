"""What a new user does first, as the README says it: the README's fmpy snippet, extracted
from the README and run as it stands (so the two cannot drift), and an FMU error that fmpy
shows without `debug_logging`.
"""

import pathlib
import re
import shutil
import subprocess
import sys

import pytest
from fmpy import simulate_fmu

ROOT = pathlib.Path(__file__).resolve().parents[2]


def readme_snippet(heading="### Use the FMU from Python (fmpy)") -> str:
    """The first ```python block of the README after `heading` (the fmpy section)."""
    readme = (ROOT / "README.md").read_text()
    section = readme[readme.index(heading):]
    match = re.search(r"```python\n(.*?)```", section, re.S)
    assert match, "no python block in the README's fmpy section"
    return match.group(1)


def test_the_readme_fmpy_snippet_runs_verbatim_without_warnings(fmu2, tmp_path):
    snippet = readme_snippet()
    assert "out/VibratoryWrist-fmi2.fmu" in snippet
    (tmp_path / "out").mkdir()
    shutil.copy(fmu2, tmp_path / "out" / "VibratoryWrist-fmi2.fmu")
    (tmp_path / "snippet.py").write_text(snippet)
    run = subprocess.run(
        [sys.executable, "snippet.py"], cwd=tmp_path, capture_output=True, text=True
    )
    assert run.returncode == 0, run.stderr
    output = run.stdout + run.stderr
    assert "Warning" not in output and "missing input" not in output, output
    value = float(re.search(r"x\.position at 2 s: (\S+) m", run.stdout).group(1))
    # 1 mm reference with a 10 N load pushing +x: near 1 mm, inside the stroke.
    assert 0.5e-3 < value < 2e-3, value


def test_the_readme_model_exchange_snippet_agrees_with_co_simulation(fmu2, tmp_path):
    snippet = readme_snippet("**Model Exchange or co-simulation?**")
    assert 'fmi_type="ModelExchange"' in snippet
    (tmp_path / "out").mkdir()
    shutil.copy(fmu2, tmp_path / "out" / "VibratoryWrist-fmi2.fmu")
    (tmp_path / "snippet.py").write_text(snippet)
    run = subprocess.run(
        [sys.executable, "snippet.py"], cwd=tmp_path, capture_output=True, text=True
    )
    assert run.returncode == 0, run.stderr
    assert "Warning" not in run.stdout + run.stderr, run.stdout + run.stderr
    value = float(re.search(r"max \|x_ME - x_CS\|: (\S+) m", run.stdout).group(1))
    # CVode at 1e-6 against the event solver at its default 1e-4: the README's "about 3e-7".
    assert value < 1e-6, value


@pytest.mark.parametrize("which", ["fmu2", "fmu3"])
def test_an_fmu_error_is_in_fmpys_log_without_debug_logging(which, request):
    fmu = request.getfixturevalue(which)
    messages = []

    def logger(*args):
        # FMI 2: (environment, instance, status, category, message);
        # FMI 3: (environment, status, category, message).
        messages.append(args[-1].decode() if isinstance(args[-1], bytes) else str(args[-1]))

    with pytest.raises(Exception) as error:
        simulate_fmu(str(fmu), stop_time=0.1, start_values={"x.mass": -1.0}, logger=logger)
    assert "status 3" in str(error.value) or "error" in str(error.value).lower()
    assert any(
        "x.mass = -1 is outside its range [0.001, 1000] kg" in m for m in messages
    ), messages
