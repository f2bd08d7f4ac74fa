//! Suite files: every malformed input is an error naming the file, the line and the key, found
//! before anything runs.

use std::path::{Path, PathBuf};

use antnav_scenario::suite::{SuiteError, SuiteFile, prepare};

fn dir(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("antnav-suite-file-{}-{name}", std::process::id()));
    std::fs::create_dir_all(&d).expect("temp dir");
    d
}

fn burger() -> antnav_robot::DiffDriveModel {
    let p = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../robots/turtlebot3_burger.urdf");
    antnav_robot::load_urdf_file(&p).expect("the repository's Burger loads")
}

/// Parses `text` (and prepares it, so files and planner names are checked); returns the
/// error's (file, line, key).
fn error_of(text: &str, d: &Path) -> (String, usize, String, String) {
    let file = d.join("s.toml");
    std::fs::write(&file, text).expect("write suite");
    let result = SuiteFile::from_file(&file).and_then(|s| prepare(s, &burger(), None).map(|_| ()));
    match result {
        Err(SuiteError::File {
            file,
            line,
            key,
            message,
        }) => (file, line, key, message),
        Err(other) => panic!("{text:?}: expected a file error, got {other}"),
        Ok(()) => panic!("{text:?} must fail"),
    }
}

const GRID: &str = "# 3x3, free\n0 0 0\n0 1 0\n0 0 0\n";

#[test]
fn errors_name_file_line_and_key() {
    let d = dir("errors");
    std::fs::write(d.join("g.txt"), GRID).expect("grid");
    let head = "name = \"t\"\n[[scenario]]\nname = \"a\"\nkind = \"plan\"\nmap = \"g.txt\"\n";
    // (text, line, key), lines counted by hand from the text: the head is lines 1-5.
    let cases: Vec<(String, usize, &str)> = vec![
        // An unknown key on line 9.
        (format!("{head}start_cell = 1\ngoal_cell = 9\nplanners = [\"astar\"]\nstrat = 1\n"), 9, "strat"),
        // A bad kind on line 4.
        (
            "name = \"t\"\n[[scenario]]\nname = \"a\"\nkind = \"fly\"\nmap = \"g.txt\"\nstart_cell = 1\ngoal_cell = 9\nplanners = [\"astar\"]\n".into(),
            4,
            "kind",
        ),
        // A bad diagonal rule on line 9.
        (format!("{head}start_cell = 1\ngoal_cell = 9\nplanners = [\"astar\"]\ndiagonal = \"sideways\"\n"), 9, "diagonal"),
        // runs = 0 on line 9.
        (format!("{head}start_cell = 1\ngoal_cell = 9\nplanners = [\"astar\"]\nruns = 0\n"), 9, "runs"),
        // Malformed TOML (a string without its end) on line 6.
        (format!("{head}start_cell = \"1\ngoal_cell = 9\n"), 6, "toml"),
        // An unknown planner: reported at the planners key, line 8.
        (format!("{head}start_cell = 1\ngoal_cell = 9\nplanners = [\"astar\", \"bogus\"]\n"), 8, "planners"),
        // An override the planner rejects: at the set key, line 9.
        (format!("{head}start_cell = 1\ngoal_cell = 9\nplanners = [\"aco\"]\nset = [\"aco:ants=0\"]\n"), 9, "set"),
        // A goal on the obstacle (cell 5 is the centre of the 3x3 grid) on line 7.
        (format!("{head}start_cell = 1\ngoal_cell = 5\nplanners = [\"astar\"]\n"), 7, "goal"),
        // A cell beyond the 9 of the grid on line 6.
        (format!("{head}start_cell = 10\ngoal_cell = 9\nplanners = [\"astar\"]\n"), 6, "start_cell"),
        // A missing map file on line 5.
        (
            "name = \"t\"\n[[scenario]]\nname = \"a\"\nkind = \"plan\"\nmap = \"nope.txt\"\nstart_cell = 1\ngoal_cell = 9\nplanners = [\"astar\"]\n".into(),
            5,
            "map",
        ),
        // A drive scenario on a grid map: at the map key, line 5.
        (
            "name = \"t\"\n[[scenario]]\nname = \"a\"\nkind = \"drive\"\nmap = \"g.txt\"\nstart_m = [0.5, 0.5]\ngoal_m = [2.5, 2.5]\nplanners = [\"astar\"]\n".into(),
            5,
            "map",
        ),
        // A second scenario of the same name, line 10.
        (
            format!("{head}start_cell = 1\ngoal_cell = 9\nplanners = [\"astar\"]\n[[scenario]]\nname = \"a\"\nkind = \"plan\"\nmap = \"g.txt\"\nstart_cell = 1\ngoal_cell = 9\nplanners = [\"astar\"]\n"),
            10,
            "name",
        ),
    ];
    let file = d.join("s.toml").display().to_string();
    for (text, line, key) in cases {
        let (f, l, k, message) = error_of(&text, &d);
        assert_eq!(f, file, "{text:?}");
        assert_eq!((l, k.as_str()), (line, key), "{text:?}: {message}");
    }
}

