//! `cargo xtask layers`: modules import one way. For every library crate of the workspace it reads
//! each source file's module path and the module paths it names (`crate::a::b`, `super::x`,
//! `self::y`, in `use` lines and inline), turns each into an edge between the two sibling modules
//! under their deepest common parent (a child naming its parent, or a parent its child, is no
//! edge: a module is read with its children), and fails on any cycle among siblings, printing it.
//!
//! What a path names is resolved the way rustc resolves it, closely enough for a check: the
//! longest prefix that is a module of the crate; a name re-exported at the crate root
//! (`pub use search::plan_search;` in `lib.rs`) is traced to the module it comes from, so going
//! through the root does not hide a cycle. Comments and string literals are skipped by a small
//! lexer, so a doc link to `crate::x` is no import. (Doc links make no build order; this check is
//! about what code depends on.)

use std::collections::{BTreeMap, BTreeSet};
use std::path::{Path, PathBuf};

use anyhow::{Context, Result};

/// A module path inside one crate: `[]` is the crate root, `["search", "rules"]` is
/// `crate::search::rules`.
type ModPath = Vec<String>;

/// One crate's modules: each module's file and the paths its code names.
#[derive(Debug, Default)]
struct CrateModules {
    /// Module path → the paths named in its file (each a list of segments, starting at
    /// `crate`, `super` or `self`).
    named: BTreeMap<ModPath, Vec<Vec<String>>>,
    /// Root re-exports: name → the module path it comes from.
    root_reexports: BTreeMap<String, ModPath>,
}

/// A cycle found: the crate, the parent module and the siblings in the cycle, in order.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Cycle {
    /// Crate folder name (`planner`).
    pub krate: String,
    /// The common parent (`crate` or `crate::search`).
    pub parent: String,
    /// The modules in the cycle, each importing the next (and the last the first).
    pub modules: Vec<String>,
    /// One import for each step of the cycle: `crate::a names crate::b::X`.
    pub witnesses: Vec<String>,
    /// Every module caught in the same tangle (the strongly connected component), sorted.
    pub tangle: Vec<String>,
}

/// Strips comments, string and char literals from Rust source, keeping line structure.
fn code_only(src: &str) -> String {
    let b: Vec<char> = src.chars().collect();
    let mut out = String::with_capacity(src.len());
    let mut i = 0;
    while i < b.len() {
        let c = b[i];
        let next = b.get(i + 1).copied();
        if c == '/' && next == Some('/') {
            while i < b.len() && b[i] != '\n' {
                i += 1;
            }
        } else if c == '/' && next == Some('*') {
            let mut depth = 0usize;
            while i < b.len() {
                if b[i] == '/' && b.get(i + 1) == Some(&'*') {
                    depth += 1;
                    i += 2;
                } else if b[i] == '*' && b.get(i + 1) == Some(&'/') {
                    depth -= 1;
                    i += 2;
                    if depth == 0 {
                        break;
                    }
                } else {
                    if b[i] == '\n' {
                        out.push('\n');
                    }
                    i += 1;
                }
            }
        } else if c == 'r' && (next == Some('"') || next == Some('#')) && raw_string_at(&b, i) {
            // r"..." or r#"..."#
            let mut j = i + 1;
            let mut hashes = 0;
            while b.get(j) == Some(&'#') {
                hashes += 1;
                j += 1;
            }
            j += 1; // the quote
            loop {
                if j >= b.len() {
                    break;
                }
                if b[j] == '"' && (0..hashes).all(|h| b.get(j + 1 + h) == Some(&'#')) {
                    j += 1 + hashes;
                    break;
                }
                if b[j] == '\n' {
                    out.push('\n');
                }
                j += 1;
            }
            out.push_str("\"\"");
            i = j;
        } else if c == '"' {
            i += 1;
            while i < b.len() && b[i] != '"' {
                if b[i] == '\\' {
                    i += 1;
                }
                if b.get(i) == Some(&'\n') {
                    out.push('\n');
                }
                i += 1;
            }
            i += 1;
            out.push_str("\"\"");
        } else if c == '\'' {
            // A char literal ('a', '\n', '\u{..}') or a lifetime ('a): a literal closes within
            // a few characters.
            let close = if next == Some('\\') {
                (i + 2..(i + 12).min(b.len())).find(|&k| b[k] == '\'')
            } else if b.get(i + 2) == Some(&'\'') {
                Some(i + 2)
            } else {
                None
            };
            match close {
                Some(k) => {
                    out.push_str("' '");
                    i = k + 1;
                }
                None => {
                    out.push(c);
                    i += 1;
                }
            }
        } else {
            out.push(c);
            i += 1;
        }
    }
    out
}

