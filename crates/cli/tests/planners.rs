//! The planner list and the non-colony planners through the binary: `antnav planners` names
//! and describes every planner of the registry, and `antnav plan` / `antnav run` accept the
//! any-angle, GA and PSO names with their parameters, refusing unknown ones by name.

// Test code: a failed unwrap is a failed test, with its message.
#![allow(clippy::unwrap_used)]

mod common;
use common::{antnav, repo, text};

use antnav_planners as registry;

#[test]
fn planners_lists_every_name_with_its_description() {
    let o = antnav(&["planners"]);
    assert_eq!(o.status.code(), Some(0), "{}", text(&o.stderr));
    let out = text(&o.stdout);
    let lines: Vec<&str> = out.lines().collect();
    let names = registry::planner_names();
    assert_eq!(lines.len(), names.len(), "{out}");
    for (line, name) in lines.iter().zip(&names) {
        let mut parts = line.splitn(2, ' ');
        assert_eq!(parts.next(), Some(*name), "{out}");
        assert_eq!(
            parts.next().map(str::trim),
            registry::describe(name),
            "{out}"
        );
    }
    for name in ["theta-star", "lazy-theta-star", "ga", "pso"] {
        assert!(names.contains(&name));
    }
}

#[test]
fn planners_name_lists_the_parameter_table_with_the_presets_values() {
    let o = antnav(&["planners", "ieaco-nav"]);
    assert_eq!(o.status.code(), Some(0), "{}", text(&o.stderr));
    let out = text(&o.stdout);
    let row = registry::planner("ieaco-nav").unwrap();
    let params = row.parameters();
    // One line per parameter, with the preset's own value (16-move windows, coarse on).
    for p in &params {
        let line = out
            .lines()
            .find(|l| l.split_whitespace().next() == Some(p.name))
            .unwrap_or_else(|| panic!("no line for {}: {out}", p.name));
        assert_eq!(
            line.split_whitespace().nth(1),
            Some(p.value.as_str()),
            "{line}"
        );
    }
    let value = |name: &str| {
        out.lines()
            .find(|l| l.split_whitespace().next() == Some(name))
            .and_then(|l| l.split_whitespace().nth(1))
    };
    assert_eq!(value("local-search-window"), Some("16"), "{out}");
    assert_eq!(value("coarse"), Some("auto"), "{out}");
    assert_eq!(value("turn-smoothing"), Some("true"), "{out}");
    let o = antnav(&["planners", "astar"]);
    assert!(text(&o.stdout).contains("no parameters"));
    let o = antnav(&["planners", "a-star"]);
    assert_eq!(o.status.code(), Some(2));
    assert!(
        text(&o.stderr).contains("unknown planner `a-star`: did you mean `astar`?"),
        "{}",
        text(&o.stderr)
    );
}

#[test]
fn plan_runs_the_new_planners_and_checks_their_parameters() {
    let map = repo("worlds/sim1_traps_20x20.txt");
    let o = antnav(&[
        "plan",
        "--map",
        &map,
        "--start",
        "0.5,19.5",
        "--goal",
        "19.5,0.5",
        "--planner",
        "astar,theta-star,lazy-theta-star,ga,pso",
        "--set",
        "ga:population=10",
        "--set",
        "pso:iterations=10",
        "--runs",
        "2",
    ]);
    assert_eq!(o.status.code(), Some(0), "{}", text(&o.stderr));
    let out = text(&o.stdout);
    for name in ["theta-star", "lazy-theta-star", "ga", "pso"] {
        assert!(
            out.lines()
                .any(|l| l.starts_with(name) && l.contains(" 2/2 ")),
            "{name} missing: {out}"
        );
    }
    // One plan drawn: the any-angle path is drawn as the cells it sweeps.
    let o = antnav(&[
        "plan",
        "--map",
        &map,
        "--start",
        "0.5,19.5",
        "--goal",
        "19.5,0.5",
        "--planner",
        "theta-star",
    ]);
    assert_eq!(o.status.code(), Some(0), "{}", text(&o.stderr));
    let out = text(&o.stdout);
    let drawn = out.chars().filter(|&c| c == '*').count();
    assert!(drawn > 20, "{out}");
    // An unknown key names itself and the planner's parameters; exit 2.
    let o = antnav(&[
        "plan",
        "--map",
        &map,
        "--start",
        "0.5,19.5",
        "--goal",
        "19.5,0.5",
        "--planner",
        "pso",
        "--set",
        "pso:ants=3",
    ]);
    assert_eq!(o.status.code(), Some(2));
    let err = text(&o.stderr);
    assert!(err.contains("ants") && err.contains("waypoints"), "{err}");
    let o = antnav(&[
        "plan",
        "--map",
        &map,
        "--start",
        "0.5,19.5",
        "--goal",
        "19.5,0.5",
        "--planner",
        "ga",
        "--set",
        "ga:crossover-rate=2",
    ]);
    assert_eq!(o.status.code(), Some(2));
    assert!(text(&o.stderr).contains("crossover-rate"));
}

#[test]
fn run_drives_an_any_angle_plan() {
    let lab = repo("worlds/lab_2p5m.toml");
    for planner in ["theta-star", "lazy-theta-star"] {
        let o = antnav(&[
            "run",
            "--world",
            &lab,
            "--start",
            "0.3,0.3,0deg",
            "--goal",
            "2.2,2.2,1.5708rad",
            "--planner",
            planner,
            "--format",
            "json",
        ]);
        assert_eq!(o.status.code(), Some(0), "{planner}: {}", text(&o.stderr));
        let v: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
        assert_eq!(v["outcome"], "reached", "{planner}");
        assert_eq!(v["contacts"], 0, "{planner}");
    }
}

#[test]
fn strict_set_accepts_the_colony_variants_own_options() {
    let map = repo("worlds/sim1_traps_20x20.txt");
    let o = antnav(&[
        "plan",
        "--map",
        &map,
        "--start-cell",
        "1",
        "--goal-cell",
        "400",
        "--planner",
        "iaaco",
        "--set",
        "iaaco:q0-rule=fixed",
        "--set",
        "iaaco:iterations=3",
        "--set",
        "ants=5",
    ]);
    assert_eq!(o.status.code(), Some(0), "{}", text(&o.stderr));
}
