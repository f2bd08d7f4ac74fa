//! The main path of data on shipped files: URDF -> robot radius; world file -> rasterised grid ->
//! inflated -> planners -> a path that is legal on the inflated grid, whose cell centres keep
//! their distance from every obstacle's true shape (measured by the world tests' independent
//! f64 geometry, not by the rasteriser): more than the radius less half a cell diagonal when
//! inflated by the radius, more than the radius when inflated by the radius plus half a cell
//! diagonal (the inflation `antnav run` uses).

// Test code: a failed unwrap is a failed test, with its message.
#![allow(clippy::unwrap_used)]

use antnav_e2e::repo_file;
use antnav_grid::{DiagonalRule, GridCoord, OccupancyGrid};
use antnav_planners as registry;
use antnav_planners::{NoopObserver, PlanOutcome, PlanRequest};
use antnav_robot::load_urdf_file;
use antnav_world::World;
use nalgebra::Point2;

#[path = "../crates/world/tests/common/mod.rs"]
mod shapes;

/// The world point (m) of cell `c`'s centre.
fn centre(grid: &OccupancyGrid, c: GridCoord) -> Point2<f64> {
    let [x, y] = grid.world_from_cell(c);
    Point2::new(x, y)
}

/// The distance (m) from `p` to the nearest obstacle shape of `world`.
fn clearance_m(world: &World, p: Point2<f64>) -> f64 {
    world
        .obstacles
        .iter()
        .map(|s| shapes::point_shape_distance(p, s))
        .fold(f64::INFINITY, f64::min)
}

/// Every step of `path` is a legal move on `grid` under `rule`.
fn assert_legal(grid: &OccupancyGrid, path: &[GridCoord], rule: DiagonalRule) {
    assert!(path.iter().all(|&c| grid.is_free(c)));
    for w in path.windows(2) {
        let (a, b) = (w[0], w[1]);
        let legal = grid.neighbours(a, rule).any(|(n, _)| n == b);
        assert!(legal, "illegal step {a:?} -> {b:?}");
    }
}

fn plan(name: &str, request: &PlanRequest<'_>, overrides: &[(String, String)]) -> PlanOutcome {
    registry::make_planner(name, overrides)
        .unwrap()
        .plan(request, 7, &mut NoopObserver)
        .unwrap_or_else(|e| panic!("{name}: {e}"))
}

