//! Where antnav's tests and benchmarks find their data: the repository's own files
//! (`worlds/`, `robots/`) and the optional reference data of `../shared/bench-data` beside the
//! repository (MovingAI maps and scenarios, the classic ACO maps), or of the folder named by
//! `ANTNAV_BENCH_DATA`.
//!
//! The suite must be complete without `../shared`, and must never pass a check it did not make:
//! tests that need the data are `#[ignore = "needs ../shared/bench-data/..."]`, so `cargo test`
//! lists them as ignored, and take their folder from [`require_bench_data`], which fails when
//! it is absent (run them with `cargo test -- --include-ignored`). Benchmarks use
//! [`bench_data`], which returns `None` after a note, unless `ANTNAV_REQUIRE_BENCH_DATA=1`
//! (set by `.ci/run`) makes absence a failure there too. This crate is a dev-dependency only;
//! no library reads files through it.

use std::path::{Path, PathBuf};

/// The repository root (two levels above this crate).
pub fn repo_root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../..")
}

/// A file or folder of the repository, by its path from the root.
pub fn repo_file(relative: &str) -> PathBuf {
    repo_root().join(relative)
}

/// The environment variable naming the bench-data folder (default `../shared/bench-data`
/// beside the repository).
pub const BENCH_DATA_ENV: &str = "ANTNAV_BENCH_DATA";

/// The environment variable that, set to `1`, makes absent bench data a failure everywhere.
pub const REQUIRE_ENV: &str = "ANTNAV_REQUIRE_BENCH_DATA";

/// The bench-data folder: `$ANTNAV_BENCH_DATA` when set, else `../shared/bench-data`.
pub fn bench_data_root() -> PathBuf {
    match std::env::var_os(BENCH_DATA_ENV) {
        Some(dir) if !dir.is_empty() => PathBuf::from(dir),
        _ => repo_root().join("../shared/bench-data"),
    }
}

/// Whether `ANTNAV_REQUIRE_BENCH_DATA=1`.
pub fn bench_data_required() -> bool {
    std::env::var(REQUIRE_ENV).is_ok_and(|v| v.trim() == "1")
}

/// Where `<root>/<sub>` is, or why it is not usable.
fn locate(sub: &str) -> Result<PathBuf, String> {
    let dir = bench_data_root().join(sub);
    if dir.is_dir() {
        Ok(dir)
    } else {
        Err(format!(
            "{} absent (set {BENCH_DATA_ENV} to the bench-data folder)",
            dir.display()
        ))
    }
}

/// The folder `<bench data>/<sub>` for a benchmark, or `None` after printing a note (to
/// stderr) when it is absent, for `what` (the checks that are skipped).
///
/// # Panics
/// When the folder is absent and `ANTNAV_REQUIRE_BENCH_DATA=1`.
pub fn bench_data(sub: &str, what: &str) -> Option<PathBuf> {
    match locate(sub) {
        Ok(dir) => Some(dir),
        Err(why) if bench_data_required() => panic!("{why}; {REQUIRE_ENV}=1 requires it"),
        Err(why) => {
            eprintln!("note: {why}; {what} skipped");
            None
        }
    }
}

/// The folder `<bench data>/<sub>` for a test marked `#[ignore = "needs ..."]`.
///
/// # Panics
/// Always when the folder is absent: such a test runs only when asked for
/// (`--include-ignored`), and a check that was asked for and not made must not pass.
pub fn require_bench_data(sub: &str) -> PathBuf {
    match locate(sub) {
        Ok(dir) => dir,
        Err(why) => panic!("{why}: this test needs it"),
    }
}

/// The files of `dir` whose extension is `ext` (without the dot), sorted by path.
pub fn files_with(dir: &Path, ext: &str) -> std::io::Result<Vec<PathBuf>> {
    let mut files = Vec::new();
    for entry in std::fs::read_dir(dir)? {
        let path = entry?.path();
        if path.extension().is_some_and(|e| e == ext) {
            files.push(path);
        }
    }
    files.sort();
    Ok(files)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_root_holds_the_workspace_and_its_worlds() {
        assert!(repo_file("Cargo.toml").is_file());
        let worlds = files_with(&repo_file("worlds"), "txt").unwrap_or_default();
        assert!(
            worlds
                .iter()
                .any(|p| p.ends_with("worlds/sim1_traps_20x20.txt")),
            "{worlds:?}"
        );
        // Sorted.
        assert!(worlds.windows(2).all(|w| w[0] <= w[1]));
        assert!(files_with(&repo_file("no-such-folder"), "txt").is_err());
    }

    #[test]
    fn a_missing_bench_folder_is_none_or_a_failure_when_required() {
        if bench_data_required() {
            let r = std::panic::catch_unwind(|| bench_data("no-such-folder", "nothing"));
            assert!(r.is_err());
        } else {
            assert_eq!(bench_data("no-such-folder", "nothing"), None);
        }
        let r = std::panic::catch_unwind(|| require_bench_data("no-such-folder"));
        assert!(r.is_err(), "a test that needs absent data must fail");
    }
}