fn raw_string_at(b: &[char], i: usize) -> bool {
    // `r` must start a token (not the end of an identifier such as `for`).
    if i > 0 && (b[i - 1].is_alphanumeric() || b[i - 1] == '_') {
        return false;
    }
    let mut j = i + 1;
    while b.get(j) == Some(&'#') {
        j += 1;
    }
    b.get(j) == Some(&'"')
}

/// Every path starting with `crate`, `super` or `self` in `code`, with `use` groups expanded
/// (`use crate::a::{b, c::d}` gives `crate::a::b` and `crate::a::c::d`).
fn named_paths(code: &str) -> Vec<Vec<String>> {
    let toks = tokens(code);
    let mut out = Vec::new();
    let mut i = 0;
    while i < toks.len() {
        let t = toks[i].as_str();
        let starts = matches!(t, "crate" | "super" | "self")
            && toks.get(i + 1).map(String::as_str) == Some("::")
            && !(i > 0 && toks[i - 1] == "::");
        if !starts {
            i += 1;
            continue;
        }
        let mut prefix = vec![t.to_string()];
        let mut j = i + 1;
        while toks.get(j).map(String::as_str) == Some("::") {
            match toks.get(j + 1).map(String::as_str) {
                Some("{") => {
                    let (paths, end) = group(&toks, j + 2);
                    for p in paths {
                        let mut full = prefix.clone();
                        full.extend(p);
                        out.push(full);
                    }
                    j = end;
                    prefix.clear();
                    break;
                }
                Some(seg) if is_ident(seg) || seg == "*" => {
                    prefix.push(seg.to_string());
                    j += 2;
                }
                _ => break,
            }
        }
        if !prefix.is_empty() {
            out.push(prefix);
        }
        i = j.max(i + 1);
    }
    out
}

/// The paths of a `use` group starting at token `i` (just after `{`), and the index after `}`.
fn group(toks: &[String], mut i: usize) -> (Vec<Vec<String>>, usize) {
    let mut out = Vec::new();
    let mut current: Vec<String> = Vec::new();
    while i < toks.len() {
        match toks[i].as_str() {
            "}" => {
                if !current.is_empty() {
                    out.push(current);
                }
                return (out, i + 1);
            }
            "," => {
                if !current.is_empty() {
                    out.push(std::mem::take(&mut current));
                }
                i += 1;
            }
            "::" if toks.get(i + 1).map(String::as_str) == Some("{") => {
                let (inner, end) = group(toks, i + 2);
                for p in inner {
                    let mut full = current.clone();
                    full.extend(p);
                    out.push(full);
                }
                current.clear();
                i = end;
            }
            "::" => i += 1,
            "as" => {
                // `x as y`: the name imported is x; skip the alias.
                i += 2;
            }
            t if is_ident(t) || t == "*" => {
                current.push(t.to_string());
                i += 1;
            }
            _ => i += 1,
        }
    }
    (out, i)
}

fn is_ident(t: &str) -> bool {
    t.chars()
        .next()
        .is_some_and(|c| c.is_alphabetic() || c == '_')
        && t.chars().all(|c| c.is_alphanumeric() || c == '_')
}

