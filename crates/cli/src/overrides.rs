//! `--set [PLANNER:]KEY=VALUE`: strict planner overrides, checked against the planners the user
//! listed and the keys each of them has, with messages in the user's words.

use antnav_planners as registry;
use anyhow::{Result, bail};

/// The overrides of each listed planner (in the order of `planners`) and notes on what a
/// global `--set` skipped.
#[derive(Debug, Default, PartialEq)]
pub struct Split {
    /// `(key, value)` pairs per planner, in the order given.
    pub per_planner: Vec<Vec<(String, String)>>,
    /// One line per global `--set` that some listed planner does not have.
    pub notes: Vec<String>,
}

/// Splits `set` over `planners` (the `--planner` list, as the user typed it).
///
/// `PLANNER:KEY=VALUE` must name a listed planner that has `KEY`; `KEY=VALUE` goes to every
/// listed planner that has `KEY`, must reach at least one, and adds a note naming the ones it
/// skipped. Values are checked when the planners are built.
pub fn split(planners: &[String], set: &[String]) -> Result<Split> {
    let list = planners.join(",");
    let mut keys = Vec::with_capacity(planners.len());
    for p in planners {
        keys.push(registry::parameter_names(p).map_err(|e| anyhow::anyhow!("--planner {e}"))?);
    }
    let mut out = Split {
        per_planner: vec![Vec::new(); planners.len()],
        notes: Vec::new(),
    };
    for item in set {
        let (target, kv) = match item.split_once(':') {
            Some((p, kv)) if !p.contains('=') => (Some(p.trim()), kv),
            _ => (None, item.as_str()),
        };
        let Some((k, v)) = kv.split_once('=') else {
            bail!("--set {item}: expected [PLANNER:]KEY=VALUE");
        };
        let (k, v) = (k.trim(), v.trim());
        if k.is_empty() {
            bail!("--set {item}: the key before `=` is empty");
        }
        let has = |i: usize| keys[i].contains(&k);
        match target {
            Some(t) => {
                let Some(i) = planners.iter().position(|p| p == t) else {
                    bail!("--set {item}: no planner `{t}` in --planner {list}");
                };
                if !has(i) {
                    bail!("--set {item}: {}", missing_key(t, k, &keys[i]));
                }
                out.per_planner[i].push((k.to_string(), v.to_string()));
            }
            None => {
                let with: Vec<usize> = (0..planners.len()).filter(|&i| has(i)).collect();
                if with.is_empty() {
                    let why: Vec<String> = planners
                        .iter()
                        .zip(&keys)
                        .map(|(p, ks)| missing_key(p, k, ks))
                        .collect();
                    bail!(
                        "--set {item}: no planner in --planner {list} has `{k}` ({})",
                        why.join("; ")
                    );
                }
                for &i in &with {
                    out.per_planner[i].push((k.to_string(), v.to_string()));
                }
                let skipped: Vec<&str> = (0..planners.len())
                    .filter(|i| !with.contains(i))
                    .map(|i| planners[i].as_str())
                    .collect();
                if !skipped.is_empty() {
                    let applied: Vec<&str> = with.iter().map(|&i| planners[i].as_str()).collect();
                    out.notes.push(format!(
                        "--set {item} applies to {}; skipped {} (no parameter `{k}`)",
                        applied.join(", "),
                        skipped.join(", ")
                    ));
                }
            }
        }
    }
    Ok(out)
}

/// "planner `p` has no parameter `k` (it has: ...)", or "... has no parameters".
fn missing_key(planner: &str, key: &str, known: &[&str]) -> String {
    if known.is_empty() {
        format!("planner `{planner}` has no parameters")
    } else {
        format!(
            "planner `{planner}` has no parameter `{key}` (it has: {})",
            known.join(", ")
        )
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn owned(v: &[&str]) -> Vec<String> {
        v.iter().map(|s| s.to_string()).collect()
    }

    fn err(planners: &[&str], set: &[&str]) -> String {
        split(&owned(planners), &owned(set))
            .err()
            .map(|e| format!("{e:#}"))
            .unwrap_or_default()
    }

    #[test]
    fn targeted_overrides_reach_only_their_planner() {
        let s = split(
            &owned(&["aco", "ieaco"]),
            &owned(&["ants=10", "ieaco:alpha=2"]),
        )
        .unwrap();
        assert_eq!(s.per_planner[0], vec![("ants".into(), "10".into())]);
        assert_eq!(
            s.per_planner[1],
            vec![("ants".into(), "10".into()), ("alpha".into(), "2".into())]
        );
        assert!(s.notes.is_empty());
    }

    #[test]
    fn a_planner_not_listed_or_a_missing_key_is_an_error_in_the_users_words() {
        assert_eq!(
            err(&["ieaco"], &["iaeco:ants=3"]),
            "--set iaeco:ants=3: no planner `iaeco` in --planner ieaco"
        );
        assert_eq!(
            err(&["ieaco"], &["aco:ants=3"]),
            "--set aco:ants=3: no planner `aco` in --planner ieaco"
        );
        assert_eq!(
            err(&["ieaco", "astar"], &["astar:ants=3"]),
            "--set astar:ants=3: planner `astar` has no parameters"
        );
        let e = err(&["ieaco"], &["ieaco:antz=3"]);
        assert!(
            e.starts_with(
                "--set ieaco:antz=3: planner `ieaco` has no parameter `antz` (it has: ants,"
            ),
            "{e}"
        );
        let e = err(&["ieaco", "astar"], &["antz=3"]);
        assert!(
            e.starts_with("--set antz=3: no planner in --planner ieaco,astar has `antz`")
                && e.contains("planner `astar` has no parameters"),
            "{e}"
        );
        assert_eq!(
            err(&["ieaco"], &["ants"]),
            "--set ants: expected [PLANNER:]KEY=VALUE"
        );
        assert!(err(&["bogus"], &[]).contains("unknown planner `bogus`"));
        assert!(!err(&["bogus"], &[]).contains("override"));
    }

    #[test]
    fn a_global_override_skips_planners_without_the_key_and_says_so() {
        let s = split(&owned(&["aco", "ieaco", "astar"]), &owned(&["ants=30"])).unwrap();
        assert_eq!(s.per_planner[0], vec![("ants".into(), "30".into())]);
        assert_eq!(s.per_planner[1], vec![("ants".into(), "30".into())]);
        assert!(s.per_planner[2].is_empty());
        assert_eq!(
            s.notes,
            vec!["--set ants=30 applies to aco, ieaco; skipped astar (no parameter `ants`)"]
        );
    }
}