#[test]
fn burger_plans_across_the_office_on_the_inflated_grid() {
    let robot = load_urdf_file(&repo_file("robots/turtlebot3_burger.urdf")).unwrap();
    // The footprint's circumscribed radius about the axle centre (0.124 m for the Burger's
    // URDF; ROBOTIS' firmware uses 0.105 m): conservative for a round-robot inflation.
    let radius_m = robot.footprint.circumscribed_radius_m;
    assert!((radius_m - 0.124).abs() < 0.002, "{radius_m}");
    let world = World::from_file(&repo_file("worlds/office_10x8.toml")).unwrap();
    let grid = world.planning_grid(radius_m).unwrap();
    let start = grid.cell_from_world(2.0, 1.8).unwrap();
    let goal = grid.cell_from_world(8.5, 6.0).unwrap();
    assert!(
        grid.is_free(start) && grid.is_free(goal),
        "pick free points"
    );
    for rule in [DiagonalRule::NoCornerCutting, DiagonalRule::CornerCutting] {
        let request = PlanRequest::new(&grid, start, goal).with_diagonal(rule);
        let astar = plan("astar", &request, &[]);
        let dijkstra = plan("dijkstra", &request, &[]);
        assert_legal(&grid, &astar.path, rule);
        assert!((astar.length_m - dijkstra.length_m).abs() < 1e-9);
        // From one room to the other through 0.8 m doors: longer than the straight line.
        let straight_m = (6.5f64).hypot(4.2);
        assert!(
            astar.length_m > straight_m,
            "{} <= {straight_m}",
            astar.length_m
        );
        // Measured to the true shapes: a free cell's centre is more than the inflation from
        // every occupied cell's centre, and a shape that occupies a cell reaches within half a
        // cell diagonal of its centre, so the clearance exceeds radius - half diagonal.
        let half_diagonal_m = grid.resolution_m() * std::f64::consts::SQRT_2 / 2.0;
        let min_m = astar
            .path
            .iter()
            .map(|&c| clearance_m(&world, centre(&grid, c)))
            .fold(f64::INFINITY, f64::min);
        assert!(
            min_m > radius_m - half_diagonal_m,
            "{rule}: clearance {min_m}"
        );
        // Inflated by the radius plus half a cell diagonal, every centre keeps the radius.
        let safe = world.planning_grid(radius_m + half_diagonal_m).unwrap();
        // The goal above is too near a wall for the wider inflation: the first free one nearby.
        let safe_goal = [
            (8.5, 6.0),
            (8.5, 6.5),
            (8.0, 6.0),
            (8.5, 5.5),
            (8.0, 6.5),
            (8.0, 5.5),
        ]
        .into_iter()
        .filter_map(|(x, y)| safe.cell_from_world(x, y))
        .find(|&c| safe.is_free(c))
        .expect("a free goal in the east room");
        assert!(safe.is_free(start), "start");
        let request = PlanRequest::new(&safe, start, safe_goal).with_diagonal(rule);
        let path = plan("astar", &request, &[]).path;
        assert_legal(&safe, &path, rule);
        for &c in &path {
            let p = centre(&safe, c);
            assert!(
                clearance_m(&world, p) > radius_m,
                "{c:?} at {p:?} too close"
            );
        }
    }
}

/// The `# start-cell: N` / `# goal-cell: N` header value of a unit-grid map file.
fn header_cell(text: &str, key: &str) -> u64 {
    text.lines()
        .find_map(|l| l.strip_prefix(&format!("# {key}:")))
        .unwrap_or_else(|| panic!("no `{key}` header"))
        .trim()
        .parse()
        .unwrap()
}

#[test]
fn the_burger_can_plan_each_unit_map_task_in_its_block_world() {
    let robot = load_urdf_file(&repo_file("robots/turtlebot3_burger.urdf")).unwrap();
    let radius_m = robot.footprint.circumscribed_radius_m;
    for name in [
        "sim1_traps_20x20",
        "sim2_simple_20x20",
        "sim2_complex_20x20",
        "sim3_30x30",
        "sim4_20x20",
    ] {
        let text = std::fs::read_to_string(repo_file(&format!("worlds/{name}.txt"))).unwrap();
        let unit = antnav_grid::io::matrix::parse_matrix(&text, name).unwrap();
        let blocks = name.rsplit_once('_').map_or(name, |(stem, _)| stem);
        let world = World::from_file(&repo_file(&format!("worlds/{blocks}_blocks.toml"))).unwrap();
        let grid = world.planning_grid(radius_m).unwrap();
        // Unit cell (x, y) is the 0.5 m block whose centre is ((x + 0.5)·0.5, (y + 0.5)·0.5).
        let at = |key: &str| {
            let n = header_cell(&text, key);
            let c = antnav_grid::numbering::coord_from_paper_number(unit.width(), unit.height(), n)
                .unwrap();
            grid.cell_from_world((c.x as f64 + 0.5) * 0.5, (c.y as f64 + 0.5) * 0.5)
                .unwrap()
        };
        let (start, goal) = (at("start-cell"), at("goal-cell"));
        let request = PlanRequest::new(&grid, start, goal);
        let a = plan("astar", &request, &[]);
        let d = plan("dijkstra", &request, &[]);
        assert!((a.length_m - d.length_m).abs() < 1e-9, "{name}");
        assert_legal(&grid, &a.path, DiagonalRule::NoCornerCutting);
    }
}
