//! The modules stand in floors, and each imports only from the floors below
//! it. This reads every `crate::` path in `src/` and fails on an import that
//! points up (or sideways) and on any cycle, naming the file.

use std::collections::{BTreeMap, BTreeSet};
use std::path::{Path, PathBuf};

/// Bottom to top, as the README's layout section draws them; modules on
/// one floor may not import each other.
const FLOORS: &[&[&str]] = &[
    &["model", "metric"],
    &["scene"],
    &["import"],
    &["reference"],
    &["render"],
    &["bench"],
    &["app"],
    &["cli"],
];

/// The floor a module stands on (0 is the bottom).
fn floor(module: &str) -> Option<usize> {
    FLOORS.iter().position(|f| f.contains(&module))
}

fn rust_files(dir: &Path, out: &mut Vec<PathBuf>) {
    for entry in std::fs::read_dir(dir).unwrap() {
        let path = entry.unwrap().path();
        if path.is_dir() {
            rust_files(&path, out);
        } else if path.extension().is_some_and(|e| e == "rs") {
            out.push(path);
        }
    }
}

/// The top-level module a file under `src/` belongs to (None: lib.rs, main.rs).
fn module_of(src: &Path, file: &Path) -> Option<String> {
    let rel = file.strip_prefix(src).unwrap();
    let first = rel.components().next()?.as_os_str().to_str()?.to_string();
    let name = first.strip_suffix(".rs").unwrap_or(&first).to_string();
    (name != "lib" && name != "main").then_some(name)
}

/// The top-level modules a file names through `crate::…` (in `use` lists too).
fn imports(text: &str) -> BTreeSet<String> {
    let mut out = BTreeSet::new();
    for line in text.lines().map(str::trim) {
        if line.starts_with("//") {
            continue;
        }
        // `use crate::{a, b::c}` names several at once.
        let mut rest = line;
        while let Some(i) = rest.find("crate::") {
            rest = &rest[i + "crate::".len()..];
            let group = rest.strip_prefix('{');
            let names: Vec<&str> = match group {
                Some(g) => g
                    .split(['}', ';'])
                    .next()
                    .unwrap_or("")
                    .split(',')
                    .collect(),
                None => vec![rest],
            };
            for n in names {
                let n = n.trim();
                let end = n
                    .find(|c: char| !(c.is_alphanumeric() || c == '_'))
                    .unwrap_or(n.len());
                if end > 0 {
                    out.insert(n[..end].to_string());
                }
            }
        }
    }
    out
}

fn edges() -> BTreeMap<(String, String), PathBuf> {
    let src = Path::new(env!("CARGO_MANIFEST_DIR")).join("src");
    let mut files = Vec::new();
    rust_files(&src, &mut files);
    let mut edges = BTreeMap::new();
    for file in files {
        let Some(from) = module_of(&src, &file) else {
            continue;
        };
        let text = std::fs::read_to_string(&file).unwrap();
        for to in imports(&text) {
            if to != from && floor(&to).is_some() {
                edges.entry((from.clone(), to)).or_insert(file.clone());
            }
        }
    }
    edges
}

#[test]
fn every_module_is_on_a_floor() {
    let src = Path::new(env!("CARGO_MANIFEST_DIR")).join("src");
    let mut files = Vec::new();
    rust_files(&src, &mut files);
    for file in files {
        if let Some(m) = module_of(&src, &file) {
            assert!(floor(&m).is_some(), "{} is on no floor", file.display());
        }
    }
}

#[test]
fn imports_point_down_and_close_no_cycle() {
    let floor = |m: &str| floor(m).unwrap();
    let edges = edges();
    assert!(
        !edges.is_empty(),
        "found no crate:: imports at all: the reader is broken"
    );
    let upward: Vec<String> = edges
        .iter()
        .filter(|((from, to), _)| floor(to) >= floor(from))
        .map(|((from, to), file)| format!("{from} → {to} ({})", file.display()))
        .collect();
    assert!(
        upward.is_empty(),
        "imports that point up or sideways:\n{}",
        upward.join("\n")
    );
}

