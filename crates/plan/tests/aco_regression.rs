//! Pinned outcomes of the colony: every preset on two maps under both diagonal rules, hashed.
//!
//! The hash covers the whole `PlanOutcome` (path, length, turns, every iteration's statistics,
//! both convergence iterations, step and failure counts) through its `Debug` text, which prints
//! each `f64` exactly (shortest round-trip form). A speed-up of the engine must leave every hash
//! unchanged; a change of the algorithm's results must update them deliberately.

// Test helpers fail the test on bad fixtures.
#![allow(clippy::unwrap_used)]

mod common;

use std::path::PathBuf;

use antnav_grid::io::matrix::read_matrix;
use antnav_grid::numbering::coord_from_paper_number;
use antnav_grid::{DiagonalRule, OccupancyGrid};
use antnav_plan::aco::{AcoPlanner, PRESET_NAMES};
use antnav_plan::{NoopObserver, PlanRequest, Planner};

fn map(name: &str) -> OccupancyGrid {
    let path = PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("../../worlds")
        .join(name);
    read_matrix(&path).unwrap()
}

/// FNV-1a, 64 bit.
fn fnv1a(text: &str) -> u64 {
    text.bytes().fold(0xcbf2_9ce4_8422_2325, |h, b| {
        (h ^ u64::from(b)).wrapping_mul(0x0000_0100_0000_01b3)
    })
}

/// The hash of every (preset, rule) outcome on `name` (cell 1 → last), with M = 12, K = 15 and
/// seed 5, in the order of `PRESET_NAMES` × (no corner cutting, corner cutting).
fn hashes(name: &str) -> Vec<u64> {
    let grid = map(name);
    let (w, h) = (grid.width(), grid.height());
    let start = coord_from_paper_number(w, h, 1).unwrap();
    let goal = coord_from_paper_number(w, h, (w * h) as u64).unwrap();
    let overrides = [
        ("ants".to_string(), "12".to_string()),
        ("iterations".to_string(), "15".to_string()),
    ];
    let mut out = Vec::new();
    for preset in PRESET_NAMES {
        let planner =
            AcoPlanner::preset_for(preset, &overrides, &common::pinned_objective()).unwrap();
        for rule in [DiagonalRule::NoCornerCutting, DiagonalRule::CornerCutting] {
            let request = PlanRequest::new(&grid, start, goal).with_diagonal(rule);
            let outcome = planner.plan(&request, 5, &mut NoopObserver).unwrap();
            out.push(fnv1a(&format!("{outcome:?}")));
        }
    }
    out
}

#[test]
fn outcomes_on_the_trap_map_are_pinned() {
    let got = hashes("sim1_traps_20x20.txt");
    println!("sim1 {got:#x?}");
    let want: [u64; 18] = [
        0x5d64bd6e860ebd0e,
        0x93a5cb2fb9264c23,
        0xa2e58ab60a61484e,
        0xd8a3c88d8307343d,
        0x421ca3d3243e44a8,
        0xd3f057a610936c8b,
        0xa8e1e521bc135f03,
        0xff5ba489dd009041,
        0x35faa55f9baea710,
        0x7daf725d154965ef,
        0x571b5ec79347c3d5,
        0x1183fb89a04298a,
        0x12e21424a42679b2,
        0xfeebf47a3390f518,
        0xbad7ffbad08a5245,
        0x2eb6c2a6e6ff1dbc,
        0xb199470c5fa3858d,
        0x5d9ca654a2faf46d,
    ];
    assert_eq!(got, want);
}

#[test]
fn outcomes_on_the_30x30_map_are_pinned() {
    let got = hashes("sim3_30x30.txt");
    println!("sim3 {got:#x?}");
    let want: [u64; 18] = [
        0xc42a03b25658324d,
        0x72017226e9665e0f,
        0x7e159c352a9e47f2,
        0xde67969e595fe07d,
        0x9e1d2c7bd460bc6c,
        0x8582e5c3a9a787ce,
        0x409f7c409d283335,
        0x215e4756b82fbf8b,
        0x2cb1b995d7a47420,
        0x4f75ebd5e73dcb3a,
        0x5f4323471958821d,
        0x9b54c6d5880efb38,
        0xc72912e8ef780aec,
        0x1c867cf31adfb9f8,
        0x8b10d656842a7cf4,
        0x35ee393f5f25f19c,
        0x99abbcd4fb8c4d81,
        0xa16443ad9c69dbf0,
    ];
    assert_eq!(got, want);
}

/// IEACO at the paper's size (M = 50, K = 100), seed 1, on both maps (no corner cutting).
#[test]
fn a_full_ieaco_run_is_pinned() {
    let planner = AcoPlanner::preset("ieaco", &[]).unwrap();
    let mut got = Vec::new();
    for name in ["sim1_traps_20x20.txt", "sim3_30x30.txt"] {
        let grid = map(name);
        let (w, h) = (grid.width(), grid.height());
        let start = coord_from_paper_number(w, h, 1).unwrap();
        let goal = coord_from_paper_number(w, h, (w * h) as u64).unwrap();
        let request = PlanRequest::new(&grid, start, goal);
        let outcome = planner.plan(&request, 1, &mut NoopObserver).unwrap();
        got.push(fnv1a(&format!("{outcome:?}")));
    }
    println!("full {got:#x?}");
    assert_eq!(got, [0xfca1d041c30c8ce5, 0x9e77b43329e97cb1]);
}
