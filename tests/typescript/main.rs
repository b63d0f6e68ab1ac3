//! The TypeScript declarations of every serde type that crosses the wasm boundary, generated from
//! the Rust source (`rust_items` reads it, `emit` writes TypeScript) into
//! `src/wasm/generated.d.ts`, which `src/wasm/types.rs` puts into the package's `snakelab.d.ts`.
//!
//! Which types: every name the facades give wasm-bindgen in `unchecked_*_type = "..."` and in
//! their `typescript_custom_section`s, and what those reach. Each config field's doc is its Rust
//! doc comment, and its `@default` the value `Default` gives it. The test fails when the file is
//! stale; `SNAKELAB_BLESS=1 cargo test --test typescript` rewrites it (and fails, naming it:
//! `tests/bless`).

#[path = "../bless/mod.rs"]
mod bless;
mod emit;
mod rust_items;

use std::collections::BTreeMap;
use std::path::Path;

use serde_json::Value;

const OUTPUT: &str = "src/wasm/generated.d.ts";

/// TypeScript's own names, never generated.
const BUILTINS: [&str; 11] = [
    "Error",
    "Float32Array",
    "Uint8Array",
    "Float64Array",
    "Uint16Array",
    "Uint32Array",
    "Array",
    "Record",
    "Partial",
    "Readonly",
    "Infinity",
];

/// The serialized `Default` of every struct with `#[serde(default)]`, by TypeScript name: what
/// an omitted field takes. The emitter fails naming any struct missing here.
fn defaults() -> BTreeMap<&'static str, Value> {
    macro_rules! defaults {
        ($($name:literal => $ty:ty),* $(,)?) => {
            BTreeMap::from([$(($name, serde_json::to_value(<$ty>::default()).expect("serializes"))),*])
        };
    }
    use snakelab::{agent, codesign, env, export, lab, physics, sensors};
    defaults! {
        "EpsilonSchedule" => agent::q_table::EpsilonSchedule,
        "QLearningConfig" => agent::q_table::QLearningConfig,
        "DqnConfig" => agent::dqn::DqnConfig,
        "SacConfig" => agent::sac::SacConfig,
        "MazeLabConfig" => lab::maze::MazeLabConfig,
        "LeaderboardConfig" => lab::snake_leaderboard::LeaderboardConfig,
        "LightSnakeLabConfig" => lab::light_snake::LightSnakeLabConfig,
        "SnakeGameLabConfig" => lab::snake_game::SnakeGameLabConfig,
        "DeepLabConfig" => lab::deep::DeepLabConfig,
        "TailPulleyConfig" => physics::wires::TailPulleyConfig,
        "LinkSpec" => physics::chain::LinkSpec,
        "MotorSpec" => physics::chain::MotorSpec,
        "JointSpec" => physics::chain::JointSpec,
        "ChainSpec" => physics::chain::ChainSpec,
        "WorldConfig" => physics::WorldConfig,
        "LinkGround" => physics::ground::LinkGround,
        "GroundConfig" => physics::ground::GroundConfig,
        "PegPhysics" => physics::obstacles::PegPhysics,
        "ScatterConfig" => physics::obstacles::ScatterConfig,
        "EndlessConfig" => env::snake::EndlessConfig,
        "SnakeRewards" => env::snake::SnakeRewards,
        "SnakeConfig" => env::snake::SnakeConfig,
        "CrawlerConfig" => env::crawler::CrawlerConfig,
        "MazeRobotConfig" => env::maze::MazeRobotConfig,
        "MazeRewards" => env::maze::MazeRewards,
        "MazeConfig" => env::maze::MazeConfig,
        "LightSnakeConfig" => env::light_snake::LightSnakeConfig,
        "SerpentConfig" => env::serpent::SerpentConfig,
        "CdsConfig" => sensors::light::CdsConfig,
        "CmaesConfig" => codesign::cmaes::CmaesConfig,
        "PsoConfig" => codesign::pso::PsoConfig,
        "CodesignConfig" => codesign::CodesignConfig,
        "CChoice" => export::c_mlp::CChoice,
        "ExperimentConfig" => lab::experiment::ExperimentConfig,
    }
}

/// Identifiers that start with a capital letter in `text`.
fn type_names(text: &str) -> Vec<String> {
    text.split(|c: char| !c.is_alphanumeric() && c != '_')
        .filter(|w| w.starts_with(|c: char| c.is_ascii_uppercase()))
        .map(str::to_string)
        .collect()
}

/// The string literals of `unchecked_*_type = "..."` attributes in a facade file.
fn annotations(text: &str) -> Vec<String> {
    text.match_indices("_type = \"")
        .filter_map(|(i, m)| {
            let rest = &text[i + m.len()..];
            rest.find('"').map(|end| rest[..end].to_string())
        })
        .collect()
}

/// The `typescript_custom_section` texts of a facade file (raw strings `r#"..."#`).
fn custom_sections(text: &str) -> Vec<String> {
    text.split("typescript_custom_section)]")
        .skip(1)
        .filter_map(|rest| {
            let start = rest.find("r#\"")? + 3;
            let end = rest[start..].find("\"#")?;
            Some(rest[start..start + end].to_string())
        })
        .collect()
}

