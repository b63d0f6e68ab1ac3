//! Writes to stdout the TypeScript declarations of every serde type that crosses the wasm
//! boundary, which `scripts/build-pkg.sh` appends to the package's `snakelab.d.ts`:
//! `cargo run --features ts --example typescript`.
//!
//! specta's derive (`#[cfg_attr(feature = "ts", derive(specta::Type))]` on each type) gives the
//! type graph with the doc comments; specta-serde reshapes it as serde reads and writes JSON
//! (renames, tags, `flatten`, a `#[serde(default)]` field optional); this file adds what no
//! generator knows: each optional field's `@default`, the value an omitted field takes, found
//! by letting the boundary type itself deserialize a config that omits it. Then the unions of
//! the flat records' field names, of the env names and of the error kinds, from the crate's
//! consts.

use std::borrow::Cow;
use std::collections::hash_map::Entry;
use std::collections::{HashMap, HashSet, VecDeque};
use std::process::ExitCode;

use serde::Serialize;
use serde::de::DeserializeOwned;
use serde_json::{Map, Value};
use specta::datatype::{
    DataType, Fields, NamedReference, NamedReferenceType, Primitive, Reference,
};
use specta::{Format, FormatError, Type, Types};
use specta_typescript::{Exporter, Typescript};

use snakelab::env::registry::{self as envs, render};
use snakelab::{agent, codesign, env, error, export, lab};

/// Longest default shown inline; longer ones point at the lab's `defaultConfig()` / `config()`.
const MAX_DEFAULT_CHARS: usize = 160;

/// Deepest a probe goes into a boundary type (the configs nest five deep).
const MAX_DEPTH: usize = 12;

/// A type the facades hand to or take from JS, and how to read its omitted fields' values.
struct Root {
    register: fn(&mut Types) -> DataType,
    /// The type read from `json` and written back, `None` if it refuses it or is never read.
    probe: fn(&Value) -> Option<Value>,
}

/// A type JS passes in (and may get back): its omitted fields' values can be read.
fn input<T: Type + DeserializeOwned + Serialize>() -> Root {
    Root {
        register: T::definition,
        probe: |json| serde_json::to_value(serde_json::from_value::<T>(json.clone()).ok()?).ok(),
    }
}

/// A type only handed out.
fn output<T: Type>() -> Root {
    Root { register: T::definition, probe: |_| None }
}

/// Every type a facade names in `unchecked_*_type` or in a `typescript_custom_section`; tsc
/// fails on the package's `.d.ts` if one is missing here.
fn roots() -> Vec<Root> {
    use codesign::{job, run};
    use env::light_snake::{ArenaKind, RewardPreset};
    use envs::{
        ClassicEnvConfig, CrawlerEnvConfig, LightSnakeEnvConfig, MazeEnvConfig, SerpentEnvConfig,
        SnakeEnvConfig,
    };
    use lab::snake_game::{leaderboard as snake_leaderboard, learners as snake_learner};
    use lab::{deep, light_snake, maze, snake_game};
    vec![
        // Configs first: a type reached from several keeps the defaults of the first.
        input::<agent::sac::SacConfig>(),
        input::<maze::MazeLabConfig>(),
        input::<light_snake::LightSnakeLabConfig>(),
        input::<snake_game::SnakeGameLabConfig>(),
        input::<snake_leaderboard::LeaderboardConfig>(),
        input::<deep::DeepLabConfig>(),
        input::<codesign::CodesignConfig>(),
        input::<lab::experiment::ExperimentConfig>(),
        input::<export::c_mlp::CChoice>(),
        input::<MazeEnvConfig>(),
        input::<LightSnakeEnvConfig>(),
        input::<SnakeEnvConfig>(),
        input::<CrawlerEnvConfig>(),
        input::<SerpentEnvConfig>(),
        input::<ClassicEnvConfig>(),
        input::<job::JobSpec>(),
        input::<maze::MazeChoice>(),
        input::<ArenaKind>(),
        input::<RewardPreset>(),
        input::<snake_game::LearnerKind>(),
        input::<agent::Mode>(),
        input::<env::crawler::CrawlerReward>(),
        output::<maze::Advance>(),
        output::<maze::Shortest>(),
        output::<env::maze::MazeSpec>(),
        output::<env::maze::Deployment>(),
        output::<light_snake::Advance>(),
        output::<light_snake::TrialRecord>(),
        output::<env::light_snake::Payoff>(),
        output::<snake_game::RaceAdvance>(),
        output::<snake_learner::TrainAdvance>(),
        output::<snake_learner::Evaluation>(),
        output::<snake_leaderboard::Standing>(),
        output::<deep::DeepAdvance>(),
        output::<deep::DeepTask>(),
        output::<deep::Algo>(),
        output::<deep::LearnerStats>(),
        output::<deep::CrawlerTrace>(),
        output::<run::Progress>(),
        output::<run::DesignRecord>(),
        output::<run::Summary>(),
        output::<job::JobProgress>(),
        output::<lab::experiment::ExperimentSummary>(),
        output::<lab::experiment::PlannedRun>(),
    ]
}

