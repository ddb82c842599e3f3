//! docs/architecture.md against the repository: every workspace member has a
//! row in the crate table, every dependency of one library crate on another
//! is named in one sentence of its section, and the two module rules hold (no import circle
//! between a crate's top-level modules; a CLI subcommand imports shared
//! groups only).

use std::collections::{BTreeMap, BTreeSet};
use std::path::{Path, PathBuf};

fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

/// The `members` of the root Cargo.toml's `[workspace]` (the quoted
/// strings of its `members = [...]`, on one line or several).
fn members() -> Vec<String> {
    let text = std::fs::read_to_string(root().join("Cargo.toml")).unwrap();
    let ws = text.split("[workspace]").nth(1).unwrap();
    let list = ws.split("members").nth(1).unwrap();
    let list = &list[list.find('[').unwrap() + 1..list.find(']').unwrap()];
    list.split('"')
        .skip(1)
        .step_by(2)
        .map(str::to_string)
        .collect()
}

#[test]
fn every_workspace_member_has_a_row_in_the_crate_table() {
    let doc = std::fs::read_to_string(root().join("docs/architecture.md")).unwrap();
    let table: Vec<&str> = doc
        .split("## The crates")
        .nth(1)
        .unwrap()
        .lines()
        .skip_while(|l| !l.starts_with('|'))
        .take_while(|l| l.starts_with('|'))
        .collect();
    let paths: BTreeSet<String> = table
        .iter()
        .filter_map(|row| row.split('|').nth(2))
        .map(|cell| cell.trim().trim_matches('`').to_string())
        .collect();
    let members = members();
    assert!(members.len() >= 7, "{members:?}");
    for m in &members {
        assert!(
            paths.contains(m),
            "workspace member {m} has no row in docs/architecture.md's crate table (paths: {paths:?})"
        );
        assert!(root().join(m).join("Cargo.toml").exists(), "{m}");
    }
}

/// The top-level module (`foo` for `foo.rs` or `foo/`) of each `.rs` file
/// under `dir`, and the top-level modules each one names as `crate::x` or
/// in a `use crate::{x, ...}`.
#[test]
fn every_dependency_between_library_crates_is_written_down() {
    let doc = std::fs::read_to_string(root().join("docs/architecture.md")).unwrap();
    let section = doc.split("## The flow").next().unwrap();
    let sentences: Vec<String> = section
        .split(". ")
        .map(|s| s.split_whitespace().collect::<Vec<_>>().join(" "))
        .collect();
    let mut edges = 0;
    for m in members() {
        let manifest = std::fs::read_to_string(root().join(&m).join("Cargo.toml")).unwrap();
        let name = manifest
            .lines()
            .find_map(|l| l.strip_prefix("name = "))
            .unwrap()
            .trim_matches('"')
            .to_string();
        let deps = manifest
            .split("[dependencies]")
            .nth(1)
            .map_or("", |d| d.split("\n[").next().unwrap_or(d));
        // The facade and the front ends built on it (CLI, Python, FMU)
        // compose the libraries; only the libraries' own edges are listed.
        let front_end = deps
            .lines()
            .any(|l| l.starts_with("envsim.") || l.starts_with("envsim ="));
        if name == "envsim" || front_end {
            continue;
        }
        for dep in deps.lines().filter_map(|l| {
            l.split(|c: char| c.is_whitespace() || c == '.' || c == '=')
                .next()
                .filter(|w| w.starts_with("envsim-"))
        }) {
            edges += 1;
            let (a, b) = (format!("`{name}`"), format!("`{dep}`"));
            assert!(
                sentences.iter().any(|s| s.contains(&a) && s.contains(&b)),
                "{name} depends on {dep}: say so in docs/architecture.md's crate section"
            );
        }
    }
    assert!(edges >= 3, "{edges} edges found");
}

fn imports(dir: &Path) -> BTreeMap<String, BTreeSet<String>> {
    let mut files = Vec::new();
    let mut stack = vec![dir.to_path_buf()];
    while let Some(d) = stack.pop() {
        for e in std::fs::read_dir(&d).unwrap() {
            let p = e.unwrap().path();
            if p.is_dir() {
                stack.push(p);
            } else if p.extension().is_some_and(|x| x == "rs") {
                files.push(p);
            }
        }
    }
    let top: BTreeSet<String> = std::fs::read_dir(dir)
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter_map(|p| {
            let stem = p.file_stem()?.to_str()?.to_string();
            (p.is_dir() || p.extension().is_some_and(|x| x == "rs")).then_some(stem)
        })
        .filter(|m| m != "main" && m != "lib")
        .collect();
    let mut graph: BTreeMap<String, BTreeSet<String>> = BTreeMap::new();
    for f in files {
        let rel = f.strip_prefix(dir).unwrap();
        let module = rel
            .components()
            .next()
            .unwrap()
            .as_os_str()
            .to_str()
            .unwrap()
            .trim_end_matches(".rs")
            .to_string();
        if !top.contains(&module) {
            continue;
        }
        let text = std::fs::read_to_string(&f).unwrap();
        // Test modules may reach anywhere.
        let text = text.split("#[cfg(test)]").next().unwrap();
        let used = graph.entry(module.clone()).or_default();
        for (i, _) in text.match_indices("crate::") {
            let rest = &text[i + "crate::".len()..];
            let names: Vec<&str> = if let Some(group) = rest.strip_prefix('{') {
                group
                    .split('}')
                    .next()
                    .unwrap()
                    .split(',')
                    .map(|n| n.trim().split("::").next().unwrap().trim())
                    .collect()
            } else {
                vec![
                    rest.split(|c: char| !(c.is_alphanumeric() || c == '_'))
                        .next()
                        .unwrap(),
                ]
            };
            for n in names {
                if top.contains(n) && n != module {
                    used.insert(n.to_string());
                }
            }
        }
    }
    graph
}

