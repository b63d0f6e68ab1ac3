//! The crate's layers run one way: a module may use its own layer and the ones below, never one
//! above, and no files use each other in a cycle (within a layer too). This reads every
//! `src/**/*.rs`, finds each `crate::`, `super::` and `self::` path (in `use` lines and inline,
//! comments and string literals left out) and fails naming the file, the line and the layers for
//! every path that reaches up, and the files and lines of every cycle of files.

use std::collections::{BTreeMap, BTreeSet, VecDeque};
use std::fs;
use std::path::{Path, PathBuf};

/// The layers, bottom first. `lib.rs` (the crate root, which declares and re-exports them all)
/// stands above every layer.
const LAYERS: &[(&str, usize)] = &[
    ("error", 0),
    ("memory", 0),
    ("rng", 0),
    ("space", 0),
    ("grid", 0),
    ("size", 0),
    ("snapshot", 0),
    ("stats", 0),
    ("nn", 1),
    ("physics", 1),
    ("sensors", 1),
    ("env", 2),
    ("agent", 3),
    ("planner", 3),
    ("lab", 4),
    ("codesign", 4),
    ("export", 4),
    ("wasm", 5),
];

/// Items the crate root re-exports from the bottom layer, which any module may name as
/// `crate::Error` / `crate::Result`.
const ROOT_ITEMS_FROM_BOTTOM: &[&str] = &["Error", "Result"];

fn layer_of(module: &str) -> Option<usize> {
    LAYERS.iter().find(|(name, _)| *name == module).map(|&(_, layer)| layer)
}

/// The module path of a source file relative to `src/`: `env/maze/mod.rs` → `[env, maze]`,
/// `env/maze/reach.rs` → `[env, maze, reach]`, `lib.rs` → `[]`.
fn module_path(relative: &str) -> Vec<String> {
    let mut parts: Vec<String> =
        relative.trim_end_matches(".rs").split('/').map(String::from).collect();
    if matches!(parts.last().map(String::as_str), Some("mod" | "lib")) {
        parts.pop();
    }
    parts
}

/// `source` with comments and the insides of string and char literals blanked out (newlines
/// kept, so line numbers still match).
fn code_only(source: &str) -> String {
    let chars: Vec<char> = source.chars().collect();
    let mut out = String::with_capacity(source.len());
    let mut i = 0;
    let blank = |c: char| if c == '\n' { '\n' } else { ' ' };
    while i < chars.len() {
        let c = chars[i];
        let next = chars.get(i + 1).copied();
        if c == '/' && next == Some('/') {
            while i < chars.len() && chars[i] != '\n' {
                out.push(' ');
                i += 1;
            }
        } else if c == '/' && next == Some('*') {
            let mut depth = 0;
            while i < chars.len() {
                if chars[i] == '/' && chars.get(i + 1) == Some(&'*') {
                    depth += 1;
                    out.push_str("  ");
                    i += 2;
                } else if chars[i] == '*' && chars.get(i + 1) == Some(&'/') {
                    depth -= 1;
                    out.push_str("  ");
                    i += 2;
                    if depth == 0 {
                        break;
                    }
                } else {
                    out.push(blank(chars[i]));
                    i += 1;
                }
            }
        } else if c == 'r'
            && matches!(next, Some('"' | '#'))
            && !is_ident(chars.get(i.wrapping_sub(1)))
        {
            // A raw string r"..." or r#"..."#: ends at the quote followed by as many hashes.
            let mut j = i + 1;
            let mut hashes = 0;
            while chars.get(j) == Some(&'#') {
                hashes += 1;
                j += 1;
            }
            if chars.get(j) != Some(&'"') {
                out.push(c);
                i += 1;
                continue;
            }
            out.extend(std::iter::repeat_n(' ', j + 1 - i));
            i = j + 1;
            while i < chars.len() {
                if chars[i] == '"' && (0..hashes).all(|k| chars.get(i + 1 + k) == Some(&'#')) {
                    out.extend(std::iter::repeat_n(' ', 1 + hashes));
                    i += 1 + hashes;
                    break;
                }
                out.push(blank(chars[i]));
                i += 1;
            }
        } else if c == '"' {
            out.push(' ');
            i += 1;
            while i < chars.len() && chars[i] != '"' {
                if chars[i] == '\\' {
                    out.push(' ');
                    i += 1;
                }
                if i < chars.len() {
                    out.push(blank(chars[i]));
                    i += 1;
                }
            }
            out.push(' ');
            i += 1;
        } else if c == '\'' && is_char_literal(&chars, i) {
            // '"' or '\'' would otherwise open or close a string.
            let end =
                chars[i + 1..].iter().position(|&c| c == '\'').map_or(chars.len(), |p| i + 1 + p);
            let end =
                if chars[i + 1] == '\\' && chars.get(i + 2) == Some(&'\'') { i + 3 } else { end };
            out.extend(std::iter::repeat_n(' ', end + 1 - i));
            i = end + 1;
        } else {
            out.push(c);
            i += 1;
        }
    }
    out
}

