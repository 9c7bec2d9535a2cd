//! Shared helpers of the integration tests.

use std::path::PathBuf;

/// The real-data folder: `$WELDSCAN_DATA` (default `../shared/data`, relative
/// paths taken from the repository root), or `None` with a skip message.
/// With `WELDSCAN_REQUIRE_DATA=1` (set by `.ci/run`) a missing folder fails
/// the test instead.
pub fn data_dir(test: &str) -> Option<PathBuf> {
    let root = PathBuf::from(env!("CARGO_MANIFEST_DIR"));
    let dir = std::env::var_os("WELDSCAN_DATA")
        .map(PathBuf::from)
        .unwrap_or_else(|| PathBuf::from("../shared/data"));
    let dir = if dir.is_absolute() { dir } else { root.join(dir) };
    if dir.join("kr16-vgroove-2019").is_dir() {
        return Some(dir);
    }
    let message = format!(
        "SKIP {test}: real data not found at {} (set WELDSCAN_DATA to the folder holding kr16-vgroove-2019)",
        dir.display()
    );
    assert!(
        std::env::var("WELDSCAN_REQUIRE_DATA").as_deref() != Ok("1"),
        "{message}"
    );
    eprintln!("{message}");
    None
}
