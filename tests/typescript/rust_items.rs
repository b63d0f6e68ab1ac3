//! Reads the serde types out of the crate's source text: structs, enums and type aliases with
//! their doc comments and `#[serde(...)]` attributes. A deliberately small reader: it knows the
//! shapes this crate writes (one item or field per line, attributes on their own lines) and
//! fails loudly on anything else it is asked to translate.

use std::path::Path;

/// A struct, enum or alias as written in `file`.
#[derive(Debug)]
pub struct Item {
    pub name: String,
    /// `lab::maze` for `src/lab/maze/mod.rs`, `lab::maze::x` for `src/lab/maze/x.rs`.
    pub module: String,
    pub file: String,
    pub docs: Vec<String>,
    /// The insides of the item's `#[serde(...)]` attributes, e.g. `default, deny_unknown_fields`.
    pub serde: Vec<String>,
    pub body: Body,
    /// The file's `use` statements, each joined on one line, for resolving names.
    pub uses: Vec<String>,
}

/// What an item holds.
#[derive(Debug)]
pub enum Body {
    Struct(Vec<Member>),
    Tuple(Vec<String>),
    Unit,
    Enum(Vec<Member>),
    Alias(String),
}

/// A field (`ty` set) or an enum variant (`body` set).
#[derive(Debug)]
pub struct Member {
    pub name: String,
    pub docs: Vec<String>,
    pub serde: Vec<String>,
    pub ty: String,
    pub body: Option<Body>,
}

/// `line` without its `//` comment.
fn code(line: &str) -> &str {
    line.find("//").map_or(line, |i| &line[..i])
}

fn depth_change(line: &str) -> i32 {
    code(line)
        .chars()
        .map(|c| match c {
            '{' | '(' => 1,
            '}' | ')' => -1,
            _ => 0,
        })
        .sum()
}

/// The doc text of a `///` line, or `None`.
fn doc(line: &str) -> Option<String> {
    line.trim().strip_prefix("///").map(|d| d.strip_prefix(' ').unwrap_or(d).to_string())
}

/// The inside of a `#[serde(...)]` line, or `None`.
fn serde_attr(line: &str) -> Option<String> {
    line.trim().strip_prefix("#[serde(").and_then(|s| s.strip_suffix(")]")).map(str::to_string)
}

/// Every item of every `.rs` file under `src`.
pub fn read_crate(src: &Path) -> Vec<Item> {
    let mut files = Vec::new();
    collect_files(src, &mut files);
    files.sort();
    let mut items = Vec::new();
    for file in files {
        let text = std::fs::read_to_string(&file).expect("read a source file");
        let rel = file.strip_prefix(src).expect("under src").to_string_lossy().replace('\\', "/");
        let module = rel.trim_end_matches(".rs").trim_end_matches("/mod").replace('/', "::");
        read_file(&text, &module, &format!("src/{rel}"), &mut items);
    }
    items
}

fn collect_files(dir: &Path, out: &mut Vec<std::path::PathBuf>) {
    for entry in std::fs::read_dir(dir).expect("read a source folder") {
        let path = entry.expect("a folder entry").path();
        if path.is_dir() {
            collect_files(&path, out);
        } else if path.extension().is_some_and(|e| e == "rs") {
            out.push(path);
        }
    }
}

fn uses(lines: &[&str]) -> Vec<String> {
    let mut out = Vec::new();
    let mut current: Option<String> = None;
    for line in lines {
        let t = line.trim();
        if current.is_none() && (t.starts_with("use ") || t.starts_with("pub use ")) {
            current = Some(String::new());
        }
        if let Some(c) = current.as_mut() {
            c.push_str(t);
            c.push(' ');
            if t.ends_with(';') {
                out.push(current.take().unwrap_or_default());
            }
        }
    }
    out
}

/// `pub struct Name<'a> {` → `("struct", "Name", rest)`.
fn item_head(line: &str) -> Option<(&'static str, String, String)> {
    let t = line.trim_start();
    let t = t.strip_prefix("pub(crate) ").or_else(|| t.strip_prefix("pub "))?;
    for kind in ["struct", "enum", "type"] {
        if let Some(rest) = t.strip_prefix(kind).and_then(|r| r.strip_prefix(' ')) {
            let end = rest.find(|c: char| !(c.is_alphanumeric() || c == '_')).unwrap_or(rest.len());
            return Some((kind, rest[..end].to_string(), rest[end..].to_string()));
        }
    }
    None
}