/// The flat records' field names, as string unions named for `RecordLayout<F>` in the facades'
/// `layout()` declarations; the env names; the error kinds. Each with its doc.
fn string_unions() -> Vec<(&'static str, &'static str, &'static [&'static str])> {
    use lab::layouts;
    vec![
        (
            "LightSnakeHeaderField",
            "A light-snake scene's header.",
            &render::LIGHT_SNAKE_HEADER_FIELDS,
        ),
        (
            "LightSnakeLinkField",
            "One link of a light-snake scene.",
            &render::LIGHT_SNAKE_LINK_FIELDS,
        ),
        ("LightSnakePegField", "One peg of a light-snake scene.", &render::LIGHT_SNAKE_PEG_FIELDS),
        (
            "SnakeGameBoardHeaderField",
            "A Snake board's header.",
            &render::SNAKE_GAME_BOARD_HEADER_FIELDS,
        ),
        ("BodyPoseField", "One body's pose.", &render::BODY_POSE_FIELDS),
        ("MazePoseField", "`MazeLab.pose()`.", &lab::page::MAZE_POSE_FIELDS),
        (
            "MazeHistoryField",
            "One episode of `MazeLab.historySince()`.",
            &lab::page::MAZE_HISTORY_FIELDS,
        ),
        (
            "DeepHistoryField",
            "One episode of `DeepLab.historySince()`.",
            &layouts::DEEP_HISTORY_FIELDS,
        ),
        ("DeepEpisodeField", "`DeepLab.episode()`.", &layouts::DEEP_EPISODE_FIELDS),
        (
            "SnakeGameHistoryField",
            "One episode of `SnakeGameLab.historySince()`.",
            &layouts::SNAKE_GAME_HISTORY_FIELDS,
        ),
        (
            "SnakeGameQViewField",
            "One state of `SnakeGameLab.qValues()`.",
            &layouts::SNAKE_GAME_Q_VIEW_FIELDS,
        ),
        (
            "SnakeGameEvaluationField",
            "One evaluation of `SnakeGameLab.evaluationsSince()`.",
            &layouts::SNAKE_GAME_EVALUATION_FIELDS,
        ),
        ("EnvName", "The robots `Env` and `EnvBatch` are made of.", &envs::ENV_NAMES),
        (
            "SnakelabErrorKind",
            "What went wrong, as a thrown `SnakelabError` names it in `kind`.",
            &error::ERROR_KINDS,
        ),
    ]
}

/// Each env name's config type, in [`envs::ENV_NAMES`] order.
const ENV_CONFIGS: [(&str, &str); 7] = [
    ("maze", "MazeEnvConfig"),
    ("light-snake", "LightSnakeEnvConfig"),
    ("snake", "SnakeEnvConfig"),
    ("crawler", "CrawlerEnvConfig"),
    ("serpent", "SerpentEnvConfig"),
    ("cartpole", "ClassicEnvConfig"),
    ("pendulum", "ClassicEnvConfig"),
];

/// The graph as it is already shaped: [`specta_serde::Format`] ran before the defaults went in.
struct Shaped;

