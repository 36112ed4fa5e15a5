"""The wrist in a system: `WristOnArm.ssp` (built by build-tools with the main job's code) is
valid SSP 1.0, says what the FMUs and the calibrated rig say, and engines that nobody here
wrote (libcosim, fmpy.ssp, ecos) run it like the in-house master of
examples/robot_arm/cosimulate.py, with the robot-arm test's physics holding through libcosim.
"""

import subprocess
import sys
import tomllib
import zipfile

import numpy as np
import pytest
from fmpy import read_model_description
from fmpy.ssp.ssd import read_ssd, read_ssv

from test_robot_arm import (
    EXAMPLE,
    LOAD_ONLY,
    REFERENCE_ONLY,
    assert_the_load_pushes_the_wrist_along_the_load,
    assert_the_wrist_follows_the_arms_tracking_error,
    cosimulate,
    inner,
    mean_position,
)

import ssp_engines  # noqa: E402  (examples/robot_arm, put on the path by test_robot_arm)

VARIANTS = {"SystemStructure.ssd": "resources/fig7.ssv", "Calibrated.ssd": "resources/calibrated.ssv"}
# Share of the vibration amplitude an engine's positions may differ from the in-house master's
# (the bound). Both are fixed-step Jacobi masters at the same 1 ms step; libcosim's
# time is integer nanoseconds, so its step ends can differ from k * 1 ms by an ulp.
ENGINE_TOLERANCE = 0.01


def packaged_fmu(ssp, name, tmp_path):
    with zipfile.ZipFile(ssp) as z:
        path = tmp_path / name
        path.write_bytes(z.read(f"resources/{name}"))
    return path


@pytest.mark.parametrize("variant", VARIANTS)
def test_the_package_validates_against_the_ssp_schemas(ssp, variant):
    with ssp_engines.as_default(ssp, variant) as package:
        ssd = read_ssd(str(package), validate=True)  # raises on a schema error
        (binding,) = [b for c in ssd.system.elements for b in c.parameterBindings]
        assert binding.source == VARIANTS[variant]
        read_ssv(str(package), resource=binding.source, validate=True)
    assert {c.name: c.source for c in ssd.system.elements} == {
        "arm": "resources/RobotArm.fmu",
        "wrist": "resources/VibratoryWrist-fmi2.fmu",
    }
    connections = {(c.startElement, c.startConnector, c.endElement, c.endConnector)
                   for c in ssd.system.connections}
    assert connections == {
        *(("arm", name, "wrist", name) for name in ["x.ref", "y.ref", "x.load", "y.load"]),
        *(("wrist", name, "arm", name) for name in ["x.position", "y.position"]),
    }
    units = {u.name: (u.kg, u.m, u.s) for u in ssd.units}
    assert units["N"] == (1, 1, -2) and units["m"] == (0, 1, 0)
    assert ssp_engines.step_of(ssp, variant) == 1e-3


def connector_units(ssp, component):
    """{connector: (kind, unit)} of a component of the package's default SSD (read here with
    lxml, apart from the reader the engines use)."""
    from lxml import etree

    with zipfile.ZipFile(ssp) as z:
        root = etree.fromstring(z.read("SystemStructure.ssd"))
    ns = {"ssd": "http://ssp-standard.org/SSP1/SystemStructureDescription",
          "ssc": "http://ssp-standard.org/SSP1/SystemStructureCommon"}
    (element,) = root.xpath(f"//ssd:Component[@name='{component}']", namespaces=ns)
    return {c.get("name"): (c.get("kind"), c.find("ssc:Real", ns).get("unit"))
            for c in element.xpath("ssd:Connectors/ssd:Connector", namespaces=ns)}


def test_the_connectors_are_the_fmus_inputs_and_outputs_with_their_units(ssp, tmp_path):
    wrist = read_model_description(str(packaged_fmu(ssp, "VibratoryWrist-fmi2.fmu", tmp_path)))
    expected = {v.name: (v.causality, v.unit) for v in wrist.modelVariables
                if v.causality in ("input", "output")}
    assert connector_units(ssp, "wrist") == expected
    assert expected["x.load"] == ("input", "N") and expected["x.position"] == ("output", "m")
    arm = read_model_description(str(packaged_fmu(ssp, "RobotArm.fmu", tmp_path)))
    arm_connectors = connector_units(ssp, "arm")
    assert set(arm_connectors) == {v.name for v in arm.modelVariables if v.causality in ("input", "output")}
    # pythonfmu declares no units: the connected ones take the wrist's.
    for name in ["x.ref", "x.load", "x.position"]:
        assert arm_connectors[name][1] == expected[name][1], name
    assert arm_connectors["tip.x"] == ("output", None)


def values_of(parameter_set):
    return {p.name: (int(p.value) if p.type == "Integer" else float(p.value))
            for p in parameter_set.parameters}