#[test]
fn a_good_file_parses_with_its_defaults_and_overrides() {
    let d = dir("good");
    std::fs::write(d.join("g.txt"), GRID).expect("grid");
    let text = "name = \"t\"\n[[scenario]]\nname = \"a\"\nkind = \"plan\"\nmap = \"g.txt\"\nstart_cell = 1\ngoal_cell = 9\nplanners = [\"aco\", \"astar\"]\nset = [\"ants=4\", \"aco:iterations=3\"]\nruns = 3\nseed = 7\n";
    let suite = SuiteFile::from_toml_str(text, &d.join("s.toml"), &d).expect("parses");
    let s = &suite.scenarios[0];
    assert_eq!(s.runs, 3);
    assert_eq!(s.seed, 7);
    assert!(!s.record);
    assert_eq!(
        s.overrides_for("aco"),
        vec![
            ("ants".to_string(), "4".to_string()),
            ("iterations".into(), "3".into())
        ]
    );
    assert_eq!(
        s.overrides_for("astar"),
        vec![("ants".to_string(), "4".to_string())]
    );
    // Jobs: 2 planners x 3 runs, seeds 7, 8, 9 for each planner. A* has no parameters, so the
    // shared `ants=4` is an error naming the set key.
    let err = prepare(suite, &burger(), None).expect_err("astar takes no ants");
    assert!(
        matches!(err, SuiteError::File { ref key, line: 9, .. } if key == "set"),
        "{err}"
    );
}

#[test]
fn optional_scenarios_with_missing_data_are_skipped_others_fail() {
    let d = dir("optional");
    std::fs::write(d.join("g.txt"), GRID).expect("grid");
    let body = "[[scenario]]\nname = \"gone\"\nkind = \"plan\"\nmap = \"../no-such-folder/x.map\"\nstart_cell = 1\ngoal_cell = 9\nplanners = [\"astar\"]\n";
    let keep = "[[scenario]]\nname = \"here\"\nkind = \"plan\"\nmap = \"g.txt\"\nstart_cell = 1\ngoal_cell = 9\nplanners = [\"astar\"]\n";
    let text = format!("name = \"t\"\n{body}optional = true\n{keep}");
    let suite = SuiteFile::from_toml_str(&text, &d.join("s.toml"), &d).expect("parses");
    let p = prepare(suite, &burger(), None).expect("optional data may be missing");
    assert_eq!(p.scenarios.len(), 1);
    assert_eq!(p.scenarios[0].def.name, "here");
    assert_eq!(p.skipped.len(), 1);
    assert_eq!(p.skipped[0].0, "gone");
    assert!(p.skipped[0].1.contains("x.map"), "{}", p.skipped[0].1);
    // The job indices start at 0 for the first scenario that runs.
    assert_eq!(
        p.jobs
            .iter()
            .map(|j| (j.index, j.scenario))
            .collect::<Vec<_>>(),
        vec![(0, 0)]
    );
    // Without `optional` the same file is an error at the map key (line 5).
    let (_, line, key, _) = error_of(&format!("name = \"t\"\n{body}"), &d);
    assert_eq!((line, key.as_str()), (5, "map"));
}

#[test]
fn only_selects_pairs_and_names_unknown_ones() {
    let d = dir("only");
    let pairs = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../scenarios/pairs/office.toml");
    let text = |only: &str| {
        format!(
            "name = \"t\"\n[[scenario]]\nname = \"o\"\nkind = \"drive\"\npairs = \"{}\"\nonly = [{only}]\nplanners = [\"astar\"]\n",
            pairs.display()
        )
    };
    let suite = SuiteFile::from_toml_str(&text("\"e-to-a\", \"a-to-e\""), &d.join("s.toml"), &d)
        .expect("parses");
    let p = prepare(suite, &burger(), None).expect("prepares");
    // In the pairs file's order, whatever the order of `only`.
    let names: Vec<_> = p.scenarios[0]
        .queries
        .iter()
        .map(|q| q.pair.clone())
        .collect();
    assert_eq!(
        names,
        vec![Some("a-to-e".to_string()), Some("e-to-a".to_string())]
    );
    let (_, line, key, message) = error_of(&text("\"a-to-e\", \"nowhere\""), &d);
    assert_eq!((line, key.as_str()), (6, "only"), "{message}");
    assert!(message.contains("nowhere"));
}
