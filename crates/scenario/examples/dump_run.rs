//! Prints a run's planned path and its trajectory every 0.5 s (a look at one run).
use antnav_scenario::{NoopRunObserver, RunSpec, run};
fn main() -> Result<(), Box<dyn std::error::Error>> {
    let a: Vec<String> = std::env::args().skip(1).collect();
    let world = antnav_world::World::from_file(std::path::Path::new(&a[0]))?;
    let robot =
        antnav_robot::load_urdf_file(std::path::Path::new("robots/turtlebot3_burger.urdf"))?;
    let n = |i: usize| a[i].parse::<f64>();
    let mut spec = RunSpec::new(world, robot, [n(1)?, n(2)?], [n(3)?, n(4)?], &a[5]);
    spec.start_yaw_rad = Some(0.0);
    let out = run(&spec, &mut NoopRunObserver)?;
    let p = out.processed.as_ref().ok_or("no path")?;
    println!("path {} points:", p.points_world_m.len());
    for q in p.points_world_m.iter().step_by(4) {
        print!("({:.3},{:.3}) ", q[0], q[1]);
    }
    println!("\ntrajectory:");
    for t in out.trajectory.iter().step_by(100) {
        print!("({:.3},{:.3}) ", t.x_m, t.y_m);
    }
    println!("\n{:?}", out.result);
    Ok(())
}
