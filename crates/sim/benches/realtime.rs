//! Simulated seconds per wall second: the Burger driving a 60 s scripted route in the office world
//! (worlds/office_10x8.toml): along the corridor, through a 0.8 m door into the meeting room and
//! back, then east until it meets the plant at the corridor's end. Single thread.
//!
//! Run with `cargo bench -p antnav-sim --bench realtime`. Criterion's throughput line reads
//! "elem/s" where one element is one simulated second, i.e. the real-time factor.

use std::hint::black_box;
use std::path::PathBuf;
use std::time::Duration;

use antnav_robot::{DiffDriveModel, load_urdf_file};
use antnav_sim::{DriveCommand, NoopSimObserver, Sim, SimConfig};
use antnav_world::World;
use criterion::{BatchSize, Criterion, Throughput, criterion_main};
use nalgebra::{Isometry2, Vector2};

const DURATION_S: f64 = 60.0;

fn repo_file(relative: &str) -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("../..")
        .join(relative)
}

/// The route, as (v, ω) over time.
fn route(t: f64) -> DriveCommand {
    let (v_m_s, omega_rad_s) = match t {
        t if t < 23.4 => (0.2, 0.0), // east along the corridor to the meeting-room door
        t if t < 24.2 => (0.0, -2.0), // face south
        t if t < 30.2 => (0.2, 0.0), // through the door into the room
        t if t < 31.8 => (0.0, 2.0), // turn around
        t if t < 37.8 => (0.2, 0.0), // back out into the corridor
        t if t < 38.6 => (0.0, -2.0), // face east
        _ => (0.2, 0.0),             // east until the plant stops the robot
    };
    DriveCommand::Unicycle { v_m_s, omega_rad_s }
}

fn set_up(world: &World, model: &DiffDriveModel, config: &SimConfig) -> Sim {
    let start = Isometry2::new(Vector2::new(0.6, 4.25), 0.0);
    match Sim::new(world, model, start, config.clone()) {
        Ok(sim) => sim,
        Err(e) => panic!("office set-up: {e}"),
    }
}

fn realtime(c: &mut Criterion) {
    let model = load_urdf_file(&repo_file("robots/turtlebot3_burger.urdf"))
        .unwrap_or_else(|e| panic!("{e}"));
    let world =
        World::from_file(&repo_file("worlds/office_10x8.toml")).unwrap_or_else(|e| panic!("{e}"));

    // What the route does, once, for the record.
    let mut summary =
        antnav_sim::TrajectorySummary::new(Isometry2::new(Vector2::new(0.6, 4.25), 0.0));
    let mut sim = set_up(&world, &model, &SimConfig::default());
    sim.run(DURATION_S, route, &mut summary);
    let end = summary.end.unwrap_or_else(Isometry2::identity);
    println!(
        "route: {:.2} m driven, end ({:.3}, {:.3}) m, {} steps with contact (obstacles {:?}), energy {:.2} J",
        summary.distance_m,
        end.translation.x,
        end.translation.y,
        summary.contact_steps,
        summary.obstacles_touched,
        summary.energy_j
    );

    let mut group = c.benchmark_group("office_60s");
    group.throughput(Throughput::Elements(DURATION_S as u64));
    group.sample_size(10);
    group.warm_up_time(Duration::from_secs(1));
    group.measurement_time(Duration::from_secs(5));
    for (name, config) in [
        ("burger_200hz", SimConfig::default()),
        (
            "burger_200hz_rapier_every_step",
            SimConfig {
                always_step_rapier: true,
                ..SimConfig::default()
            },
        ),
    ] {
        group.bench_function(name, |b| {
            b.iter_batched(
                || set_up(&world, &model, &config),
                |mut sim| black_box(sim.run(DURATION_S, route, &mut NoopSimObserver)),
                BatchSize::LargeInput,
            )
        });
    }
    group.finish();
}

/// criterion's generated group function has no doc comment; a private module keeps it out of the
/// missing-docs lint's reach.
mod group {
    criterion::criterion_group!(benches, super::realtime);
}
criterion_main!(group::benches);