/// Identifiers, `::` and single punctuation characters.
fn tokens(code: &str) -> Vec<String> {
    let b: Vec<char> = code.chars().collect();
    let mut out = Vec::new();
    let mut i = 0;
    while i < b.len() {
        let c = b[i];
        if c.is_alphanumeric() || c == '_' {
            let s = i;
            while i < b.len() && (b[i].is_alphanumeric() || b[i] == '_') {
                i += 1;
            }
            out.push(b[s..i].iter().collect());
        } else if c == ':' && b.get(i + 1) == Some(&':') {
            out.push("::".into());
            i += 2;
        } else if c.is_whitespace() {
            i += 1;
        } else {
            out.push(c.to_string());
            i += 1;
        }
    }
    out
}

/// The module path of a source file under `src/` (`None` for a file that is not a module of
/// the library: `main.rs`, `bin/`).
fn module_of(src: &Path, file: &Path) -> Option<ModPath> {
    let rel = file.strip_prefix(src).ok()?;
    let mut parts: Vec<String> = rel
        .iter()
        .map(|p| p.to_string_lossy().into_owned())
        .collect();
    let last = parts.pop()?;
    if parts.first().map(String::as_str) == Some("bin") {
        return None;
    }
    let stem = last.strip_suffix(".rs")?;
    match stem {
        "lib" if parts.is_empty() => {}
        "main" if parts.is_empty() => return None,
        "mod" => {}
        s => parts.push(s.to_string()),
    }
    Some(parts)
}

fn rust_files(dir: &Path, out: &mut Vec<PathBuf>) -> Result<()> {
    let mut entries: Vec<_> = std::fs::read_dir(dir)
        .with_context(|| format!("cannot read {}", dir.display()))?
        .collect::<std::result::Result<_, _>>()?;
    entries.sort_by_key(|e| e.path());
    for e in entries {
        let p = e.path();
        if p.is_dir() {
            rust_files(&p, out)?;
        } else if p.extension().is_some_and(|x| x == "rs") {
            out.push(p);
        }
    }
    Ok(())
}

fn read_crate(src: &Path) -> Result<CrateModules> {
    let mut files = Vec::new();
    rust_files(src, &mut files)?;
    let mut m = CrateModules::default();
    for f in files {
        let Some(path) = module_of(src, &f) else {
            continue;
        };
        let text = std::fs::read_to_string(&f).with_context(|| format!("{}", f.display()))?;
        let code = code_only(&text);
        let named = named_paths(&code);
        if path.is_empty() {
            // Root re-exports: `pub use a::b::{X, Y}` (a path not starting at crate/super/self).
            for line in code.split(';') {
                let line = line.trim();
                let Some(rest) = line
                    .strip_prefix("pub use ")
                    .or_else(|| line.strip_prefix("pub(crate) use "))
                else {
                    continue;
                };
                for p in named_paths(&format!("crate::{rest}")) {
                    if let Some(name) = p.last() {
                        m.root_reexports
                            .insert(name.clone(), p[1..p.len() - 1].to_vec());
                    }
                }
            }
        }
        m.named.entry(path).or_default().extend(named);
    }
    Ok(m)
}

/// The module a path names, as seen from module `from`.
fn resolve(m: &CrateModules, from: &ModPath, path: &[String]) -> Option<ModPath> {
    let mut base: ModPath = match path.first()?.as_str() {
        "crate" => Vec::new(),
        "self" => from.clone(),
        "super" => {
            let mut b = from.clone();
            b.pop();
            b
        }
        _ => return None,
    };
    let mut rest = &path[1..];
    while rest.first().map(String::as_str) == Some("super") {
        base.pop();
        rest = &rest[1..];
    }
    let mut best = base.clone();
    let mut cur = base;
    for (k, seg) in rest.iter().enumerate() {
        cur.push(seg.clone());
        if m.named.contains_key(&cur) {
            best = cur.clone();
        } else {
            // A name re-exported at the root: where it comes from.
            if k == 0 && best.is_empty() {
                if let Some(src) = m.root_reexports.get(seg) {
                    return Some(src.clone());
                }
            }
            break;
        }
    }
    Some(best)
}

fn show(p: &ModPath) -> String {
    if p.is_empty() {
        "crate".into()
    } else {
        format!("crate::{}", p.join("::"))
    }
}

