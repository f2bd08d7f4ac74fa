//! A small synthetic run fed to any recorder, with the counts it must produce worked out by hand.

#![allow(dead_code)]

use antnav_grid::{CellState, GridOrigin, OccupancyGrid};
use antnav_record::{
    Attachment, ColonyIteration, ContactSample, MapLayer, PathKind, RecordMeta, Recorder,
    RobotSample, RobotShape, WheelSample,
};
use nalgebra::{Isometry2, Point2, Vector2};

/// Map: 10 x 8 cells of 0.5 m, origin (-1, -2), one occupied column x = 5 (rows 2..6) and one
/// unknown cell (0, 7).
pub const WIDTH: usize = 10;
pub const HEIGHT: usize = 8;
pub const RESOLUTION_M: f64 = 0.5;
pub const ORIGIN: (f64, f64) = (-1.0, -2.0);
/// Colony iterations 0..10.
pub const ITERATIONS: usize = 10;
/// Physics steps 0..=200 at 200 Hz: t = 0 .. 1 s.
pub const STEPS: usize = 200;
pub const PHYSICS_DT_S: f64 = 0.005;
/// Controller commands at 20 Hz: t = 0, 0.05, ..., 0.95 (20 commands).
pub const COMMANDS: usize = 20;
/// Contact at steps 100..=110.
pub const CONTACT_STEPS: std::ops::RangeInclusive<usize> = 100..=110;
/// Straight drive along +x at 0.2 m/s from (0, 0) facing +x.
pub const SPEED_MPS: f64 = 0.2;
/// Wheel speed 0.2 m/s / 0.033 m.
pub const WHEEL_RADIUS_M: f64 = 0.033;
pub const WHEEL_SEPARATION_M: f64 = 0.16;
/// Odometry drifts: odom_from_robot is world_from_robot shifted by (0.1, 0.05) and turned by
/// 0.1 rad, so world_from_odom is a fixed transform.
pub const ODOM_SHIFT: (f64, f64, f64) = (0.1, 0.05, 0.1);

pub fn map() -> OccupancyGrid {
    let mut cells = vec![CellState::Free; WIDTH * HEIGHT];
    for y in 2..6 {
        cells[y * WIDTH + 5] = CellState::Occupied;
    }
    cells[7 * WIDTH] = CellState::Unknown;
    OccupancyGrid::from_cells(WIDTH, HEIGHT, RESOLUTION_M, cells)
        .expect("valid grid")
        .with_origin(GridOrigin {
            x_m: ORIGIN.0,
            y_m: ORIGIN.1,
            yaw_rad: 0.0,
        })
}

pub fn world_from_robot(time_s: f64) -> Isometry2<f64> {
    Isometry2::new(Vector2::new(SPEED_MPS * time_s, 0.0), 0.0)
}

pub fn odom_from_robot(time_s: f64) -> Isometry2<f64> {
    Isometry2::new(Vector2::new(ODOM_SHIFT.0, ODOM_SHIFT.1), ODOM_SHIFT.2)
        * world_from_robot(time_s)
}

pub fn meta() -> RecordMeta {
    RecordMeta {
        command_line: "antnav run worlds/office_10x8.toml --record out.mcap".to_string(),
        antnav_version: "0.1.0".to_string(),
        seed: Some(42),
        attachments: vec![
            Attachment {
                name: "office_10x8.toml".to_string(),
                media_type: "application/toml".to_string(),
                data: b"[world]\nname = \"office\"\n".to_vec(),
            },
            Attachment {
                name: "turtlebot3_burger.urdf".to_string(),
                media_type: "application/xml".to_string(),
                data: b"<robot name=\"burger\"/>".to_vec(),
            },
        ],
    }
}

/// Feeds the whole synthetic run to `rec` (without finishing it).
pub fn feed(rec: &mut dyn Recorder) {
    let grid = map();
    rec.meta(&meta()).expect("meta");
    rec.robot(&RobotShape {
        footprint_robot_m: vec![
            Point2::new(-0.07, -0.09),
            Point2::new(0.07, -0.09),
            Point2::new(0.07, 0.09),
            Point2::new(-0.07, 0.09),
        ],
        wheel_separation_m: WHEEL_SEPARATION_M,
        wheel_radius_m: WHEEL_RADIUS_M,
    })
    .expect("robot");
    rec.map(MapLayer::Raw, &grid).expect("map");
    rec.map(MapLayer::Inflated, &grid).expect("inflated map");
    rec.start_goal(world_from_robot(0.0), world_from_robot(1.0))
        .expect("start/goal");
    let path = vec![
        Point2::new(0.0, 0.0),
        Point2::new(0.1, 0.0),
        Point2::new(0.2, 0.0),
    ];
    for k in 0..ITERATIONS {
        let field: Vec<f64> = (0..WIDTH * HEIGHT).map(|i| (i + k) as f64 * 0.01).collect();
        let it = ColonyIteration {
            iteration: k,
            best_length_m: Some(10.0 - k as f64 * 0.1),
            iteration_best_length_m: Some(10.5 - k as f64 * 0.1),
            mean_length_m: (k != 3).then_some(12.0),
            best_path_world_m: Some(&path),
            pheromone_per_cell: rec.wants_pheromone(k).then_some(field.as_slice()),
        };
        rec.colony_iteration(&it).expect("iteration");
    }
    rec.path(PathKind::Planned, 0.0, &path).expect("planned");
    rec.path(PathKind::Smoothed, 0.0, &path).expect("smoothed");
    let wheel_radps = SPEED_MPS / WHEEL_RADIUS_M;
    let contact = [ContactSample {
        point_world_m: Point2::new(0.3, 0.09),
        normal_world: Vector2::new(0.0, -1.0),
        depth_m: 0.001,
        obstacle: "wall".to_string(),
    }];
    let mut executed = Vec::new();
    for step in 0..=STEPS {
        let t = step as f64 * PHYSICS_DT_S;
        if step % 10 == 0 && step / 10 < COMMANDS {
            rec.cmd_vel(t, SPEED_MPS, 0.0).expect("cmd_vel");
        }
        let wheel = WheelSample {
            speed_radps: wheel_radps,
            torque_nm: 0.05,
            current_a: 0.2,
            voltage_v: 11.1,
            power_w: 2.22,
        };
        let pose = world_from_robot(t);
        executed.push(Point2::new(pose.translation.x, pose.translation.y));
        rec.robot_sample(&RobotSample {
            time_s: t,
            world_from_robot: pose,
            odom_from_robot: odom_from_robot(t),
            linear_mps: SPEED_MPS,
            angular_radps: 0.0,
            wheels: [wheel, wheel],
            power_w: 4.44,
            energy_j: 4.44 * t,
            contacts: if CONTACT_STEPS.contains(&step) {
                &contact
            } else {
                &[]
            },
        })
        .expect("robot sample");
    }
    rec.path(PathKind::Executed, 1.0, &executed)
        .expect("executed");
    rec.metrics(
        1.0,
        &serde_json::json!({"reached": true, "executed": {"length_m": 0.2, "energy_j": 4.44}}),
    )
    .expect("metrics");
}