impl Format for Shaped {
    fn map_types(&'_ self, types: &Types) -> Result<Cow<'_, Types>, FormatError> {
        Ok(Cow::Owned(types.clone()))
    }

    fn map_type(&'_ self, _: &Types, dt: &DataType) -> Result<Cow<'_, DataType>, FormatError> {
        Ok(Cow::Owned(dt.clone()))
    }
}

/// A named type's identity across renames.
fn key(module_path: &str, name: &str) -> String {
    format!("{module_path}::{name}")
}

/// One step from a value into a part of it: an object's field or a list's element.
#[derive(Clone, PartialEq, Eq, Hash)]
enum Step {
    Key(String),
    Element,
}

/// The named types `dt` refers to (through `| null`, `&`, lists, inlined types and variants),
/// each with the steps that lead from `dt`'s value to it.
fn children(dt: &DataType, via: &[Step], out: &mut Vec<(Vec<Step>, NamedReference)>) {
    let key = |name: &str| [via, &[Step::Key(name.to_string())]].concat();
    match dt {
        DataType::Reference(Reference::Named(r)) => match &r.inner {
            NamedReferenceType::Inline { dt, .. } => children(dt, via, out),
            _ => out.push((via.to_vec(), r.clone())),
        },
        DataType::List(l) => children(&l.ty, &[via, &[Step::Element]].concat(), out),
        DataType::Nullable(inner) => children(inner, via, out),
        DataType::Intersection(parts) => parts.iter().for_each(|p| children(p, via, out)),
        DataType::Struct(s) => {
            if let Fields::Named(named) = &s.fields {
                for (name, field) in &named.fields {
                    if let Some(ty) = &field.ty {
                        children(ty, &key(name), out);
                    }
                }
            }
        }
        // specta-serde has lowered each variant to its whole JSON shape (`{board: ...}`).
        DataType::Enum(e) => {
            for (_, variant) in &e.variants {
                match &variant.fields {
                    Fields::Unnamed(one) => {
                        one.fields
                            .iter()
                            .filter_map(|f| f.ty.as_ref())
                            .for_each(|ty| children(ty, via, out));
                    }
                    Fields::Named(named) => {
                        for (name, field) in &named.fields {
                            if let Some(ty) = &field.ty {
                                children(ty, &key(name), out);
                            }
                        }
                    }
                    Fields::Unit => {}
                }
            }
        }
        _ => {}
    }
}

/// The JSON that leads along `path` to an empty object: `{a: [{}]}` for `[a, element]`, so
/// every field of the type there is omitted.
fn omitting_all(path: &[Step]) -> Value {
    path.iter().rev().fold(Value::Object(Map::new()), |inner, step| match step {
        Step::Key(key) => Value::Object(Map::from_iter([(key.clone(), inner)])),
        Step::Element => Value::Array(vec![inner]),
    })
}

/// The part of `value` at `path`.
fn at<'v>(value: &'v Value, path: &[Step]) -> Option<&'v Value> {
    path.iter().try_fold(value, |v, step| match step {
        Step::Key(key) => v.get(key),
        Step::Element => v.get(0),
    })
}

/// Each struct's serialized field values when all are omitted, by [`key`]: every named type
/// reached from a root, breadth first, is probed through that root, so an omitted field's
/// value is what the boundary type really gives it.
fn omitted_values(
    types: &Types,
    roots: &[(DataType, &Root)],
) -> HashMap<String, Map<String, Value>> {
    let mut found = HashMap::new();
    let mut visited = HashSet::new();
    let mut queue: VecDeque<(NamedReference, usize, Vec<Step>)> = VecDeque::new();
    for (i, (dt, _)) in roots.iter().enumerate() {
        if let DataType::Reference(Reference::Named(r)) = dt {
            queue.push_back((r.clone(), i, Vec::new()));
        }
    }
    while let Some((r, root, path)) = queue.pop_front() {
        let Some(ndt) = types.get(&r) else { continue };
        let id = key(&ndt.module_path, &ndt.name);
        if path.len() > MAX_DEPTH || !visited.insert((id.clone(), root, path.clone())) {
            continue;
        }
        if let Entry::Vacant(slot) = found.entry(id) {
            let value = (roots[root].1.probe)(&omitting_all(&path));
            if let Some(Value::Object(fields)) = value.as_ref().and_then(|v| at(v, &path)) {
                slot.insert(fields.clone());
            }
        }
        let mut next = Vec::new();
        if let Some(ty) = &ndt.ty {
            children(ty, &path, &mut next);
        }
        queue.extend(next.into_iter().map(|(deeper, child)| (child, root, deeper)));
    }
    found
}

/// Rust's 64-bit integers and floats are JS numbers at this boundary (sizes and seeds stay
/// below 2^53; a float is never NaN there: configs refuse it and results are finite), where
/// specta would refuse the integers and write floats as `number | null`.
fn as_numbers(dt: &mut DataType, number: &DataType) {
    match dt {
        DataType::Primitive(p)
            if !matches!(p, Primitive::bool | Primitive::str | Primitive::char) =>
        {
            *dt = number.clone();
        }
        DataType::List(l) => as_numbers(&mut l.ty, number),
        DataType::Map(m) => {
            as_numbers(m.key_ty_mut(), number);
            as_numbers(m.value_ty_mut(), number);
        }
        DataType::Struct(s) => fields_as_numbers(&mut s.fields, number),
        DataType::Enum(e) => {
            e.variants.iter_mut().for_each(|(_, v)| fields_as_numbers(&mut v.fields, number))
        }
        DataType::Tuple(t) => t.elements.iter_mut().for_each(|e| as_numbers(e, number)),
        DataType::Nullable(inner) => as_numbers(inner, number),
        DataType::Intersection(parts) => parts.iter_mut().for_each(|p| as_numbers(p, number)),
        DataType::Reference(Reference::Named(r)) => match &mut r.inner {
            NamedReferenceType::Inline { dt, .. } => as_numbers(dt, number),
            NamedReferenceType::Reference { generics, .. } => {
                generics.iter_mut().for_each(|(_, g)| as_numbers(g, number));
            }
            NamedReferenceType::Recursive(_) => {}
        },
        DataType::Primitive(_) | DataType::Generic(_) | DataType::Reference(_) => {}
    }
}