/// The cycles of one crate's sibling-module import graph.
fn crate_cycles(krate: &str, m: &CrateModules) -> Vec<Cycle> {
    // parent → (from child → to child → witness)
    type Edges = BTreeMap<String, BTreeMap<String, String>>;
    let mut graphs: BTreeMap<ModPath, Edges> = BTreeMap::new();
    for (from, paths) in &m.named {
        for p in paths {
            let Some(to) = resolve(m, from, p) else {
                continue;
            };
            let common = from.iter().zip(&to).take_while(|(a, b)| a == b).count();
            if common == from.len() || common == to.len() {
                continue; // the same module, an ancestor or a descendant
            }
            let parent = from[..common].to_vec();
            let (a, b) = (from[common].clone(), to[common].clone());
            graphs
                .entry(parent)
                .or_default()
                .entry(a)
                .or_default()
                .entry(b)
                .or_insert_with(|| format!("{} names {}", show(from), p.join("::")));
        }
    }
    let mut out = Vec::new();
    for (parent, edges) in &graphs {
        for scc in strongly_connected(edges) {
            if scc.len() < 2 {
                continue;
            }
            let cycle = a_cycle_in(edges, &scc);
            let witnesses = cycle
                .iter()
                .zip(cycle.iter().cycle().skip(1))
                .map(|(a, b)| edges[a][b].clone())
                .collect();
            out.push(Cycle {
                krate: krate.to_string(),
                parent: show(parent),
                modules: cycle,
                witnesses,
                tangle: scc.clone(),
            });
        }
    }
    out
}

/// Tarjan's strongly connected components (sorted members, deterministic order).
fn strongly_connected(edges: &BTreeMap<String, BTreeMap<String, String>>) -> Vec<Vec<String>> {
    let nodes: BTreeSet<&String> = edges
        .keys()
        .chain(edges.values().flat_map(|m| m.keys()))
        .collect();
    let nodes: Vec<&String> = nodes.into_iter().collect();
    let index_of: BTreeMap<&String, usize> =
        nodes.iter().enumerate().map(|(i, n)| (*n, i)).collect();
    let succ: Vec<Vec<usize>> = nodes
        .iter()
        .map(|n| {
            edges
                .get(*n)
                .map(|m| m.keys().map(|k| index_of[k]).collect())
                .unwrap_or_default()
        })
        .collect();
    struct T {
        index: Vec<Option<usize>>,
        low: Vec<usize>,
        on: Vec<bool>,
        stack: Vec<usize>,
        next: usize,
        out: Vec<Vec<usize>>,
    }
    fn visit(v: usize, succ: &[Vec<usize>], t: &mut T) {
        t.index[v] = Some(t.next);
        t.low[v] = t.next;
        t.next += 1;
        t.stack.push(v);
        t.on[v] = true;
        for &w in &succ[v] {
            match t.index[w] {
                None => {
                    visit(w, succ, t);
                    t.low[v] = t.low[v].min(t.low[w]);
                }
                Some(iw) if t.on[w] => t.low[v] = t.low[v].min(iw),
                Some(_) => {}
            }
        }
        if Some(t.low[v]) == t.index[v] {
            let mut comp = Vec::new();
            while let Some(w) = t.stack.pop() {
                t.on[w] = false;
                comp.push(w);
                if w == v {
                    break;
                }
            }
            t.out.push(comp);
        }
    }
    let n = nodes.len();
    let mut t = T {
        index: vec![None; n],
        low: vec![0; n],
        on: vec![false; n],
        stack: Vec::new(),
        next: 0,
        out: Vec::new(),
    };
    for v in 0..n {
        if t.index[v].is_none() {
            visit(v, &succ, &mut t);
        }
    }
    let mut comps: Vec<Vec<String>> = t
        .out
        .into_iter()
        .map(|c| {
            let mut names: Vec<String> = c.into_iter().map(|i| nodes[i].clone()).collect();
            names.sort();
            names
        })
        .collect();
    comps.sort();
    comps
}