fn is_ident(c: Option<&char>) -> bool {
    c.is_some_and(|c| c.is_alphanumeric() || *c == '_')
}

/// Whether the `'` at `i` opens a char literal (`'a'`, `'\n'`, `'"'`) rather than a lifetime.
fn is_char_literal(chars: &[char], i: usize) -> bool {
    matches!((chars.get(i + 1), chars.get(i + 2)), (Some('\\'), _) | (Some(_), Some('\'')))
}

/// The inline `mod name { ... }` blocks of `code`: each one's name and the span of its braces.
fn inline_modules(code: &str) -> Vec<(String, usize, usize)> {
    let bytes = code.as_bytes();
    let mut found = Vec::new();
    let mut i = 0;
    while let Some(at) = code[i..].find("mod ").map(|p| p + i) {
        i = at + "mod ".len();
        if at > 0 && is_ident(Some(&(bytes[at - 1] as char))) {
            continue;
        }
        let rest = code[i..].trim_start();
        let name = ident(rest);
        let after = rest[name.len()..].trim_start();
        if name.is_empty() || !after.starts_with('{') {
            continue; // `mod name;`: a file of its own
        }
        let open = code.len() - after.len();
        let mut depth = 0;
        let close = code[open..]
            .char_indices()
            .find(|&(_, c)| {
                depth += match c {
                    '{' => 1,
                    '}' => -1,
                    _ => 0,
                };
                depth == 0
            })
            .map_or(code.len(), |(k, _)| open + k);
        found.push((name, open, close));
    }
    found
}

/// The leading identifier of `s`.
fn ident(s: &str) -> String {
    s.chars().take_while(|&c| c.is_alphanumeric() || c == '_').collect()
}

/// How a path found in the code starts.
#[derive(Clone, Copy, PartialEq, Debug)]
enum Anchor {
    /// `crate::`, `super::` or `self::`: resolved from the crate root or the module it is in.
    Absolute,
    /// A bare `name::`: a child module of the one it is in when one has that name (otherwise
    /// an extern crate, a type or an enum, which no file is).
    Relative,
}

/// Every path in `code` (comments and strings blanked) with its position and the module path
/// it names from the crate root, resolved from the file's module path `here` and the inline
/// modules around it: `crate::a::{b::C, d}` yields `[a, b, C]` and `[a, d]`.
fn reached_paths(code: &str, here: &[String]) -> Vec<(usize, Anchor, Vec<String>)> {
    let inline = inline_modules(code);
    let module_at = |pos: usize| {
        let mut path = here.to_vec();
        let around = inline.iter().filter(|&&(_, open, close)| open < pos && pos < close);
        path.extend(around.map(|(name, ..)| name.clone()));
        path
    };
    let bytes = code.as_bytes();
    let mut found = Vec::new();
    let mut i = 0;
    while i < bytes.len() {
        let at_word = i == 0 || !is_ident(Some(&(bytes[i - 1] as char))) && bytes[i - 1] != b':';
        let word = if at_word { ident(&code[i..]) } else { String::new() };
        if word.is_empty() || !code[i + word.len()..].starts_with("::") {
            i += word.len().max(1);
            continue;
        }
        let (anchor, mut base, mut j) = match word.as_str() {
            "crate" => (Anchor::Absolute, Vec::new(), i + "crate::".len()),
            "super" => (Anchor::Absolute, module_at(i), i),
            "self" => (Anchor::Absolute, module_at(i), i + "self::".len()),
            _ => (Anchor::Relative, module_at(i), i),
        };
        while code[j..].starts_with("super::") {
            base.pop();
            j += "super::".len();
        }
        for tail in member_paths(&code[j..]) {
            found.push((i, anchor, base.iter().cloned().chain(tail).collect()));
        }
        i = j.max(i + word.len());
    }
    found
}

