//! `envsim fmu` reads every file it packs through a bounded reader: a stream
//! that never ends (`/dev/zero`, also behind a name with the right
//! extension) is refused with the reason, never read until memory runs out.

mod common;

use std::time::{Duration, Instant};

/// Runs `envsim fmu args` and asserts a refusal with `code` naming `needle`,
/// quickly (a bounded read of `/dev/zero` takes well under a second).
fn refused(args: &[&str], code: i32, needle: &str) {
    let t = Instant::now();
    common::fails(args, None, code, needle);
    assert!(
        t.elapsed() < Duration::from_secs(60),
        "envsim {args:?} took {:?}",
        t.elapsed()
    );
}

#[test]
fn every_file_of_fmu_is_read_with_a_bound() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("out.fmu").display().to_string();
    let road = common::data("road.csv");
    let zero_tir = dir.path().join("zero.tir");
    let zero_toml = dir.path().join("zero.toml");
    std::os::unix::fs::symlink("/dev/zero", &zero_tir).unwrap();
    std::os::unix::fs::symlink("/dev/zero", &zero_toml).unwrap();
    let (zt, zp) = (
        zero_tir.display().to_string(),
        zero_toml.display().to_string(),
    );
    refused(
        &["fmu", "--road", "/dev/zero", "-o", &out],
        1,
        "is longer than 1048576 bytes",
    );
    refused(
        &["fmu", "--road", &road, "--tir", &zt, "-o", &out],
        1,
        "NUL",
    );
    refused(
        &["fmu", "--road", &road, "--params", &zp, "-o", &out],
        1,
        "larger than 1048576 bytes",
    );
    // A tyre file is told from a preset by its name in the FMU: a --tir
    // without the extension is a usage error naming the flag.
    refused(
        &["fmu", "--road", &road, "--tir", "/dev/zero", "-o", &out],
        2,
        "--tir \"/dev/zero\"",
    );
    assert!(!dir.path().join("out.fmu").exists());
}