fn fields_as_numbers(fields: &mut Fields, number: &DataType) {
    let tys: Vec<&mut Option<DataType>> = match fields {
        Fields::Unit => Vec::new(),
        Fields::Unnamed(u) => u.fields.iter_mut().map(|f| &mut f.ty).collect(),
        Fields::Named(n) => n.fields.iter_mut().map(|(_, f)| &mut f.ty).collect(),
    };
    tys.into_iter().flatten().for_each(|ty| as_numbers(ty, number));
}

/// Rust doc text (`/// x` keeps the space after the slashes) as JSDoc lines.
fn tidy(docs: &str) -> String {
    docs.lines().map(|l| l.strip_prefix(' ').unwrap_or(l)).collect::<Vec<_>>().join("\n")
}

/// `docs` and the `@default` line for `value`.
fn with_default(docs: &str, value: &Value) -> String {
    let shown = value.to_string();
    let line = if shown.len() <= MAX_DEFAULT_CHARS {
        format!("@default {shown}")
    } else {
        "@default (long: see the lab's `defaultConfig()` or `config()`)".into()
    };
    if docs.is_empty() { line } else { format!("{docs}\n{line}") }
}

fn generate() -> Result<String, String> {
    let roots = roots();
    let mut types = Types::default();
    let root_types: Vec<DataType> = roots.iter().map(|r| (r.register)(&mut types)).collect();
    let mut types = specta_serde::Format.map_types(&types).map_err(|e| e.to_string())?.into_owned();
    let paired: Vec<(DataType, &Root)> = root_types.into_iter().zip(&roots).collect();
    let omitted = omitted_values(&types, &paired);
    let number = specta_typescript::Number::<()>::definition(&mut types);
    types.iter_mut(|ndt| {
        let id = key(&ndt.module_path, &ndt.name);
        // serde_json's `Value` (any JSON: a swept setting, a lab's whole config) by a name that
        // says so beside the package's own types.
        if ndt.module_path.starts_with("serde_json") && ndt.name == "Value" {
            ndt.name = "JsonValue".into();
        }
        ndt.docs = tidy(&ndt.docs).into();
        let Some(ty) = ndt.ty.as_mut() else { return };
        as_numbers(ty, &number);
        let defaults = omitted.get(&id);
        let fields = match ty {
            DataType::Struct(s) => Some(&mut s.fields),
            _ => None,
        };
        if let Some(Fields::Named(named)) = fields {
            for (name, field) in &mut named.fields {
                let docs = tidy(&field.docs);
                let value = defaults.filter(|_| field.optional).and_then(|d| d.get(name.as_ref()));
                field.docs = value.map_or(docs.clone(), |v| with_default(&docs, v)).into();
            }
        }
        if let DataType::Enum(e) = ty {
            for (_, variant) in &mut e.variants {
                variant.docs = tidy(&variant.docs).into();
                if let Fields::Named(named) = &mut variant.fields {
                    named.fields.iter_mut().for_each(|(_, f)| f.docs = tidy(&f.docs).into());
                }
            }
        }
    });
    // Without specta's "generated by Specta" prelude: this file says what generated it.
    let declarations = Exporter::from(Typescript::default())
        .framework_prelude("")
        .export(&types, Shaped)
        .map_err(|e| e.to_string())?;
    let names: Vec<&str> = ENV_CONFIGS.iter().map(|(name, _)| *name).collect();
    if names != envs::ENV_NAMES {
        return Err(format!("ENV_CONFIGS {names:?} are not the registry's {:?}", envs::ENV_NAMES));
    }
    let mut out = String::from(
        "// Generated by examples/typescript.rs (scripts/build-pkg.sh) from the crate's types.\n\n",
    );
    for (name, doc, fields) in string_unions() {
        let union: Vec<String> = fields.iter().map(|f| format!("\"{f}\"")).collect();
        out.push_str(&format!("/** {doc} */\nexport type {name} = {};\n", union.join(" | ")));
    }
    out.push_str(
        "\n/** Each environment's config (`Env`, `EnvBatch`); every field is optional. */\n",
    );
    out.push_str("export interface EnvConfigs {\n");
    for (name, ty) in ENV_CONFIGS {
        out.push_str(&format!("  \"{name}\": {ty};\n"));
    }
    out.push_str(
        "}\n\n/** Any environment's config. */\nexport type EnvConfig = EnvConfigs[EnvName];\n\n",
    );
    out.push_str(declarations.trim_start());
    Ok(out)
}

fn main() -> ExitCode {
    match generate() {
        Ok(text) => {
            print!("{text}");
            ExitCode::SUCCESS
        }
        Err(message) => {
            eprintln!("typescript: {message}");
            ExitCode::FAILURE
        }
    }
}