/// The segments of the path at the start of `rest`, one list per member of its `{...}` groups
/// (`self` in a group names the path before it; a glob or generic arguments end a path).
fn member_paths(rest: &str) -> Vec<Vec<String>> {
    let rest = rest.trim_start();
    if let Some(inner) = rest.strip_prefix('{') {
        let mut members = Vec::new();
        let (mut depth, mut start) = (0, 0);
        for (k, c) in inner.char_indices() {
            match c {
                '{' => depth += 1,
                '}' if depth == 0 => {
                    members.push(&inner[start..k]);
                    break;
                }
                '}' => depth -= 1,
                ',' if depth == 0 => {
                    members.push(&inner[start..k]);
                    start = k + 1;
                }
                _ => {}
            }
        }
        let members = members.into_iter().filter(|m| !m.trim().is_empty());
        return members.flat_map(member_paths).collect();
    }
    let name = ident(rest);
    if name.is_empty() || name == "self" {
        return vec![Vec::new()];
    }
    match rest[name.len()..].strip_prefix("::") {
        Some(tail) => member_paths(tail)
            .into_iter()
            .map(|path| std::iter::once(name.clone()).chain(path).collect())
            .collect(),
        None => vec![vec![name]],
    }
}

/// Every upward path in one file, as `"src/env/x.rs:12 imports crate::lab (layer 4) from layer 2"`.
fn violations(relative: &str, source: &str) -> Vec<String> {
    let here = module_path(relative);
    let Some(own) = here.first() else {
        return Vec::new(); // lib.rs
    };
    let own_layer = layer_of(own)
        .unwrap_or_else(|| panic!("src/{relative}: module `{own}` has no layer in LAYERS"));
    let code = code_only(source);
    let line_of = |pos: usize| code[..pos].matches('\n').count() + 1;
    let mut out = Vec::new();
    let absolute =
        reached_paths(&code, &here).into_iter().filter(|(_, a, _)| *a == Anchor::Absolute);
    for (pos, _, path) in absolute {
        let line = line_of(pos);
        let top = path.first().cloned().unwrap_or_default();
        match layer_of(&top) {
            Some(layer) if layer > own_layer => out.push(format!(
                "src/{relative}:{line} imports crate::{top} (layer {layer}) from layer {own_layer}"
            )),
            Some(_) => {}
            None if ROOT_ITEMS_FROM_BOTTOM.contains(&top.as_str()) || top.is_empty() => {}
            None => out.push(format!(
                "src/{relative}:{line} uses the crate-root re-export crate::{top}: import it from its module"
            )),
        }
    }
    out
}

/// The items `code` (of the module `here`) re-exports with `pub use` (any `pub(...)` too): the
/// path they are named by (the module and the item's name) → the path they come from.
fn reexports(code: &str, here: &[String]) -> Vec<(Vec<String>, Vec<String>)> {
    let paths = reached_paths(code, here);
    let mut found = Vec::new();
    let mut i = 0;
    while let Some(at) = code[i..].find("pub").map(|p| p + i) {
        i = at + "pub".len();
        let mut rest = &code[i..];
        if rest.starts_with('(') {
            rest = &rest[rest.find(')').map_or(0, |p| p + 1)..];
        }
        let Some(after) = rest.trim_start().strip_prefix("use ") else { continue };
        let start = code.len() - after.len();
        let end = code[start..].find(';').map_or(code.len(), |p| start + p);
        let within = paths.iter().filter(|(pos, ..)| (start..end).contains(pos));
        for (_, _, path) in within {
            if let Some(name) = path.last() {
                found.push((here.iter().chain([name]).cloned().collect(), path.clone()));
            }
        }
    }
    found
}

/// The file `path` names (`files`: module path → file), following re-exports, or `None` for
/// the crate root (whose re-exports stand above the layers).
fn resolve<'a>(
    path: &[String],
    files: &'a BTreeMap<Vec<String>, String>,
    reexported: &BTreeMap<Vec<String>, Vec<String>>,
) -> Option<&'a String> {
    let mut path = path.to_vec();
    loop {
        let k = (1..=path.len()).rev().find(|&k| files.contains_key(&path[..k]))?;
        let alias: Vec<String> = path.iter().take(k + 1).cloned().collect();
        match reexported.get(&alias) {
            Some(from) if alias.len() > k && !from.starts_with(&alias) => {
                path = from.iter().chain(&path[k + 1..]).cloned().collect();
            }
            _ => return Some(&files[&path[..k]]),
        }
    }
}

