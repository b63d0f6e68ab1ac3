//! Turns the serde items `rust_items` read into TypeScript declarations: structs into interfaces
//! (a field with a serde default is optional, and documented with that default), enums into
//! unions in serde's own representation (external, `tag`, `tag` + `content`), aliases into type
//! aliases. Only the types asked for, and what they reach, are written.

use std::collections::{BTreeMap, BTreeSet, VecDeque};

use serde_json::Value;

use crate::rust_items::{Body, Item, Member, split_top};

/// Longest default shown inline; longer ones point at the lab's `defaultConfig()` / `config()`.
const MAX_DEFAULT_CHARS: usize = 160;

/// A serde attribute's value: `Some(None)` for a bare key, `Some(Some(v))` for `key = "v"`.
fn attr(list: &[String], key: &str) -> Option<Option<String>> {
    list.iter().flat_map(|a| split_top(a)).find_map(|part| {
        let (k, v) = part.split_once('=').map_or((part.as_str(), None), |(k, v)| (k, Some(v)));
        (k.trim() == key).then(|| v.map(|v| v.trim().trim_matches('"').to_string()))
    })
}

fn pascal(snake: &str) -> String {
    snake
        .split('_')
        .map(|w| {
            let mut c = w.chars();
            c.next().map_or(String::new(), |f| f.to_uppercase().chain(c).collect())
        })
        .collect()
}

/// `name` under serde's `rename_all` rule (`PascalCase` variants or `snake_case` fields).
fn rename(name: &str, rule: Option<&str>) -> String {
    let words = || {
        let mut out = String::new();
        for (i, c) in name.chars().enumerate() {
            if c.is_uppercase() && i > 0 && !name.contains('_') {
                out.push('_');
            }
            out.extend(c.to_lowercase());
        }
        out
    };
    match rule {
        Some("lowercase") => name.to_lowercase(),
        Some("snake_case") => words(),
        Some("kebab-case") => words().replace('_', "-"),
        None => name.to_string(),
        Some(other) => panic!("rename_all = {other:?} is not supported by tests/typescript"),
    }
}

/// A JSDoc block at `indent` from doc lines and an optional default.
fn jsdoc(docs: &[String], default: Option<&Value>, indent: &str) -> String {
    let mut lines: Vec<String> = docs.iter().map(|d| d.replace("*/", "*\u{2215}")).collect();
    while lines.last().is_some_and(|l| l.is_empty()) {
        lines.pop();
    }
    if let Some(value) = default {
        let shown = value.to_string();
        lines.push(if shown.len() <= MAX_DEFAULT_CHARS {
            format!("@default {shown}")
        } else {
            "@default (long: see the lab's `defaultConfig()` or `config()`)".into()
        });
    }
    if lines.is_empty() {
        return String::new();
    }
    let body: String = lines
        .iter()
        .map(|l| if l.is_empty() { format!("{indent} *\n") } else { format!("{indent} * {l}\n") })
        .collect();
    format!("{indent}/**\n{body}{indent} */\n")
}

/// Items whose module moved after the package published their TypeScript name (module, Rust
/// name, published name): the name stays, so the package's users keep compiling.
const PUBLISHED_NAMES: &[(&str, &str, &str)] =
    &[("lab::snake_game::learners", "Evaluation", "SnakeLearnerEvaluation")];

/// The declarations of the asked-for types.
pub struct Emitter<'a> {
    items: &'a [Item],
    /// The TypeScript name of each item: its Rust name, prefixed with its module's where two
    /// items share a name.
    ts_names: Vec<String>,
    defaults: &'a BTreeMap<&'static str, Value>,
    queue: VecDeque<usize>,
    seen: BTreeSet<usize>,
}

impl<'a> Emitter<'a> {
    pub fn new(items: &'a [Item], defaults: &'a BTreeMap<&'static str, Value>) -> Self {
        let ts_names = items
            .iter()
            .map(|item| {
                let twins = items.iter().filter(|other| other.name == item.name).count();
                let published = PUBLISHED_NAMES
                    .iter()
                    .find(|(module, name, _)| *module == item.module && *name == item.name);
                if let Some((.., ts)) = published {
                    ts.to_string()
                } else if twins == 1 {
                    item.name.clone()
                } else {
                    let last = item.module.rsplit("::").next().unwrap_or_default();
                    format!("{}{}", pascal(last), item.name)
                }
            })
            .collect();
        Emitter { items, ts_names, defaults, queue: VecDeque::new(), seen: BTreeSet::new() }
    }

