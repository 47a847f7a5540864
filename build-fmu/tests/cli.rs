//! The packager's command line refuses what it cannot package with a message that names the
//! problem, a non-zero exit, and before it builds or writes anything.
#![cfg(unix)]
#![allow(clippy::expect_used)]

use std::os::unix::fs::PermissionsExt;
use std::path::{Path, PathBuf};
use std::process::{Command, Output};

/// A directory that does not exist yet, unique to the test.
fn fresh_out(test: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("build-fmu-cli-{}-{test}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    d
}

/// A `cargo` for build-fmu (through `CARGO`) that answers `cargo metadata` and refuses to build:
/// what build-fmu refuses, it refuses before building.
fn metadata_only_cargo(dir: &Path) -> PathBuf {
    std::fs::create_dir_all(dir).expect("temporary directory");
    let script = dir.join("cargo");
    std::fs::write(
        &script,
        format!(
            "#!/bin/sh\n[ \"$1\" = metadata ] && exec '{}' \"$@\"\necho \"cargo $1 was called\" >&2\nexit 101\n",
            env!("CARGO")
        ),
    )
    .expect("script written");
    std::fs::set_permissions(&script, std::fs::Permissions::from_mode(0o755)).expect("executable");
    script
}

fn build_fmu(out: &PathBuf, args: &[&str]) -> Output {
    let cargo = metadata_only_cargo(&out.with_extension("cargo"));
    Command::new(env!("CARGO_BIN_EXE_build-fmu"))
        .env("CARGO", cargo)
        .arg("--out")
        .arg(out)
        .args(args)
        .current_dir(env!("CARGO_MANIFEST_DIR"))
        .output()
        .expect("build-fmu runs")
}

fn refused(test: &str, args: &[&str], message: &str) {
    let out = fresh_out(test);
    let r = build_fmu(&out, args);
    let stderr = String::from_utf8_lossy(&r.stderr);
    assert_eq!(r.status.code(), Some(1), "{args:?}: {stderr}");
    assert!(
        stderr.contains(message),
        "{args:?}: expected \"{message}\" in:\n{stderr}"
    );
    assert!(!out.exists(), "{args:?}: the output directory was created");
    let _ = std::fs::remove_dir_all(out.with_extension("cargo"));
}

#[test]
fn a_package_that_is_not_in_the_workspace_is_named() {
    refused(
        "unknown",
        &["nope"],
        "no package \"nope\" in this workspace",
    );
}

#[test]
fn a_package_without_a_cdylib_is_not_an_fmu_crate() {
    refused(
        "no-cdylib",
        &["dynamics"],
        "package \"dynamics\" has no cdylib target, so it is not an FMU crate",
    );
}

#[test]
fn an_unknown_platform_is_refused_before_anything_is_built() {
    refused(
        "platform",
        &["--platforms", "linux64,darwin64"],
        "--platforms: \"darwin64\" is not one this packager builds (linux64, win64)",
    );
    refused(
        "no-platform",
        &["--platforms", " , "],
        "--platforms names no platform",
    );
}

#[test]
fn a_list_of_an_unknown_field_or_role_is_refused() {
    refused(
        "field",
        &["--list", "--field", "package", "--field", "colour"],
        "--field: no field \"colour\"",
    );
    refused(
        "role",
        &["--list", "--with", "hauv"],
        "--with: no role \"hauv\"",
    );
}

#[test]
fn a_bad_argument_is_a_usage_error() {
    let out = fresh_out("usage");
    let r = build_fmu(&out, &["--no-such-flag"]);
    let stderr = String::from_utf8_lossy(&r.stderr);
    assert_eq!(r.status.code(), Some(2), "{stderr}");
    assert!(stderr.contains("--no-such-flag"), "{stderr}");
    assert!(!out.exists());
    let _ = std::fs::remove_dir_all(out.with_extension("cargo"));
}