/// The other files one file uses, each with the line of its first use: every `crate::`,
/// `super::` or `self::` path that names an item of another file, through re-exports. A file
/// and its own submodules' files are one module split up (the parent declares them, they see
/// its items), so uses between a file and its ancestors do not count.
fn file_uses(
    relative: &str,
    source: &str,
    files: &BTreeMap<Vec<String>, String>,
    reexported: &BTreeMap<Vec<String>, Vec<String>>,
) -> BTreeMap<String, usize> {
    let here = module_path(relative);
    let code = code_only(source);
    let mut uses = BTreeMap::new();
    if here.is_empty() {
        return uses; // lib.rs
    }
    for (pos, anchor, path) in reached_paths(&code, &here) {
        let Some(target) = resolve(&path, files, reexported).filter(|_| anchor == Anchor::Absolute)
        else {
            continue;
        };
        let there = module_path(target);
        if !there.starts_with(&here) && !here.starts_with(&there) {
            let line = code[..pos].matches('\n').count() + 1;
            uses.entry(target.clone()).or_insert(line);
        }
    }
    uses
}

/// Every cycle of files using each other in `uses` (file → the files it uses, with a line),
/// as `"src/a.rs:3 uses src/b.rs, src/b.rs:9 uses src/a.rs"`: the shortest cycle through each
/// file that is on one, each set of files once.
fn cycles(uses: &BTreeMap<String, BTreeMap<String, usize>>) -> Vec<String> {
    let mut seen = BTreeSet::new();
    let mut out = Vec::new();
    for start in uses.keys() {
        // Breadth first from `start`'s uses back to `start`: the shortest way round.
        let mut came_from: BTreeMap<&String, &String> = BTreeMap::new();
        let mut queue: VecDeque<&String> = VecDeque::from([start]);
        let mut closing = None;
        while let Some(file) = queue.pop_front() {
            for next in uses.get(file).into_iter().flat_map(BTreeMap::keys) {
                if next == start {
                    closing = Some(file);
                    break;
                }
                if !came_from.contains_key(next) {
                    came_from.insert(next, file);
                    queue.push_back(next);
                }
            }
            if closing.is_some() {
                break;
            }
        }
        let Some(mut file) = closing else { continue };
        let mut ring = vec![file];
        while file != start {
            file = came_from[file];
            ring.push(file);
        }
        ring.reverse();
        if seen.insert(ring.iter().copied().collect::<BTreeSet<_>>()) {
            let step = |(k, from): (usize, &&String)| {
                let to = ring[(k + 1) % ring.len()];
                format!("src/{from}:{} uses src/{to}", uses[*from][to])
            };
            out.push(ring.iter().enumerate().map(step).collect::<Vec<_>>().join(", "));
        }
    }
    out
}

/// Each file of `sources` (path relative to `src/`, text) → the files it uses.
fn use_graph(sources: &[(String, String)]) -> BTreeMap<String, BTreeMap<String, usize>> {
    let files: BTreeMap<Vec<String>, String> =
        sources.iter().map(|(relative, _)| (module_path(relative), relative.clone())).collect();
    let reexported: BTreeMap<Vec<String>, Vec<String>> = sources
        .iter()
        .flat_map(|(relative, source)| reexports(&code_only(source), &module_path(relative)))
        .collect();
    let uses = |(relative, source): &(String, String)| {
        (relative.clone(), file_uses(relative, source, &files, &reexported))
    };
    sources.iter().map(uses).collect()
}

fn rust_files(dir: &Path, out: &mut Vec<PathBuf>) {
    for entry in fs::read_dir(dir).expect("src/ is readable") {
        let path = entry.expect("directory entry").path();
        if path.is_dir() {
            rust_files(&path, out);
        } else if path.extension().is_some_and(|e| e == "rs") {
            out.push(path);
        }
    }
}