/// A cycle of the graph, if any.
fn cycle(graph: &BTreeMap<String, BTreeSet<String>>) -> Option<Vec<String>> {
    fn visit(
        n: &str,
        graph: &BTreeMap<String, BTreeSet<String>>,
        path: &mut Vec<String>,
        done: &mut BTreeSet<String>,
    ) -> Option<Vec<String>> {
        if let Some(at) = path.iter().position(|p| p == n) {
            let mut c = path[at..].to_vec();
            c.push(n.to_string());
            return Some(c);
        }
        if done.contains(n) {
            return None;
        }
        path.push(n.to_string());
        for m in graph.get(n).into_iter().flatten() {
            if let Some(c) = visit(m, graph, path, done) {
                return Some(c);
            }
        }
        path.pop();
        done.insert(n.to_string());
        None
    }
    let mut done = BTreeSet::new();
    for n in graph.keys() {
        if let Some(c) = visit(n, graph, &mut Vec::new(), &mut done) {
            return Some(c);
        }
    }
    None
}

#[test]
fn the_cycle_finder_finds_a_cycle() {
    let mut g = BTreeMap::new();
    g.insert("a".to_string(), BTreeSet::from(["b".to_string()]));
    g.insert("b".to_string(), BTreeSet::from(["c".to_string()]));
    g.insert("c".to_string(), BTreeSet::from(["a".to_string()]));
    assert_eq!(cycle(&g).unwrap(), ["a", "b", "c", "a"]);
    g.insert("c".to_string(), BTreeSet::new());
    assert_eq!(cycle(&g), None);
}

/// Imports that close a circle today and are on their way out, each with
/// the reason; the test fails when a listed import is gone (remove it
/// here) as when a new circle appears.
const KNOWN: &[(&str, &str, &str)] = &[];

#[test]
fn no_import_circle_between_top_level_modules() {
    for dir in ["src", "crates/cli/src"] {
        let mut graph = imports(&root().join(dir));
        for (d, from, to) in KNOWN {
            if *d == dir {
                let edges = graph.get_mut(*from).unwrap();
                assert!(
                    edges.remove(*to),
                    "{dir}: {from} no longer imports {to}: remove it from KNOWN"
                );
            }
        }
        assert!(graph.len() > 5, "{dir}: {graph:?}");
        assert_eq!(cycle(&graph), None, "{dir}: an import circle");
    }
}

/// The subcommands of the CLI: the files `main.rs` dispatches a `Command`
/// to (`filter::run`, `simulate::run`, `ring::run_modes`, ...).
fn subcommands() -> BTreeSet<String> {
    let main = std::fs::read_to_string(root().join("crates/cli/src/main.rs")).unwrap();
    main.lines()
        .filter_map(|l| l.trim().strip_prefix("Command::"))
        .filter_map(|l| l.split("=>").nth(1))
        .filter_map(|call| {
            // The module of the last `module::function(` call on the line:
            // `filter::run(a)`, or `spacing(&a.road, filter::run(a))`.
            let call = call.trim();
            let (head, _) = call.rsplit_once("::")?;
            let m: String = head
                .chars()
                .rev()
                .take_while(|c| c.is_ascii_lowercase() || *c == '_' || c.is_ascii_digit())
                .collect::<Vec<_>>()
                .into_iter()
                .rev()
                .collect();
            (!m.is_empty()).then_some(m)
        })
        .filter(|m| m != "clap_complete" && m != "io")
        .collect()
}

#[test]
fn a_subcommand_imports_shared_groups_only() {
    let subs = subcommands();
    assert!(
        ["filter", "simulate", "ring"]
            .iter()
            .all(|s| subs.contains(*s)),
        "{subs:?}"
    );
    let graph = imports(&root().join("crates/cli/src"));
    for s in &subs {
        for used in graph.get(s).into_iter().flatten() {
            assert!(
                !subs.contains(used),
                "the subcommand {s} imports from the subcommand {used}: move what both need to args/"
            );
        }
    }
}
