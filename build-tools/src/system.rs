//! The wrist in a system: `WristOnArm.ssp`, an SSP 1.0 package of the wrist's FMI 2.0 FMU
//! coupled with a robot-arm FMU that another tool made (pythonfmu, from
//! `examples/robot_arm/robot_arm.py`), for SSP engines (libcosim, fmpy.ssp, ecos).
//!
//! Package layout:
//! - `SystemStructure.ssd`, the default variant: the wrist at the Fig. 7 rig
//!   (`resources/fig7.ssv`);
//! - `Calibrated.ssd`, the variant of the same system with the calibrated rig
//!   (`resources/calibrated.ssv`). SSP 1.0 applies every parameter binding of a component,
//!   later ones overriding earlier ones, so two rigs are two variants, not two bindings;
//! - `resources/`: both FMUs and both parameter sets.
//!
//! The SSD text comes from `vibratory_wrist::fmi::ssp` (the wrist's connectors and units
//! from the variable table, the arm's from its modelDescription.xml).
//!
//! The calibrated rig is what `wrist identify --calibrated` makes of a record: the main job
//! has no measured wrist record, so it simulates one (`record`) from a rig whose x friction
//! is off the Fig. 7 values, and identifies that.

use build_tools::error::{fail, ToolError};
use std::io::Read;
use std::path::{Path, PathBuf};

use vibratory_wrist::fmi::model_description::DEFAULT_STOP;
use vibratory_wrist::fmi::ssp::{self, Component, Interface, System};
use vibratory_wrist::io::rig;
use vibratory_wrist::model::Inputs;
use vibratory_wrist::simulation::{self, Configuration, InputSignal, InputTable};

/// File name of the package.
pub const PACKAGE: &str = "WristOnArm.ssp";
/// Communication step of the default experiment, s: the one of the in-house master
/// (`examples/robot_arm/cosimulate.py`), which the engines' results are compared with.
const STEP: f64 = 1e-3;
const WRIST: &str = "wrist";
const ARM: &str = "arm";

/// What `all`, `test` and `ssp` build next to the FMUs in `out`: `out/WristOnArm.ssp` with
/// the arm FMU `arm`, or the robot arm built with pythonfmu (of the venv) into `out`; and
/// with the calibrated rig `calibrated`, or the one identified from the main job's record
/// (in `out/system/`).
pub fn build(
    root: &Path,
    out: &Path,
    arm: Option<&Path>,
    calibrated: Option<&Path>,
) -> Result<PathBuf, ToolError> {
    let arm = match arm {
        Some(path) => path.to_path_buf(),
        None => {
            let pythonfmu = super::venv(root)?.join("bin/pythonfmu");
            let script = root.join("examples/robot_arm/robot_arm.py");
            super::run(
                out,
                path_str(&pythonfmu)?,
                &["build", "-f", path_str(&script)?, "-d", path_str(out)?],
            )?;
            out.join("RobotArm.fmu")
        }
    };
    let calibrated = match calibrated {
        Some(path) => path.to_path_buf(),
        None => calibrated_rig(root, &out.join("system"))?,
    };
    let package = out.join(PACKAGE);
    write_package(
        &out.join("VibratoryWrist-fmi2.fmu"),
        &arm,
        &calibrated,
        &package,
    )?;
    Ok(package)
}

fn path_str(path: &Path) -> Result<&str, ToolError> {
    path.to_str()
        .ok_or_else(|| format!("{}: not a UTF-8 path", path.display()).into())
}

/// The rig the main job's record comes from: the Fig. 7 rig with the x seal's friction as a
/// worn one might have it (Coulomb +20 %, viscous +25 %), which the calibration should find.
fn record_rig() -> Configuration {
    let mut c = Configuration::default();
    let x = c.params.axis_mut(0);
    x.coulomb_friction *= 1.2;
    x.viscous_friction *= 1.25;
    c
}

/// Length of the record, s, and its sampling interval (the paper's rig samples at 3 ms).
const RECORD_DURATION: f64 = 2.4;
const RECORD_INTERVAL: f64 = 3e-3;

/// x reference of the record: steps of a few tenths of a millimetre every 0.6 s (mm).
fn record_reference(t: f64) -> f64 {
    const LEVELS: [f64; 4] = [0.0, 1.0, -0.5, 0.5];
    1e-3 * LEVELS[((t / 0.6) as usize).min(LEVELS.len() - 1)]
}

/// Simulates the record rig and writes `dir/record.csv` (time, x.ref, x.position on the 3 ms
/// grid; the simulation is driven by the linear interpolation of exactly these samples, as
/// the identification will be), `dir/fig7.toml` (the rig the identification starts from)
/// and `dir/record-rig.toml`; then `wrist identify --calibrated dir/calibrated.toml`.
fn calibrated_rig(root: &Path, dir: &Path) -> Result<PathBuf, ToolError> {
    std::fs::create_dir_all(dir).map_err(|e| format!("{}: {e}", dir.display()))?;
    let samples = (RECORD_DURATION / RECORD_INTERVAL).round() as usize;
    let times: Vec<f64> = (0..=samples)
        .map(|k| RECORD_DURATION * k as f64 / samples as f64)
        .collect();
    let inputs: Vec<Inputs> = times
        .iter()
        .map(|&t| {
            let mut i = Inputs::default();
            i.axes[0].reference = record_reference(t);
            i
        })
        .collect();
    let table = InputTable::new(times, inputs);
    let rig = record_rig();
    let trajectory = simulation::simulate(
        rig.params,
        rig.solver,
        &table,
        RECORD_DURATION,
        RECORD_INTERVAL,
    )
    .expect("the record rig stays in the model's domain");
    let mut csv = String::from("time,x.ref,x.position\n");
    for (t, o) in trajectory.times.iter().zip(&trajectory.outputs) {
        let reference = table.at(*t).axes[0].reference;
        csv += &format!("{t},{reference},{}\n", o.axes[0].position);
    }
    let write = |name: &str, text: &str| {
        let path = dir.join(name);
        std::fs::write(&path, text).map_err(|e| format!("{}: {e}", path.display()))
    };
    write("record.csv", &csv)?;
    write(
        "record-rig.toml",
        &rig::to_toml(
            &rig,
            "The rig build-tools simulated record.csv from: the Fig. 7 rig, x Coulomb friction +20 %, x viscous friction +25 %",
        ),
    )?;
    write(
        "fig7.toml",
        &rig::to_toml(&Configuration::default(), "The Fig. 7 rig (the defaults)"),
    )?;
    super::cargo_build(root, &["--bin", "wrist"])?;
    let wrist = root.join("target/release/wrist");
    let calibrated = dir.join("calibrated.toml");
    super::run(
        dir,
        path_str(&wrist)?,
        &[
            "identify",
            "--data",
            "record.csv",
            "--config",
            "fig7.toml",
            "--calibrated",
            "calibrated.toml",
            "--report",
            "identify.json",
        ],
    )?;
    Ok(calibrated)
}

