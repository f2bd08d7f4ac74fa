//! Every input the fuzzer ever found failing (`regressions/<reader>/`) now reads without a
//! panic, within a second and within the memory bound; and a short seeded run of every reader
//! passes, with its inputs identical on every call (the same seed gives the same bytes).

// Test code: a failed unwrap is a failed test, with its message.
#![allow(clippy::unwrap_used)]

use std::sync::Mutex;
use std::time::Duration;

use antnav_fuzz::alloc::CountingAlloc;
use antnav_fuzz::{READERS, check_one, input, regression_files, run_reader};

#[global_allocator]
static ALLOC: CountingAlloc = CountingAlloc::new();

/// The allocator's peak is one for the process: tests that measure it take turns.
static MEASURING: Mutex<()> = Mutex::new(());

fn measuring() -> std::sync::MutexGuard<'static, ()> {
    MEASURING
        .lock()
        .unwrap_or_else(std::sync::PoisonError::into_inner)
}

#[test]
fn every_regression_input_reads_cleanly() {
    let _turn = measuring();
    let mut replayed = 0;
    for reader in READERS {
        for path in regression_files(reader).unwrap() {
            let bytes = std::fs::read(&path).unwrap();
            let (failure, _, _) = check_one(reader, &bytes, &ALLOC, Duration::from_secs(5));
            assert_eq!(failure, None, "{}", path.display());
            replayed += 1;
        }
    }
    eprintln!("{replayed} regression inputs replayed");
}

#[test]
fn a_short_run_of_every_reader_passes() {
    let _turn = measuring();
    for reader in READERS {
        let corpus = reader.corpus().unwrap();
        assert!(!corpus.is_empty(), "{} has no corpus", reader.name());
        let report = run_reader(reader, &corpus, 1, 300, &ALLOC, Duration::from_secs(5));
        let failures: Vec<_> = report.failures.iter().map(|f| (f.0, &f.1)).collect();
        assert!(failures.is_empty(), "{}: {failures:?}", reader.name());
    }
}

#[test]
fn inputs_are_deterministic_and_varied() {
    let _turn = measuring();
    let corpus = READERS[0].corpus().unwrap();
    let a: Vec<Vec<u8>> = (0..50).map(|i| input(7, i, &corpus)).collect();
    let b: Vec<Vec<u8>> = (0..50).map(|i| input(7, i, &corpus)).collect();
    assert_eq!(a, b);
    let mut distinct = a.clone();
    distinct.sort();
    distinct.dedup();
    assert!(distinct.len() > 40, "{} distinct of 50", distinct.len());
    assert_ne!(a, (0..50).map(|i| input(8, i, &corpus)).collect::<Vec<_>>());
}

#[test]
fn the_memory_bound_catches_a_reader_that_believes_a_huge_header() {
    let _turn = measuring();
    // A probe of the counting allocator sees an allocation of 10^8 bytes for a tiny input.
    let before = ALLOC.reset_peak();
    let v = vec![1u8; 100_000_000];
    let peak = ALLOC.peak_bytes() - before;
    drop(std::hint::black_box(v));
    // (The test runner's own threads may free a little meanwhile.)
    assert!(peak >= 99_000_000, "{peak}");
    assert!(peak > antnav_fuzz::memory_bound(20));
}
