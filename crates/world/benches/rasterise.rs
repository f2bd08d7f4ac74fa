//! Rasterising the shipped office and warehouse worlds at 0.05 m.
//!
//! Run with `cargo bench -p antnav-world --bench rasterise`.

use std::hint::black_box;
use std::path::Path;

use antnav_world::{World, rasterise};
use criterion::{Criterion, criterion_main};

fn load(name: &str) -> World {
    let path = Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../../worlds")
        .join(name);
    match World::from_file(&path) {
        Ok(w) => w,
        Err(e) => panic!("{e}"),
    }
}

fn bench(c: &mut Criterion) {
    for name in ["office_10x8.toml", "warehouse_20x15.toml"] {
        let world = load(name);
        c.bench_function(&format!("rasterise {} @0.05 m", world.name), |b| {
            b.iter(|| rasterise(black_box(&world), 0.05))
        });
        c.bench_function(&format!("planning_grid {} r=0.105 m", world.name), |b| {
            b.iter(|| black_box(&world).planning_grid(0.105))
        });
    }
}

/// criterion's generated group function has no doc comment; it lives here, out of reach.
mod group {
    criterion::criterion_group!(benches, super::bench);
}
criterion_main!(group::benches);