/// The sibling files a file under `src/<folder>/` names, through
/// `super::name` (in a file directly in the folder) or `crate::<folder>::name`.
/// `mod.rs` is the folder's root and is left out: its children name it by
/// design.
fn sibling_edges() -> BTreeMap<String, BTreeSet<(String, String)>> {
    let src = Path::new(env!("CARGO_MANIFEST_DIR")).join("src");
    let mut files = Vec::new();
    rust_files(&src, &mut files);
    let mut out: BTreeMap<String, BTreeSet<(String, String)>> = BTreeMap::new();
    for file in files {
        let rel = file.strip_prefix(&src).unwrap();
        let parts: Vec<String> = rel
            .components()
            .map(|c| c.as_os_str().to_string_lossy().into_owned())
            .collect();
        let [folder, name] = parts.as_slice() else {
            continue;
        };
        let me = name.trim_end_matches(".rs").to_string();
        if me == "mod" {
            continue;
        }
        let text = std::fs::read_to_string(&file).unwrap();
        let crate_prefix = format!("crate::{folder}::");
        for line in text.lines().map(str::trim).filter(|l| !l.starts_with("//")) {
            for prefix in ["super::", crate_prefix.as_str()] {
                let mut rest = line;
                while let Some(i) = rest.find(prefix) {
                    rest = &rest[i + prefix.len()..];
                    let end = rest
                        .find(|c: char| !(c.is_alphanumeric() || c == '_'))
                        .unwrap_or(rest.len());
                    let to = &rest[..end];
                    let sibling = src.join(folder).join(format!("{to}.rs"));
                    if to != me && (sibling.exists() || src.join(folder).join(to).is_dir()) {
                        out.entry(folder.clone())
                            .or_default()
                            .insert((me.clone(), to.to_string()));
                    }
                }
            }
        }
    }
    out
}

/// A cycle in `edges`, if there is one, as the files along it.
fn find_cycle(edges: &BTreeSet<(String, String)>) -> Option<Vec<String>> {
    fn visit(
        node: &str,
        edges: &BTreeSet<(String, String)>,
        path: &mut Vec<String>,
        done: &mut BTreeSet<String>,
    ) -> Option<Vec<String>> {
        if let Some(i) = path.iter().position(|p| p == node) {
            let mut cycle = path[i..].to_vec();
            cycle.push(node.to_string());
            return Some(cycle);
        }
        if done.contains(node) {
            return None;
        }
        path.push(node.to_string());
        for (_, to) in edges.iter().filter(|(from, _)| from == node) {
            if let Some(c) = visit(to, edges, path, done) {
                return Some(c);
            }
        }
        path.pop();
        done.insert(node.to_string());
        None
    }
    let mut done = BTreeSet::new();
    edges
        .iter()
        .find_map(|(from, _)| visit(from, edges, &mut Vec::new(), &mut done))
}

#[test]
fn no_folder_has_a_circle_between_its_files() {
    let all = sibling_edges();
    assert!(
        all.get("app").is_some_and(|e| !e.is_empty()),
        "found no sibling imports in app/: the reader is broken"
    );
    let circles: Vec<String> = all
        .iter()
        .filter_map(|(folder, edges)| {
            find_cycle(edges).map(|c| format!("{folder}/: {}", c.join(" → ")))
        })
        .collect();
    assert!(
        circles.is_empty(),
        "file-level circles:\n{}",
        circles.join("\n")
    );
}

#[test]
fn the_cycle_finder_finds_a_planted_circle() {
    let edge = |a: &str, b: &str| (a.to_string(), b.to_string());
    let acyclic: BTreeSet<_> = [edge("a", "b"), edge("b", "c"), edge("a", "c")].into();
    assert_eq!(find_cycle(&acyclic), None);
    let mut cyclic = acyclic.clone();
    cyclic.insert(edge("c", "a"));
    assert!(
        find_cycle(&cyclic).is_some_and(|c| c.len() == 4),
        "{cyclic:?}"
    );
}

#[test]
fn the_reader_sees_grouped_and_nested_imports() {
    let found = imports(
        "use crate::{model, scene::Scene};\nlet x = crate::render::shader::X;\n// crate::app",
    );
    let expected: BTreeSet<String> = ["model", "scene", "render"].map(String::from).into();
    assert_eq!(found, expected);
}