    /// Asks for the item called `ts_name` in TypeScript; false if there is none.
    pub fn want(&mut self, ts_name: &str) -> bool {
        let Some(index) = self.ts_names.iter().position(|n| n == ts_name) else { return false };
        if self.seen.insert(index) {
            self.queue.push_back(index);
        }
        true
    }

    /// Every asked-for declaration and what it reaches, sorted by name.
    pub fn emit(mut self) -> String {
        let mut out = BTreeMap::new();
        while let Some(index) = self.queue.pop_front() {
            let declaration = self.declare(&self.items[index]);
            out.insert(self.ts_names[index].clone(), declaration);
        }
        out.into_values().collect::<Vec<_>>().join("\n")
    }

    /// The item a type name written in `from` means: the only one, the one in the same file, or
    /// the one whose module the file's `use` names.
    fn resolve(&mut self, name: &str, from: &Item) -> String {
        let candidates: Vec<usize> =
            (0..self.items.len()).filter(|&i| self.items[i].name == name).collect();
        let parent = from.module.rsplit_once("::").map_or("", |(p, _)| p).to_string();
        let score = |i: usize| -> usize {
            let item = &self.items[i];
            if item.file == from.file {
                return usize::MAX;
            }
            let segments: Vec<&str> = item.module.split("::").collect();
            from.uses
                .iter()
                .filter(|u| u.split(|c: char| !c.is_alphanumeric() && c != '_').any(|w| w == name))
                .map(|u| u.replace("crate::", "").replace("super::", &format!("{parent}::")))
                .map(|u| {
                    (1..=segments.len())
                        .filter(|&k| u.contains(&format!("{}::", segments[..k].join("::"))))
                        .max()
                        .unwrap_or(0)
                })
                .max()
                .unwrap_or(0)
        };
        let best = candidates.iter().copied().max_by_key(|&i| score(i));
        let index = match best {
            Some(i) if candidates.iter().filter(|&&j| score(j) == score(i)).count() == 1 => i,
            _ => panic!(
                "{}: cannot tell which `{name}` is meant ({} candidates)",
                from.file,
                candidates.len()
            ),
        };
        if self.seen.insert(index) {
            self.queue.push_back(index);
        }
        self.ts_names[index].clone()
    }

    /// A Rust type as TypeScript.
    fn ts_type(&mut self, ty: &str, from: &Item) -> String {
        let mut ty = ty.trim();
        while let Some(rest) = ty.strip_prefix('&') {
            ty = rest.trim_start();
            if ty.starts_with('\'') {
                ty = ty.split_once(' ').map_or("", |(_, t)| t);
            }
            ty = ty.strip_prefix("mut ").unwrap_or(ty);
        }
        let array = |inner: String| {
            if inner.contains(' ') { format!("({inner})[]") } else { format!("{inner}[]") }
        };
        if let Some(inner) = ty.strip_prefix('(').and_then(|t| t.strip_suffix(')')) {
            let parts: Vec<String> =
                split_top(inner).iter().map(|p| self.ts_type(p, from)).collect();
            return format!("[{}]", parts.join(", "));
        }
        if let Some(inner) = ty.strip_prefix('[').and_then(|t| t.strip_suffix(']')) {
            let element =
                split_top(&inner.replace(';', ",")).into_iter().next().unwrap_or_default();
            return array(self.ts_type(&element, from));
        }
        let (path, args) = match ty.find('<') {
            Some(open) => (&ty[..open], split_top(&ty[open + 1..ty.len() - 1])),
            None => (ty, Vec::new()),
        };
        let args: Vec<String> = args.into_iter().filter(|a| !a.starts_with('\'')).collect();
        let last = path.rsplit("::").next().unwrap_or(path);
        match last {
            "u8" | "u16" | "u32" | "u64" | "usize" | "i8" | "i16" | "i32" | "i64" | "isize"
            | "f32" | "f64" => "number".into(),
            "bool" => "boolean".into(),
            "String" | "str" | "char" => "string".into(),
            "Option" => format!("{} | null", self.ts_type(&args[0], from)),
            "Vec" | "VecDeque" | "BTreeSet" => array(self.ts_type(&args[0], from)),
            "Box" | "Arc" | "Rc" | "Cow" => self.ts_type(&args[0], from),
            "BTreeMap" | "HashMap" => format!("Record<string, {}>", self.ts_type(&args[1], from)),
            "Value" => "unknown".into(),
            _ => self.resolve(last, from),
        }
    }

