//! Links the unwinder statically, so the FMU's shared library needs nothing beyond glibc
//! (libc, libm, the dynamic loader) at run time and runs on any x86_64 Linux host.
//!
//! Rust's standard library on `*-linux-gnu` asks for `-lgcc_s` (the unwinder that catching
//! panics needs). A `libgcc_s.a` that is GCC's static unwinder `libgcc_eh.a`, in a folder
//! searched before the system's, makes that request link statically. The cdylib's version
//! script exports only the `fmi2*`/`fmi3*` functions, so the unwinder's symbols stay private
//! and cannot clash with a `libgcc_s.so.1` that the importer's process has loaded.
//! `panic = "abort"` is no option: every FMI function must catch panics.

use std::path::PathBuf;
use std::process::Command;

fn main() {
    println!("cargo:rerun-if-changed=build.rs");
    let target = std::env::var("TARGET").unwrap_or_default();
    if !target.ends_with("-linux-gnu") {
        return;
    }
    let compiler = std::env::var("CC").unwrap_or_else(|_| "cc".to_string());
    let Ok(output) = Command::new(&compiler)
        .arg("-print-file-name=libgcc_eh.a")
        .output()
    else {
        println!("cargo:warning=cannot run {compiler}: the unwinder stays dynamic (libgcc_s.so.1)");
        return;
    };
    let archive = PathBuf::from(String::from_utf8_lossy(&output.stdout).trim());
    if !archive.is_absolute() || !archive.is_file() {
        println!("cargo:warning=libgcc_eh.a not found: the unwinder stays dynamic (libgcc_s.so.1)");
        return;
    }
    let folder =
        PathBuf::from(std::env::var("OUT_DIR").expect("cargo sets OUT_DIR")).join("unwind");
    std::fs::create_dir_all(&folder).expect("OUT_DIR is writable");
    let link = folder.join("libgcc_s.a");
    let _ = std::fs::remove_file(&link);
    std::fs::copy(&archive, &link).expect("copy libgcc_eh.a");
    println!("cargo:rustc-link-search=native={}", folder.display());
}
