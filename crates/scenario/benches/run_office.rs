//! One full end-to-end run in the office world (worlds/office_10x8.toml, 0.05 m), release, one
//! thread for the colony: pair `a-to-e` of scenarios/pairs/office.toml with `ieaco-asrank`.
//!
//! `cargo bench -p antnav-scenario --bench run_office` prints criterion's time for the whole
//! run, then the median of each stage over the samples (planning, post-processing, tracking,
//! simulation, bookkeeping) and tracking + simulation against the simulated travel time.

use std::path::PathBuf;

use antnav_scenario::{NoopRunObserver, PairsFile, RunOutput, RunSpec, run};
use criterion::{Criterion, criterion_main};

fn repo(path: &str) -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("../..")
        .join(path)
}

fn spec() -> RunSpec {
    let pairs = PairsFile::from_file(&repo("scenarios/pairs/office.toml")).expect("pairs file");
    let pair = pairs.pairs[0].clone();
    let world = antnav_world::World::from_file(&pairs.world.expect("a world")).expect("world");
    let robot =
        antnav_robot::load_urdf_file(&repo("robots/turtlebot3_burger.urdf")).expect("robot");
    let mut spec = RunSpec::new(world, robot, pair.start_m, pair.goal_m, "ieaco-asrank");
    spec.start_yaw_rad = pair.start_yaw_rad;
    spec.goal_yaw_rad = pair.goal_yaw_rad;
    spec
}

fn median(mut v: Vec<f64>) -> f64 {
    v.sort_by(f64::total_cmp);
    v[v.len() / 2]
}

fn bench(c: &mut Criterion) {
    let spec = spec();
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(1)
        .build()
        .expect("a thread pool");
    let mut outputs: Vec<RunOutput> = Vec::new();
    let mut group = c.benchmark_group("office_run");
    group.sample_size(10);
    group.bench_function("ieaco-asrank_a-to-e", |b| {
        b.iter(|| {
            let out = pool
                .install(|| run(&spec, &mut NoopRunObserver))
                .expect("the run");
            outputs.push(out);
        })
    });
    group.finish();
    let stage = |f: &dyn Fn(&RunOutput) -> f64| median(outputs.iter().map(f).collect());
    let r = &outputs[0].result;
    let tracking = stage(&|o| o.stages.tracking_s);
    let simulation = stage(&|o| o.stages.simulation_s);
    let bookkeeping = stage(&|o| o.stages.bookkeeping_s);
    let drive = stage(&|o| o.result.sim_wall_time_s);
    println!(
        "stages (median of {} runs): grid {:.4} s, calibration {:.4} s, planning {:.4} s, post-processing {:.4} s, tracking {:.4} s, simulation {:.4} s, bookkeeping {:.4} s",
        outputs.len(),
        stage(&|o| o.stages.grid_s),
        stage(&|o| o.stages.calibration_s),
        stage(&|o| o.stages.planning_s),
        stage(&|o| o.stages.post_processing_s),
        tracking,
        simulation,
        bookkeeping
    );
    println!(
        "outcome {}, travel {:.2} s simulated; tracking + simulation {:.4} s = {:.0}x real time; whole drive loop {:.4} s = {:.0}x",
        r.outcome,
        r.travel_time_s,
        tracking + simulation,
        r.travel_time_s / (tracking + simulation),
        drive,
        r.travel_time_s / drive
    );
}

fn benches() {
    let mut c = Criterion::default().configure_from_args();
    bench(&mut c);
}

criterion_main!(benches);