/// One shortest cycle through the first member of a strongly connected component (breadth
/// first inside the component).
fn a_cycle_in(edges: &BTreeMap<String, BTreeMap<String, String>>, scc: &[String]) -> Vec<String> {
    let inside: BTreeSet<&String> = scc.iter().collect();
    let start = &scc[0];
    let mut prev: BTreeMap<&String, &String> = BTreeMap::new();
    let mut queue = std::collections::VecDeque::from([start]);
    while let Some(v) = queue.pop_front() {
        for w in edges.get(v).into_iter().flat_map(|m| m.keys()) {
            if !inside.contains(w) {
                continue;
            }
            if w == start {
                let mut cycle = vec![v.clone()];
                let mut cur = v;
                while cur != start {
                    cur = prev[cur];
                    cycle.push(cur.clone());
                }
                cycle.reverse();
                return cycle;
            }
            if !prev.contains_key(w) {
                prev.insert(w, v);
                queue.push_back(w);
            }
        }
    }
    scc.to_vec()
}

/// The cycles of every crate under `crates/` and of `xtask`.
pub fn cycles(root: &Path) -> Result<Vec<Cycle>> {
    let mut dirs: Vec<PathBuf> = std::fs::read_dir(root.join("crates"))?
        .filter_map(|e| e.ok().map(|e| e.path()))
        .filter(|p| p.join("src").is_dir())
        .collect();
    dirs.sort();
    dirs.push(root.join("xtask"));
    let mut out = Vec::new();
    for d in dirs {
        let name = d
            .file_name()
            .map(|n| n.to_string_lossy().into_owned())
            .unwrap_or_default();
        let m = read_crate(&d.join("src"))?;
        out.extend(crate_cycles(&name, &m));
    }
    Ok(out)
}

/// The crates that must never depend on others, directly or through a third (normal
/// dependencies, as `cargo tree -e normal` shows them): one crate per idea, so that a user who
/// takes the world or the judge does not compile a cell library or a planner.
pub const FORBIDDEN: &[(&str, &[&str])] = &[
    (
        "cgtc-mmg",
        &[
            "cgtc-cells",
            "cgtc-world",
            "cgtc-colregs",
            "cgtc-planner",
            "cgtc-sim",
        ],
    ),
    (
        "cgtc-cells",
        &["cgtc-world", "cgtc-colregs", "cgtc-planner"],
    ),
    (
        "cgtc-world",
        &["cgtc-cells", "cgtc-colregs", "cgtc-planner", "cgtc-sim"],
    ),
    ("cgtc-colregs", &["cgtc-cells", "cgtc-planner", "cgtc-sim"]),
    ("cgtc-planner", &["cgtc-experiments", "cgtc-sim"]),
    ("cgtc-sim", &["cgtc-experiments"]),
];

/// Each workspace crate's `cgtc-*` normal dependencies, from its `Cargo.toml`'s
/// `[dependencies]` table.
fn crate_dependencies(root: &Path) -> Result<BTreeMap<String, BTreeSet<String>>> {
    let mut out = BTreeMap::new();
    let mut dirs: Vec<PathBuf> = std::fs::read_dir(root.join("crates"))?
        .filter_map(|e| e.ok().map(|e| e.path()))
        .filter(|p| p.join("Cargo.toml").is_file())
        .collect();
    dirs.sort();
    for d in dirs {
        let text = std::fs::read_to_string(d.join("Cargo.toml"))?;
        let mut name = None;
        let mut deps = BTreeSet::new();
        let mut section = String::new();
        for line in text.lines().map(str::trim) {
            if line.starts_with('[') {
                section = line.to_string();
            } else if section == "[package]" && line.starts_with("name") {
                name = line.split('"').nth(1).map(str::to_string);
            } else if section == "[dependencies]" && line.starts_with("cgtc-") {
                if let Some(dep) = line.split(['.', ' ', '=']).next() {
                    deps.insert(dep.to_string());
                }
            }
        }
        if let Some(n) = name {
            out.insert(n, deps);
        }
    }
    Ok(out)
}

/// Every forbidden dependency, direct or transitive: `(crate, forbidden, path)`.
pub fn forbidden_dependencies(root: &Path) -> Result<Vec<(String, String, Vec<String>)>> {
    Ok(forbidden_in(&crate_dependencies(root)?))
}