fn read_file(text: &str, module: &str, file: &str, items: &mut Vec<Item>) {
    let lines: Vec<&str> = text.lines().collect();
    let file_uses = uses(&lines);
    let (mut docs, mut serde) = (Vec::new(), Vec::new());
    let mut i = 0;
    while i < lines.len() {
        let line = lines[i];
        let t = line.trim();
        if let Some(d) = doc(line) {
            docs.push(d);
        } else if let Some(s) = serde_attr(line) {
            serde.push(s);
        } else if t.starts_with("#[") {
            // An attribute rustfmt split over lines (a long `derive`): skip to its end.
            while !code(lines[i]).trim_end().ends_with(']') && i + 1 < lines.len() {
                i += 1;
            }
        } else if let Some((kind, name, rest)) = item_head(line) {
            let mut end = i;
            let mut depth = depth_change(line);
            while depth > 0 && end + 1 < lines.len() {
                end += 1;
                depth += depth_change(lines[end]);
            }
            let body = match kind {
                "type" => Body::Alias(
                    rest.split_once('=').map_or("", |(_, t)| t).trim().trim_end_matches(';').into(),
                ),
                "struct" if code(&rest).trim_end().ends_with(';') && !rest.contains('(') => {
                    Body::Unit
                }
                "struct" if !rest.contains('{') => {
                    Body::Tuple(tuple_types(&lines[i..=end].join(" ")))
                }
                "struct" => Body::Struct(members(&lines[i + 1..end])),
                _ => Body::Enum(members(&lines[i + 1..end])),
            };
            items.push(Item {
                name,
                module: module.to_string(),
                file: file.to_string(),
                docs: std::mem::take(&mut docs),
                serde: std::mem::take(&mut serde),
                body,
                uses: file_uses.clone(),
            });
            i = end;
        } else {
            docs.clear();
            serde.clear();
        }
        i += 1;
    }
}

/// Splits `text` at commas outside brackets.
pub fn split_top(text: &str) -> Vec<String> {
    let (mut out, mut current, mut depth) = (Vec::new(), String::new(), 0);
    for c in text.chars() {
        match c {
            '<' | '(' | '[' | '{' => depth += 1,
            '>' | ')' | ']' | '}' => depth -= 1,
            _ => {}
        }
        if c == ',' && depth == 0 {
            out.push(std::mem::take(&mut current));
        } else {
            current.push(c);
        }
    }
    out.push(current);
    out.into_iter().map(|s| s.trim().to_string()).filter(|s| !s.is_empty()).collect()
}

/// The types inside the first `( ... )` of `text`, without `pub`.
fn tuple_types(text: &str) -> Vec<String> {
    let code: String = text.lines().map(code).collect::<Vec<_>>().join(" ");
    let open = code.find('(').unwrap_or(0);
    let close = code.rfind(')').unwrap_or(code.len());
    split_top(&code[open + 1..close])
        .into_iter()
        .map(|t| t.trim_start_matches("pub(crate) ").trim_start_matches("pub ").to_string())
        .collect()
}

/// The fields or variants of a body, given its lines between the braces.
fn members(lines: &[&str]) -> Vec<Member> {
    let mut out = Vec::new();
    let (mut docs, mut serde) = (Vec::new(), Vec::new());
    let mut i = 0;
    while i < lines.len() {
        let line = lines[i];
        let t = code(line).trim();
        if let Some(d) = doc(line) {
            docs.push(d);
        } else if let Some(s) = serde_attr(line) {
            serde.push(s);
        } else if t.is_empty() || t.starts_with("#[") {
        } else {
            let mut end = i;
            let mut depth = depth_change(line);
            while (depth > 0 || !code(lines[end]).trim_end().ends_with(','))
                && end + 1 < lines.len()
            {
                end += 1;
                depth += depth_change(lines[end]);
            }
            let text: String =
                lines[i..=end].iter().map(|l| code(l).trim()).collect::<Vec<_>>().join(" ");
            let text = text.trim_end_matches(',').trim();
            let name_end = text
                .find(|c: char| !(c.is_alphanumeric() || c == '_' || c == ' '))
                .unwrap_or(text.len());
            let (mut name, mut ty, mut body) =
                (text[..name_end].trim().to_string(), String::new(), None);
            if let Some(field) =
                name.strip_prefix("pub(crate) ").or_else(|| name.strip_prefix("pub "))
            {
                name = field.trim().to_string();
            }
            match text[name_end..].chars().next() {
                Some(':') => ty = text[name_end + 1..].trim().to_string(),
                Some('(') => body = Some(Body::Tuple(tuple_types(text))),
                Some('{') => body = Some(Body::Struct(members(&lines[i + 1..end]))),
                _ => body = Some(Body::Unit),
            }
            out.push(Member {
                name,
                docs: std::mem::take(&mut docs),
                serde: std::mem::take(&mut serde),
                ty,
                body,
            });
            i = end;
        }
        i += 1;
    }
    out
}