def test_the_parameter_sets_are_the_fig7_rig_and_the_calibrated_rig(ssp, calibrated_rig, tmp_path):
    # Fig. 7: the defaults, which are the start values of the FMU's own model description.
    wrist = read_model_description(str(packaged_fmu(ssp, "VibratoryWrist-fmi2.fmu", tmp_path)))
    starts = {v.name: (int(v.start) if v.type == "Integer" else float(v.start))
              for v in wrist.modelVariables if v.causality == "parameter"}
    fig7 = values_of(read_ssv(str(ssp), resource="resources/fig7.ssv"))
    assert fig7 == starts
    # Calibrated: exactly the `wrist identify --calibrated` TOML, which sets the parameters
    # the calibration changed and leaves every other one at its default.
    calibrated = values_of(read_ssv(str(ssp), resource="resources/calibrated.ssv"))
    toml = tomllib.loads(calibrated_rig.read_text())["parameters"]
    assert toml and all(fig7[k] != v for k, v in toml.items())
    assert calibrated == {**fig7, **toml}
    changed = sorted(k for k in fig7 if fig7[k] != calibrated[k])
    print("calibrated differs from Fig. 7 in", changed)
    assert "x.coulomb_friction" in changed


def vibration_amplitude(s):
    """Half the peak-to-peak of x about its mean position (a carrier period's average)."""
    inside = inner(s)
    return 0.5 * np.ptp((s["x.position"] - mean_position(s, "x"))[inside])


def deviation(engine, master):
    """Largest difference of the positions, as a share of the master's vibration amplitude;
    the engines start their signals at t = h, the master at 0."""
    assert np.allclose(engine["time"], master["time"][1:], rtol=0, atol=1e-9)
    amplitude = vibration_amplitude(master)
    assert amplitude > 0.2e-3  # the wrist vibrates: about 0.7 mm at the Fig. 7 rig
    return max(np.abs(engine[f"{a}.position"] - master[f"{a}.position"][1:]).max() / amplitude
               for a in "xy")


@pytest.fixture(scope="module")
def master(ssp, tmp_path_factory):
    """The in-house master on the package's own FMUs: 2 s, the Fig. 7 rig."""
    tmp = tmp_path_factory.mktemp("fmus")
    wrist = packaged_fmu(ssp, "VibratoryWrist-fmi2.fmu", tmp)
    arm = packaged_fmu(ssp, "RobotArm.fmu", tmp)
    return wrist, arm, cosimulate(wrist, arm)


@pytest.mark.parametrize("engine", ["libcosim", "fmpy", "ecos"])
def test_the_engine_runs_the_package_like_the_in_house_master(engine, ssp, master):
    s = ssp_engines.ENGINES[engine](ssp, stop=2.0)
    assert len(s["time"]) == 2000 and s["time"][-1] == pytest.approx(2.0)
    d = deviation(s, master[2])
    print(f"{engine}: positions within {d:.2e} of the vibration amplitude of the in-house master")
    assert d <= ENGINE_TOLERANCE


def test_through_libcosim_the_tip_load_pushes_the_wrist_along_the_load(ssp):
    overrides = {("arm", k): v for k, v in LOAD_ONLY.items()}
    assert_the_load_pushes_the_wrist_along_the_load(ssp_engines.run_libcosim(ssp, 2.0, overrides), "libcosim")


def test_through_libcosim_the_wrist_follows_the_arms_tracking_error(ssp):
    overrides = {("arm", k): v for k, v in REFERENCE_ONLY.items()}
    s = ssp_engines.run_libcosim(ssp, 2.0, overrides)
    assert_the_wrist_follows_the_arms_tracking_error(s, "libcosim")


def test_the_calibrated_variant_runs_the_calibrated_rig(ssp, master):
    wrist, arm, fig7 = master
    calibrated = values_of(read_ssv(str(ssp), resource="resources/calibrated.ssv"))
    reference = cosimulate(wrist, arm, wrist_parameters=calibrated)
    for engine in ["libcosim", "ecos"]:
        s = ssp_engines.ENGINES[engine](ssp, 2.0, variant="Calibrated.ssd")
        d = deviation(s, reference)
        print(f"{engine}, Calibrated.ssd: within {d:.2e} of the vibration amplitude")
        assert d <= ENGINE_TOLERANCE
    # The rig matters: the Fig. 7 run is not the calibrated one.
    assert deviation(s, fig7) > 10 * ENGINE_TOLERANCE


def test_the_engines_script_writes_csv(ssp, tmp_path):
    out = tmp_path / "libcosim.csv"
    subprocess.run([sys.executable, str(EXAMPLE / "ssp_engines.py"), "--engine", "libcosim", "--ssp", str(ssp),
                    "--out", str(out), "--stop", "0.1", "--set", "arm.follow_error=0"], check=True)
    header, *rows = out.read_text().splitlines()
    assert header.split(",")[0] == "time" and "x.position" in header.split(",")
    assert len(rows) == 100
    column = header.split(",").index("x.ref")
    assert all(float(r.split(",")[column]) == 0.0 for r in rows)