/// Every `src/**/*.rs` as (path relative to `src/`, text), sorted.
fn sources() -> Vec<(String, String)> {
    let src = Path::new(env!("CARGO_MANIFEST_DIR")).join("src");
    let mut files = Vec::new();
    rust_files(&src, &mut files);
    files.sort();
    assert!(files.len() > 20, "found only {} source files under {}", files.len(), src.display());
    let read = |path: &PathBuf| {
        let relative =
            path.strip_prefix(&src).expect("under src").to_string_lossy().replace('\\', "/");
        (relative, fs::read_to_string(path).expect("source is UTF-8"))
    };
    files.iter().map(read).collect()
}

#[test]
fn no_module_imports_a_higher_layer() {
    let all: Vec<String> =
        sources().iter().flat_map(|(relative, source)| violations(relative, source)).collect();
    assert!(all.is_empty(), "upward imports:\n{}", all.join("\n"));
}

#[test]
fn no_files_use_each_other_in_a_cycle() {
    let found = cycles(&use_graph(&sources()));
    assert!(found.is_empty(), "files that use each other in a cycle:\n{}", found.join("\n"));
}

#[test]
fn the_checker_reports_an_upward_use_and_an_upward_inline_path() {
    let source = "use crate::error::Result;\n\nuse crate::lab::maze::MazeLab;\nfn f() { crate::wasm::version(); }\n";
    assert_eq!(
        violations("env/x.rs", source),
        [
            "src/env/x.rs:3 imports crate::lab (layer 4) from layer 2",
            "src/env/x.rs:4 imports crate::wasm (layer 5) from layer 2",
        ]
    );
}

#[test]
fn the_checker_follows_groups_and_super() {
    let source = "use crate::{error::Error, planner::maze};\nuse super::super::super::agent::Agent;\nuse super::Maze;\n";
    assert_eq!(
        violations("env/maze/reach.rs", source),
        [
            "src/env/maze/reach.rs:1 imports crate::planner (layer 3) from layer 2",
            "src/env/maze/reach.rs:2 imports crate::agent (layer 3) from layer 2",
        ]
    );
}

#[test]
fn comments_strings_and_lower_layers_do_not_count() {
    let source = "//! See [`crate::lab`].\n/// Uses crate::wasm.\n/* crate::lab */\nconst S: &str = \"crate::lab\";\nconst R: &str = r#\"crate::lab\"#;\nconst Q: char = '\"';\nuse crate::physics::World; // crate::lab\nfn g<'a>(x: &'a str) -> crate::Result<&'a str> { Ok(x) }\n";
    assert_eq!(violations("env/x.rs", source), Vec::<String>::new());
}

#[test]
fn the_checker_names_a_cycle_of_files_with_the_lines() {
    let files = [
        (
            "memory.rs",
            "use crate::error::Error;\n#[cfg(test)]\nmod tests {\n    use super::*;\n}\n",
        ),
        ("error.rs", "use crate::grid::Cell;\n\nfn f() { crate::memory::human(1); }\n"),
        ("grid.rs", "use crate::rng::Rng;\n"),
        ("nn/mod.rs", "pub mod mlp;\npub use mlp::{Activation, Mlp};\nuse crate::error::Error;\n"),
        ("nn/mlp.rs", "use crate::nn::{elementwise::{self, bias}, gemm};\n"),
        ("nn/elementwise.rs", "use super::Activation;\nfn f() { std::mem::swap(); }\n"),
        ("nn/gemm.rs", "use crate::Error;\n"),
        ("nn/nets.rs", "use super::Mlp;\n"),
    ];
    let sources: Vec<_> = files.iter().map(|(p, s)| (p.to_string(), s.to_string())).collect();
    assert_eq!(
        cycles(&use_graph(&sources)),
        [
            "src/error.rs:3 uses src/memory.rs, src/memory.rs:1 uses src/error.rs",
            "src/nn/elementwise.rs:1 uses src/nn/mlp.rs, src/nn/mlp.rs:1 uses src/nn/elementwise.rs",
        ]
    );
    // A re-export names the file it comes from; a file's uses of its parent (and the other
    // way) do not count; `super::*` in a test module names its own file.
    let graph = use_graph(&sources);
    let uses = |file: &str| graph[file].keys().cloned().collect::<Vec<_>>();
    assert_eq!(uses("nn/nets.rs"), ["nn/mlp.rs"]);
    assert_eq!(uses("nn/mod.rs"), ["error.rs"]);
    assert_eq!(uses("memory.rs"), ["error.rs"]);
}
