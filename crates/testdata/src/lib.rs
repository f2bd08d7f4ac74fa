//! Where antnav's tests and benchmarks find their data: the repository's own files
//! (`worlds/`, `robots/`) and the optional reference data of `../shared/bench-data` beside the
//! repository (MovingAI maps and scenarios, the classic ACO maps).
//!
//! Tests and benchmarks that read `../shared` must still pass without it: [`bench_data`]
//! returns `None` and prints a note naming the missing folder, and the caller skips. This
//! crate is a dev-dependency only; no library reads files through it.

use std::path::{Path, PathBuf};

/// The repository root (two levels above this crate).
pub fn repo_root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../..")
}

/// A file or folder of the repository, by its path from the root.
pub fn repo_file(relative: &str) -> PathBuf {
    repo_root().join(relative)
}

/// The folder `../shared/bench-data/<sub>` beside the repository, or `None` after printing
/// a note (to stderr) when it is absent, for `what` (the checks that are skipped).
pub fn bench_data(sub: &str, what: &str) -> Option<PathBuf> {
    let dir = repo_root().join("../shared/bench-data").join(sub);
    if dir.is_dir() {
        Some(dir)
    } else {
        eprintln!("note: {} absent; {what} skipped", dir.display());
        None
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
    fn a_missing_bench_folder_is_none() {
        assert_eq!(bench_data("no-such-folder", "nothing"), None);
    }
}
