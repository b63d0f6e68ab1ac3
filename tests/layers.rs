//! The crate's layers run one way: a module may use its own layer and the ones below, never one
//! above. This reads every `src/**/*.rs`, finds each `crate::` and `super::` path (in `use` lines
//! and inline, comments and string literals left out) and fails naming the file, the line and
//! the layers for every path that reaches up.

use std::fs;
use std::path::{Path, PathBuf};

/// The layers, bottom first. `lib.rs` (the crate root, which declares and re-exports them all)
/// stands above every layer.
const LAYERS: &[(&str, usize)] = &[
    ("error", 0),
    ("budget", 0),
    ("rng", 0),
    ("space", 0),
    ("grid", 0),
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

/// The top-level module (and the position of the path) of every `crate::` / `super::` path in
/// `code`, resolved from the file's module path. `crate::{a, b}` groups yield each member.
fn reached_modules(code: &str, here: &[String]) -> Vec<(usize, String)> {
    let bytes = code.as_bytes();
    let mut found = Vec::new();
    let mut i = 0;
    while i < bytes.len() {
        let at_word = i == 0 || !is_ident(Some(&(bytes[i - 1] as char))) && bytes[i - 1] != b':';
        let rest = &code[i..];
        let (mut base, mut j) = if at_word && rest.starts_with("crate::") {
            (Vec::new(), i + "crate::".len())
        } else if at_word && rest.starts_with("super::") {
            (here.to_vec(), i)
        } else {
            i += 1;
            continue;
        };
        while code[j..].starts_with("super::") {
            base.pop();
            j += "super::".len();
        }
        for first in group_heads(&code[j..]) {
            let top = base.first().cloned().unwrap_or(first);
            found.push((i, top));
        }
        i = j;
    }
    found
}

/// The first segment of the path at the start of `rest`, or of each member of a `{...}` group.
fn group_heads(rest: &str) -> Vec<String> {
    let ident =
        |s: &str| s.chars().take_while(|&c| c.is_alphanumeric() || c == '_').collect::<String>();
    let rest = rest.trim_start();
    if !rest.starts_with('{') {
        return vec![ident(rest)];
    }
    let mut depth = 0;
    let mut heads = Vec::new();
    let mut member_start = true;
    for (k, c) in rest.char_indices() {
        match c {
            '{' => {
                depth += 1;
                if depth == 1 {
                    member_start = true;
                    continue;
                }
            }
            '}' => {
                depth -= 1;
                if depth == 0 {
                    break;
                }
            }
            ',' if depth == 1 => {
                member_start = true;
                continue;
            }
            _ => {}
        }
        if depth == 1 && member_start && !c.is_whitespace() {
            heads.push(ident(&rest[k..]));
            member_start = false;
        }
    }
    heads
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
    for (pos, top) in reached_modules(&code, &here) {
        let line = line_of(pos);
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

#[test]
fn no_module_imports_a_higher_layer() {
    let src = Path::new(env!("CARGO_MANIFEST_DIR")).join("src");
    let mut files = Vec::new();
    rust_files(&src, &mut files);
    files.sort();
    assert!(files.len() > 20, "found only {} source files under {}", files.len(), src.display());
    let mut all = Vec::new();
    for path in &files {
        let relative =
            path.strip_prefix(&src).expect("under src").to_string_lossy().replace('\\', "/");
        let source = fs::read_to_string(path).expect("source is UTF-8");
        all.extend(violations(&relative, &source));
    }
    assert!(all.is_empty(), "upward imports:\n{}", all.join("\n"));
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