    fn declare(&mut self, item: &Item) -> String {
        let index = self.items.iter().position(|i| std::ptr::eq(i, item)).unwrap_or_default();
        let name = self.ts_names[index].clone();
        let container_default = attr(&item.serde, "default").is_some();
        let defaults = if container_default {
            Some(self.defaults.get(name.as_str()).unwrap_or_else(|| {
                panic!("{name} ({}) has serde defaults: add it to DEFAULTS", item.file)
            }))
        } else {
            None
        };
        if attr(&item.serde, "try_from").is_some() || attr(&item.serde, "into").is_some() {
            return format!("{}export type {name} = string;\n", jsdoc(&item.docs, None, ""));
        }
        let mut docs = item.docs.clone();
        let ty = match &item.body {
            Body::Alias(ty) => self.ts_type(ty, item),
            Body::Unit => "null".into(),
            Body::Tuple(types) => self.tuple(types, item),
            Body::Struct(fields) => {
                let (object, flattened) =
                    self.object(fields, item, "", container_default, defaults);
                let rest: String = flattened.iter().map(|t| format!(" & {t}")).collect();
                if rest.is_empty() {
                    return format!("{}export interface {name} {object}\n", jsdoc(&docs, None, ""));
                }
                format!("{object}{rest}")
            }
            Body::Enum(variants) => {
                let rule = attr(&item.serde, "rename_all").flatten();
                let tag = attr(&item.serde, "tag").flatten();
                let content = attr(&item.serde, "content").flatten();
                let untagged = attr(&item.serde, "untagged").is_some();
                let mut arms = Vec::new();
                for variant in variants {
                    let key = attr(&variant.serde, "rename")
                        .flatten()
                        .unwrap_or_else(|| rename(&variant.name, rule.as_deref()));
                    if !variant.docs.is_empty() {
                        docs.push(format!("- `{key}`: {}", variant.docs.join(" ")));
                    }
                    let inner = match variant.body.as_ref() {
                        Some(Body::Unit) | None => None,
                        Some(Body::Tuple(types)) => Some(self.tuple(types, item)),
                        Some(Body::Struct(fields)) => {
                            Some(self.object(fields, item, "  ", false, None).0)
                        }
                        Some(_) => panic!("{}: unexpected variant {}", item.file, variant.name),
                    };
                    arms.push(match (untagged, &tag, &content, inner) {
                        (true, _, _, inner) => inner.unwrap_or_else(|| "null".into()),
                        (_, None, _, None) => format!("\"{key}\""),
                        (_, None, _, Some(inner)) => format!("{{ {key}: {inner} }}"),
                        (_, Some(tag), _, None) => format!("{{ {tag}: \"{key}\" }}"),
                        (_, Some(tag), Some(content), Some(inner)) => {
                            format!("{{ {tag}: \"{key}\"; {content}: {inner} }}")
                        }
                        (_, Some(tag), None, Some(inner)) => {
                            format!("{{ {tag}: \"{key}\" }} & {inner}")
                        }
                    });
                }
                arms.iter().map(|a| format!("\n  | {a}")).collect()
            }
        };
        let ty = ty.strip_prefix('\n').map_or(format!(" {ty}"), |arms| format!("\n{arms}"));
        format!("{}export type {name} ={ty};\n", jsdoc(&docs, None, ""))
    }

    fn tuple(&mut self, types: &[String], item: &Item) -> String {
        let parts: Vec<String> = types.iter().map(|t| self.ts_type(t, item)).collect();
        if parts.len() == 1 { parts[0].clone() } else { format!("[{}]", parts.join(", ")) }
    }

    /// `{ field: T; ... }` at `indent`, and the types of its `flatten`ed fields.
    fn object(
        &mut self,
        fields: &[Member],
        item: &Item,
        indent: &str,
        all_optional: bool,
        defaults: Option<&Value>,
    ) -> (String, Vec<String>) {
        let rule = attr(&item.serde, "rename_all").flatten().filter(|_| indent.is_empty());
        let mut out = String::from("{\n");
        let mut flattened = Vec::new();
        for field in fields {
            if attr(&field.serde, "skip").is_some()
                || attr(&field.serde, "skip_serializing").is_some()
            {
                continue;
            }
            let ty = self.ts_type(&field.ty, item);
            if attr(&field.serde, "flatten").is_some() {
                flattened.push(ty);
                continue;
            }
            let key = attr(&field.serde, "rename")
                .flatten()
                .unwrap_or_else(|| rename(&field.name, rule.as_deref()));
            let optional = all_optional
                || attr(&field.serde, "default").is_some()
                || field.ty.trim().starts_with("Option<");
            let default = defaults.and_then(|d| d.get(&key));
            out.push_str(&jsdoc(&field.docs, default, &format!("{indent}  ")));
            let mark = if optional { "?" } else { "" };
            out.push_str(&format!("{indent}  {key}{mark}: {ty};\n"));
        }
        out.push_str(indent);
        out.push('}');
        (out, flattened)
    }
}
