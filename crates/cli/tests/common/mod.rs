//! What every test of the `antnav` binary needs: the repository's files, the binary, its text.
//! Each test file uses a part of it.
#![allow(dead_code)]

use std::path::PathBuf;
use std::process::{Command, Output};

/// `path` (relative to the repository root) as an absolute path string.
pub fn repo(path: &str) -> String {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("../..")
        .join(path)
        .display()
        .to_string()
}

/// Runs the `antnav` binary with `args`.
pub fn antnav(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_antnav"))
        .args(args)
        .output()
        .expect("the antnav binary runs")
}

/// What the binary wrote to stderr.
pub fn stderr(o: &Output) -> String {
    text(&o.stderr)
}

/// Bytes as text (lossy).
pub fn text(bytes: &[u8]) -> String {
    String::from_utf8_lossy(bytes).into_owned()
}

/// Waits `ms` milliseconds, sends `child` SIGINT (Ctrl-C) and returns what it printed.
pub fn interrupt_after(child: std::process::Child, ms: u64) -> Output {
    std::thread::sleep(std::time::Duration::from_millis(ms));
    let kill = Command::new("kill")
        .args(["-INT", &child.id().to_string()])
        .status()
        .expect("kill runs");
    assert!(kill.success(), "kill -INT failed");
    child.wait_with_output().expect("the child ends")
}