/// [`forbidden_dependencies`] over a given dependency map.
fn forbidden_in(deps: &BTreeMap<String, BTreeSet<String>>) -> Vec<(String, String, Vec<String>)> {
    let mut found = Vec::new();
    for (krate, banned) in FORBIDDEN {
        // Breadth first from the crate, keeping the path.
        let mut prev: BTreeMap<String, String> = BTreeMap::new();
        let mut queue = std::collections::VecDeque::from([krate.to_string()]);
        let mut seen = BTreeSet::from([krate.to_string()]);
        while let Some(c) = queue.pop_front() {
            for d in deps.get(&c).into_iter().flatten() {
                if seen.insert(d.clone()) {
                    prev.insert(d.clone(), c.clone());
                    queue.push_back(d.clone());
                }
            }
        }
        for b in banned.iter() {
            if seen.contains(*b) {
                let mut path = vec![b.to_string()];
                while let Some(p) = prev.get(path.last().map(String::as_str).unwrap_or("")) {
                    path.push(p.clone());
                }
                path.reverse();
                found.push((krate.to_string(), b.to_string(), path));
            }
        }
    }
    found
}

/// `cargo xtask layers`: prints every cycle and every forbidden crate dependency; fails if
/// there is one.
pub fn run(root: &Path) -> Result<()> {
    let banned = forbidden_dependencies(root)?;
    for (k, b, path) in &banned {
        eprintln!("{k} must not depend on {b}, but does: {}", path.join(" → "));
    }
    let found = cycles(root)?;
    for c in &found {
        eprintln!(
            "{}: modules of {} import each other in a circle: {} → {}",
            c.krate,
            c.parent,
            c.modules.join(" → "),
            c.modules[0]
        );
        for w in &c.witnesses {
            eprintln!("    {w}");
        }
        if c.tangle.len() > c.modules.len() {
            eprintln!("    (the tangle holds {})", c.tangle.join(", "));
        }
    }
    if found.is_empty() && banned.is_empty() {
        eprintln!("layers: no module imports another in a circle, in any crate; no crate depends on one it must not");
        Ok(())
    } else if found.is_empty() {
        anyhow::bail!("{} forbidden crate dependencies", banned.len())
    } else {
        anyhow::bail!(
            "{} module cycle(s): move the shared part down into a module both can import",
            found.len()
        )
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn crate_of(files: &[(&[&str], &str)]) -> CrateModules {
        let mut m = CrateModules::default();
        for (path, src) in files {
            let p: ModPath = path.iter().map(|s| s.to_string()).collect();
            let code = code_only(src);
            if p.is_empty() {
                for line in code.split(';') {
                    if let Some(rest) = line.trim().strip_prefix("pub use ") {
                        for q in named_paths(&format!("crate::{rest}")) {
                            m.root_reexports.insert(
                                q.last().cloned().unwrap_or_default(),
                                q[1..q.len() - 1].to_vec(),
                            );
                        }
                    }
                }
            }
            m.named.entry(p).or_default().extend(named_paths(&code));
        }
        m
    }

    fn check(files: &[(&[&str], &str)], expected: &[&[&str]]) {
        let found: Vec<Vec<String>> = crate_cycles("t", &crate_of(files))
            .into_iter()
            .map(|c| c.modules)
            .collect();
        let expected: Vec<Vec<String>> = expected
            .iter()
            .map(|c| c.iter().map(|s| s.to_string()).collect())
            .collect();
        assert_eq!(found, expected);
    }

    #[test]
    fn paths_of_use_groups_and_inline_paths() {
        let p = named_paths(&code_only(
            "use crate::a::{b, c::{d, e as f}};\nfn x() { crate::g::h(); super::i::J; }\n// crate::no\nlet s = \"crate::no\";",
        ));
        let show: Vec<String> = p.iter().map(|q| q.join("::")).collect();
        assert_eq!(
            show,
            [
                "crate::a::b",
                "crate::a::c::d",
                "crate::a::c::e",
                "crate::g::h",
                "super::i::J"
            ]
        );
    }

    #[test]
    fn one_way_imports_are_no_cycle() {
        check(
            &[
                (&[], "mod a; mod b; mod c;"),
                (&["a"], ""),
                (&["b"], "use crate::a::X;"),
                (&["c"], "use crate::b::Y; use crate::a::Z;"),
            ],
            &[],
        );
    }

    #[test]
    fn a_two_module_circle_is_found() {
        check(
            &[
                (&["a"], "use crate::b::X;"),
                (&["b"], "fn f() { crate::a::g() }"),
            ],
            &[&["a", "b"]],
        );
    }

    #[test]
    fn a_circle_through_a_root_reexport_is_found() {
        check(
            &[
                (&[], "mod a; mod b; pub use b::Thing;"),
                (&["a"], "use crate::Thing;"),
                (&["b"], "use crate::a::Other;"),
            ],
            &[&["a", "b"]],
        );
    }

    #[test]
    fn siblings_inside_a_folder_are_checked_and_parents_are_not_edges() {
        check(
            &[
                (&["s"], "mod x; mod y; use x::A;"),
                (&["s", "x"], "use super::y::B; use super::*;"),
                (&["s", "y"], "use super::x::C;"),
            ],
            &[&["x", "y"]],
        );
    }

    #[test]
    fn a_three_module_circle_is_printed_in_order() {
        let m = crate_of(&[
            (&["a"], "use crate::b::X;"),
            (&["b"], "use crate::c::X;"),
            (&["c"], "use crate::a::X;"),
        ]);
        let c = crate_cycles("t", &m);
        assert_eq!(c.len(), 1);
        assert_eq!(c[0].modules, ["a", "b", "c"]);
        assert_eq!(c[0].witnesses.len(), 3);
    }

    /// The workspace's crates keep to their layers (`FORBIDDEN`).
    #[test]
    fn no_crate_of_the_workspace_depends_on_one_it_must_not() {
        let found = forbidden_dependencies(&crate::root()).expect("the manifests can be read");
        assert!(found.is_empty(), "{found:?}");
        // The check sees what it must: the planner does depend on the world and the cells.
        let deps = crate_dependencies(&crate::root()).expect("manifests");
        assert!(deps["cgtc-planner"].contains("cgtc-world"));
        assert!(deps["cgtc-planner"].contains("cgtc-cells"));
        assert!(deps["cgtc-colregs"].contains("cgtc-world"));
    }

    #[test]
    fn a_transitive_forbidden_dependency_is_found_with_its_path() {
        // cgtc-colregs → cgtc-world → cgtc-cells: the judge would compile a cell library.
        let deps: BTreeMap<String, BTreeSet<String>> = [
            ("cgtc-colregs", &["cgtc-world", "cgtc-mmg"][..]),
            ("cgtc-world", &["cgtc-cells"]),
            ("cgtc-cells", &["cgtc-mmg"]),
        ]
        .iter()
        .map(|(k, v)| (k.to_string(), v.iter().map(|s| s.to_string()).collect()))
        .collect();
        let found = forbidden_in(&deps);
        let path = |p: &[&str]| p.iter().map(|s| s.to_string()).collect::<Vec<_>>();
        assert!(found.contains(&(
            "cgtc-colregs".into(),
            "cgtc-cells".into(),
            path(&["cgtc-colregs", "cgtc-world", "cgtc-cells"])
        )));
        assert!(found.contains(&(
            "cgtc-world".into(),
            "cgtc-cells".into(),
            path(&["cgtc-world", "cgtc-cells"])
        )));
        assert_eq!(found.len(), 2, "{found:?}");
    }

    /// The workspace itself: no crate's modules import each other in a circle.
    #[test]
    fn no_module_of_the_workspace_imports_in_a_circle() {
        let found = cycles(&crate::root()).expect("the workspace's sources can be read");
        let text: Vec<String> = found
            .iter()
            .map(|c| {
                format!(
                    "{}: {} ({})",
                    c.krate,
                    c.modules.join(" → "),
                    c.witnesses.join("; ")
                )
            })
            .collect();
        assert!(found.is_empty(), "module cycles:\n{}", text.join("\n"));
    }
}