/// `export type MazePoseField = "row" | ...;` for each `const POSE_FIELDS: [&str; N] = [...]`
/// of a facade file, so a layout's field names are checked by the compiler.
fn field_unions(file_stem: &str, text: &str) -> Vec<(String, String)> {
    let mut out = Vec::new();
    for (i, _) in text.match_indices("_FIELDS: [&str") {
        let line_start = text[..i].rfind('\n').map_or(0, |n| n + 1);
        let name = text[line_start..i]
            .trim()
            .trim_start_matches("pub ")
            .trim_start_matches("pub(crate) ")
            .trim_start_matches("const ");
        let Some(eq) = text[i..].find('=') else { continue };
        let Some(open) = text[i + eq..].find('[') else { continue };
        let list_start = i + eq + open + 1;
        let Some(len) = text[list_start..].find("];") else { continue };
        let fields: Vec<String> = text[list_start..list_start + len]
            .split(',')
            .map(|f| f.trim().trim_matches('"').to_string())
            .filter(|f| !f.is_empty())
            .collect();
        let ts = format!("{}{}Field", pascal(file_stem), pascal(&name.to_lowercase()));
        let union: Vec<String> = fields.iter().map(|f| format!("\"{f}\"")).collect();
        out.push((ts.clone(), format!("export type {ts} = {};\n", union.join(" | "))));
    }
    out
}

fn pascal(snake: &str) -> String {
    snake.split('_').filter(|w| !w.is_empty()).map(|w| w[..1].to_uppercase() + &w[1..]).collect()
}

/// The core files whose `*_FIELDS` consts name the records the facades share (their unions are
/// named by the const alone, e.g. `LightSnakeHeaderField`, `MazePoseField`).
const SHARED_FIELDS: [&str; 3] = [
    "src/env/registry/render.rs",
    "src/lab/contract/page/maze.rs",
    "src/lab/contract/page/crawler.rs",
];

fn generate() -> String {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let items = rust_items::read_crate(&root.join("src"));
    let defaults = defaults();
    let mut emitter = emit::Emitter::new(&items, &defaults);
    let mut declared: Vec<String> = BUILTINS.iter().map(|s| s.to_string()).collect();
    let mut wanted = Vec::new();
    let mut unions = Vec::new();
    for file in SHARED_FIELDS {
        let shared = std::fs::read_to_string(root.join(file)).expect(file);
        for (name, declaration) in field_unions("", &shared) {
            declared.push(name);
            unions.push(declaration);
        }
    }
    let mut facades: Vec<_> = std::fs::read_dir(root.join("src/wasm"))
        .expect("src/wasm")
        .map(|e| e.expect("entry").path())
        .filter(|p| p.extension().is_some_and(|e| e == "rs"))
        .collect();
    facades.sort();
    for path in facades {
        let text = std::fs::read_to_string(&path).expect("a facade");
        let stem = path.file_stem().and_then(|s| s.to_str()).unwrap_or_default();
        for (name, declaration) in field_unions(stem, &text) {
            declared.push(name);
            unions.push(declaration);
        }
        for section in custom_sections(&text) {
            let code = section.lines().filter(|l| {
                let t = l.trim_start();
                !(t.starts_with("/**") || t.starts_with('*') || t.starts_with("//"))
            });
            for line in code {
                if !line.trim_start().starts_with("export ") {
                    continue;
                }
                declared.extend(type_names(line).into_iter().take(1));
                // A declaration's type parameters (`<F extends string>`) are its own names.
                if let Some(params) = line.split_once('<').and_then(|(_, p)| p.split_once('>')) {
                    declared.extend(type_names(params.0).into_iter().take(1));
                }
            }
            wanted.extend(
                section
                    .lines()
                    .filter(|l| !l.trim_start().starts_with(['/', '*']))
                    .flat_map(type_names),
            );
        }
        for annotation in annotations(&text) {
            wanted.extend(type_names(&annotation));
        }
    }
    for name in wanted {
        if !declared.contains(&name) && !emitter.want(&name) {
            panic!("`{name}` is named in a facade but is neither a Rust serde type nor declared");
        }
    }
    format!(
        "// Generated by tests/typescript from the crate's serde types: do not edit.\n\
         // `SNAKELAB_BLESS=1 cargo test --test typescript` rewrites it.\n\n{}\n{}",
        unions.join(""),
        emitter.emit()
    )
}

#[test]
fn generated_declarations_are_up_to_date() {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join(OUTPUT);
    let fresh = generate();
    if bless::blessing() {
        bless::write_and_fail(&[(path, fresh)]);
    }
    let stored = std::fs::read_to_string(&path).unwrap_or_default();
    assert!(
        stored == fresh,
        "{OUTPUT} is stale: run `SNAKELAB_BLESS=1 cargo test --test typescript` and commit it"
    );
}

#[test]
fn every_config_field_has_its_default() {
    let fresh = generate();
    let text = fresh.split("export interface MazeLabConfig").nth(1).expect("MazeLabConfig");
    let body = &text[..text.find("\n}").expect("its end")];
    assert!(body.contains("@default 1000\n   */\n  max_steps?: number;"), "{body}");
    assert!(body.contains("seed?: number;"), "{body}");
}

#[test]
fn the_declared_error_kinds_are_the_crates() {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("src/wasm/error.rs");
    let text = std::fs::read_to_string(&path).expect("src/wasm/error.rs");
    let declared = text
        .split("export type SnakelabErrorKind = ")
        .nth(1)
        .and_then(|rest| rest.split(';').next())
        .expect("the SnakelabErrorKind union");
    let kinds: Vec<&str> = declared.split('|').map(|k| k.trim().trim_matches('"')).collect();
    assert_eq!(kinds, snakelab::error::ERROR_KINDS);
}
