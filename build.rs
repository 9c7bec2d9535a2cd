//! Detects the real recording so that the tests needing it are compiled as
//! `#[ignore]`d (reported as ignored, not passed) when it is absent:
//! emits `cfg(weldscan_data)` when `$WELDSCAN_DATA` (default
//! `../shared/data`, relative to this folder) holds `kr16-vgroove-2019`.
//! With `WELDSCAN_REQUIRE_DATA=1` (set by `.ci/run` when the data exists) a
//! missing recording fails the build instead. Rebuilt when either variable
//! changes or the folder appears or goes (its parent is watched).

use std::path::PathBuf;

fn main() {
    println!("cargo::rustc-check-cfg=cfg(weldscan_data)");
    println!("cargo::rerun-if-changed=build.rs");
    println!("cargo::rerun-if-env-changed=WELDSCAN_DATA");
    println!("cargo::rerun-if-env-changed=WELDSCAN_REQUIRE_DATA");
    let root = PathBuf::from(std::env::var_os("CARGO_MANIFEST_DIR").expect("cargo sets CARGO_MANIFEST_DIR"));
    let dir = std::env::var_os("WELDSCAN_DATA")
        .map(PathBuf::from)
        .unwrap_or_else(|| PathBuf::from("../shared/data"));
    let dir = if dir.is_absolute() { dir } else { root.join(dir) };
    if dir.is_dir() {
        println!("cargo::rerun-if-changed={}", dir.display());
    }
    if dir.join("kr16-vgroove-2019").is_dir() {
        println!("cargo::rustc-cfg=weldscan_data");
    } else if std::env::var("WELDSCAN_REQUIRE_DATA").as_deref() == Ok("1") {
        panic!(
            "WELDSCAN_REQUIRE_DATA=1 but {} holds no kr16-vgroove-2019",
            dir.display()
        );
    }
}