/// The `modelDescription.xml` of the FMU at `path`.
fn model_description(path: &Path) -> Result<String, ToolError> {
    let file = std::fs::File::open(path).map_err(|e| format!("{}: {e}", path.display()))?;
    let mut archive =
        zip::ZipArchive::new(file).map_err(|e| format!("{}: not an FMU: {e}", path.display()))?;
    let mut entry = archive
        .by_name("modelDescription.xml")
        .map_err(|e| format!("{}: no modelDescription.xml: {e}", path.display()))?;
    let mut text = String::new();
    entry
        .read_to_string(&mut text)
        .map_err(|e| format!("{}: modelDescription.xml: {e}", path.display()))?;
    Ok(text)
}

fn file_name(path: &Path) -> Result<String, ToolError> {
    path.file_name()
        .and_then(|n| n.to_str())
        .map(str::to_string)
        .ok_or_else(|| format!("{}: no file name", path.display()).into())
}

/// Writes the package `out` of the wrist FMU `wrist_fmu` (FMI 2.0) coupled with `arm_fmu`
/// (any FMI 2.0 co-simulation FMU with the outputs the wrist's inputs need, see
/// `fmi::ssp::couple`), with the Fig. 7 rig and the rig of the TOML `calibrated` as a
/// second variant.
fn write_package(
    wrist_fmu: &Path,
    arm_fmu: &Path,
    calibrated: &Path,
    out: &Path,
) -> Result<(), ToolError> {
    let wrist_interface = Interface::of_model_description(&model_description(wrist_fmu)?)
        .map_err(|e| format!("{}: {e}", wrist_fmu.display()))?;
    // The package's SSD is written from the variable table; an FMU built from another table
    // would not fit it.
    if wrist_interface != Interface::wrist() {
        return fail(format!(
            "{}: its inputs and outputs are not those of this wrist's variable table; rebuild it (`cargo run --release -p build-tools -- fmu`)",
            wrist_fmu.display()
        ));
    }
    let arm_source = format!("resources/{}", file_name(arm_fmu)?);
    let mut arm = Component {
        name: ARM.into(),
        source: arm_source.clone(),
        interface: Interface::of_model_description(&model_description(arm_fmu)?)
            .map_err(|e| format!("{}: {e}", arm_fmu.display()))?,
        parameters: None,
    };
    let wrist_source = format!("resources/{}", file_name(wrist_fmu)?);
    let mut wrist = Component {
        name: WRIST.into(),
        source: wrist_source.clone(),
        interface: Interface::wrist(),
        parameters: Some("resources/fig7.ssv".into()),
    };
    let connections =
        ssp::couple(&wrist, &mut arm).map_err(|e| format!("{}: {e}", arm_fmu.display()))?;
    let system = |name: &str, rig: &str, wrist: &Component| {
        System {
        name: name.into(),
        description: format!(
            "The vibratory wrist ({rig}) at the tip of a robot arm: the arm's tracking error is the wrist's reference, the tip's inertial load its load"
        ),
        components: vec![arm.clone(), wrist.clone()],
        connections: connections.clone(),
        stop_time: DEFAULT_STOP,
        step: STEP,
    }
    };
    let default =
        ssp::ssd(&system("WristOnArm", "Fig. 7 rig", &wrist)).map_err(|e| e.to_string())?;
    let configuration = rig::load(calibrated).map_err(|e| e.to_string())?;
    wrist.parameters = Some("resources/calibrated.ssv".into());
    let variant = ssp::ssd(&system("WristOnArm-calibrated", "calibrated rig", &wrist))
        .map_err(|e| e.to_string())?;
    let mut entries: Vec<(String, Vec<u8>)> = vec![
        ("SystemStructure.ssd".into(), default.into_bytes()),
        ("Calibrated.ssd".into(), variant.into_bytes()),
        (
            "resources/fig7.ssv".into(),
            ssp::ssv("fig7", &Configuration::default())
                .map_err(|e| e.to_string())?
                .into_bytes(),
        ),
        (
            "resources/calibrated.ssv".into(),
            ssp::ssv("calibrated", &configuration)
                .map_err(|e| e.to_string())?
                .into_bytes(),
        ),
    ];
    for (source, path) in [(wrist_source, wrist_fmu), (arm_source, arm_fmu)] {
        let bytes = std::fs::read(path).map_err(|e| format!("{}: {e}", path.display()))?;
        entries.push((source, bytes));
    }
    super::fmu::zip_into(out, &entries)?;
    eprintln!("build-tools: wrote {}", out.display());
    Ok(())
}
