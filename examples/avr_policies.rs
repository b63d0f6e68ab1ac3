//! The policies `scripts/avr.sh` builds for the ATmega and runs in simavr, and the check of what
//! the simulated chip answered against Rust.
//!
//! `cargo run --example avr_policies -- write DIR` trains each policy briefly from a fixed seed
//! and writes, per policy NAME: `NAME.h` (the exported header, exactly as the page exports it),
//! `NAME.in` (200 recorded observations as the bytes the UART harness reads: little-endian
//! `float`s, or one byte per maze state), `NAME.expected` (Rust's answer to each, one line per
//! observation) and a line of `cases.tsv` (name, harness kind, C prefix, bytes in and out per
//! decision).
//!
//! `cargo run --example avr_policies -- check DIR NAME...` reads each `NAME.out` (the bytes
//! the simulated chip sent back) and compares: tables exactly (state, action and the light
//! snake's tail command), float networks within [`FLOAT_TOLERANCE`] of Rust's action (relative
//! to the action's magnitude where it exceeds 1), int8 networks within it of Rust's int8 forward
//! pass and within their header's stated error of the float policy. Any difference fails.

use std::fmt::Write as _;
use std::path::{Path, PathBuf};

use snakelab::agent::Mode;
use snakelab::agent::sac::SacConfig;
use snakelab::env::light_snake::{BODY_STATES, TAIL_ANGLES_DEG, light_bin, state_index};
use snakelab::error::{Error, Result};
use snakelab::export::c_mlp::CChoice;
use snakelab::export::int8::Int8Net;
use snakelab::lab::deep::{DeepLab, DeepLabConfig, DeepTask};
use snakelab::lab::light_snake::{LightSnakeLab, LightSnakeLabConfig};
use snakelab::lab::maze::{MazeLab, MazeLabConfig};

/// Observations recorded per policy.
const RECORDED: usize = 200;
/// The AVR's `float` is IEEE single, but its libm (`tanhf`, and `exp` inside it) is avr-libc's,
/// not the `libm` crate's: a network's action may differ by this much (the host C export's
/// tolerance in tests/export_c.rs, which the AVR meets too).
const FLOAT_TOLERANCE: f32 = 1e-5;
/// Training steps of the networks: past `learning_starts` (1,000), so 300 updates moved them.
const DEEP_STEPS: usize = 1_300;

fn io_error(path: &Path, e: std::io::Error) -> Error {
    Error::PolicyFile(format!("{}: {e}", path.display()))
}

fn write_file(path: &Path, bytes: &[u8]) -> Result<()> {
    std::fs::write(path, bytes).map_err(|e| io_error(path, e))
}

fn floats_line(values: &[f32]) -> String {
    values.iter().map(|v| format!("{v:e}")).collect::<Vec<_>>().join(" ")
}

/// One policy as the harness sees it.
struct Case {
    name: String,
    /// `maze`, `light_snake` or `squashed` (a SAC actor): which harness main it is built with.
    kind: &'static str,
    /// The header's C prefix (empty for tables, whose functions are `act` and friends).
    prefix: String,
    header: String,
    input: Vec<u8>,
    out_bytes: usize,
    expected: Vec<String>,
}

impl Case {
    fn write(&self, dir: &Path, index: &mut String) -> Result<()> {
        write_file(&dir.join(format!("{}.h", self.name)), self.header.as_bytes())?;
        write_file(&dir.join(format!("{}.in", self.name)), &self.input)?;
        let expected: String = self.expected.iter().map(|l| format!("{l}\n")).collect();
        write_file(&dir.join(format!("{}.expected", self.name)), expected.as_bytes())?;
        let in_bytes = self.input.len() / RECORDED;
        let _ = writeln!(
            index,
            "{}\t{}\t{}\t{in_bytes}\t{}",
            self.name,
            self.kind,
            if self.prefix.is_empty() { "-" } else { &self.prefix },
            self.out_bytes
        );
        println!("wrote {} ({} observations)", self.name, RECORDED);
        Ok(())
    }
}

/// The maze table after 30 episodes, on the sensor states a further training rollout met.
fn maze() -> Result<Case> {
    let mut lab = MazeLab::new(MazeLabConfig { seed: 2, ..MazeLabConfig::default() })?;
    lab.train_episodes(30)?;
    let mut input = Vec::new();
    while input.len() < RECORDED {
        input.push(lab.env().observation_at(lab.pose()) as u8);
        lab.advance(1, Mode::Train)?;
    }
    // The rollout trained on: the answers are the final table's, the one exported.
    let expected = input.iter().map(|&s| format!("{}", lab.table().argmax(s.into()))).collect();
    Ok(Case {
        name: "maze".into(),
        kind: "maze",
        prefix: String::new(),
        header: lab.export_c(),
        input,
        out_bytes: 1,
        expected,
    })
}

/// The light snake's table after 5 trials, on the raw readings (CdS direction x, negative out
/// of view, and the tail angle) of further training decisions; Rust's answer is the state, the
/// greedy action and the tail command that follows, or `-1 -1` and the tail held out of view.
fn light_snake() -> Result<Case> {
    let mut lab = LightSnakeLab::new(LightSnakeLabConfig::default())?;
    lab.train_trials(5)?;
    let mut readings = Vec::new();
    while readings.len() < RECORDED {
        readings.push((lab.env().reading().x.unwrap_or(-1.0), lab.env().tail_bin()));
        lab.advance_decisions(1, Mode::Train)?;
    }
    // The rollout trained on: the answers are the final table's, the one exported.
    let mut input = Vec::new();
    let mut expected = Vec::new();
    for &(x, tail_bin) in &readings {
        let tail = TAIL_ANGLES_DEG[tail_bin];
        input.extend(x.to_le_bytes());
        input.extend(tail.to_le_bytes());
        expected.push(if x < 0.0 {
            format!("-1 -1 {tail:e}")
        } else {
            let state = state_index(light_bin(x), tail_bin);
            let action = lab.table().argmax(state);
            // The environment's own tail rule (src/env/light_snake/env.rs, `step`).
            let next = (tail_bin + action).saturating_sub(1).min(BODY_STATES - 1);
            format!("{state} {action} {:e}", TAIL_ANGLES_DEG[next])
        });
    }
    Ok(Case {
        name: "light_snake".into(),
        kind: "light_snake",
        prefix: String::new(),
        header: lab.export_c(),
        input,
        out_bytes: 6,
        expected,
    })
}

/// A SAC actor (64, 64) after [`DEEP_STEPS`], exported as `variants` (name suffix, choice), on
/// the newest observations of its replay buffer. An int8 line holds Rust's int8 action, then
/// the float action, then the header's stated worst-case error.
fn actor(task: DeepTask, sac: SacConfig, variants: &[(&str, CChoice)]) -> Result<Vec<Case>> {
    let sac = SacConfig { hidden: vec![64, 64], learning_starts: 1000, batch_size: 32, ..sac };
    let mut lab = DeepLab::new(DeepLabConfig { task, sac: Some(sac), ..DeepLabConfig::default() })?;
    lab.advance(DEEP_STEPS, Mode::Train)?;
    let policy = lab.neural_policy()?;
    let recorded = lab.recorded_observations();
    let observations = &recorded[recorded.len().saturating_sub(RECORDED)..];
    let int8 = Int8Net::quantise(&policy.net);
    let stated = int8.error(&policy, &recorded)?;
    let mut cases = Vec::new();
    for (suffix, choice) in variants {
        let mut input = Vec::new();
        let mut expected = Vec::new();
        for obs in observations {
            input.extend(obs.iter().flat_map(|v| v.to_le_bytes()));
            let float = policy.act(obs)?;
            expected.push(if choice.int8 {
                let quantised = policy.head.apply(&int8.forward(obs)?);
                format!("{} {} {:e}", floats_line(&quantised), floats_line(&float), stated.max_abs)
            } else {
                floats_line(&float)
            });
        }
        cases.push(Case {
            name: format!("{}{suffix}", policy.identifier()),
            kind: "squashed",
            prefix: policy.identifier(),
            header: lab.export_c(*choice)?,
            input,
            out_bytes: 4 * policy.action_len(),
            expected,
        });
    }
    Ok(cases)
}

fn write(dir: &Path) -> Result<()> {
    std::fs::create_dir_all(dir).map_err(|e| io_error(dir, e))?;
    let float = CChoice::default();
    let own_tanh = CChoice { own_tanh: true, int8: false };
    let int8 = CChoice { own_tanh: false, int8: true };
    let mut cases = vec![maze()?, light_snake()?];
    cases.extend(actor(DeepTask::Crawler, SacConfig::crawler(), &[("", float), ("_int8", int8)])?);
    cases.extend(actor(
        DeepTask::Pendulum,
        SacConfig::browser(),
        &[("", float), ("_own_tanh", own_tanh)],
    )?);
    let mut index = String::new();
    for case in &cases {
        case.write(dir, &mut index)?;
    }
    write_file(&dir.join("cases.tsv"), index.as_bytes())
}

fn read_text(path: &Path) -> Result<String> {
    std::fs::read_to_string(path).map_err(|e| io_error(path, e))
}

fn parse_f32s(text: &str) -> Result<Vec<f32>> {
    text.split_whitespace()
        .map(|v| v.parse().map_err(|e| Error::PolicyFile(format!("bad number {v:?}: {e}"))))
        .collect()
}

/// What the chip answered to one observation, as text in the `.expected` line's format (tables)
/// or as floats (networks).
fn decode(kind: &str, record: &[u8]) -> String {
    let f32_at =
        |i: usize| f32::from_le_bytes([record[i], record[i + 1], record[i + 2], record[i + 3]]);
    match kind {
        "maze" => format!("{}", record[0] as i8),
        "light_snake" => format!("{} {} {:e}", record[0] as i8, record[1] as i8, f32_at(2)),
        _ => floats_line(&(0..record.len() / 4).map(|k| f32_at(4 * k)).collect::<Vec<_>>()),
    }
}

fn within(a: f32, b: f32, bound: f32) -> bool {
    (a - b).abs() <= bound * b.abs().max(1.0)
}

/// Compares one policy's answers; returns the largest float difference seen (0 for tables).
fn check_case(dir: &Path, name: &str, kind: &str, out_bytes: usize) -> Result<f32> {
    let out_path = dir.join(format!("{name}.out"));
    let got = std::fs::read(&out_path).map_err(|e| io_error(&out_path, e))?;
    let expected = read_text(&dir.join(format!("{name}.expected")))?;
    let expected: Vec<&str> = expected.lines().collect();
    if got.len() != expected.len() * out_bytes {
        return Err(Error::PolicyFile(format!(
            "{name}: {} bytes from the chip, expected {} answers of {out_bytes} bytes",
            got.len(),
            expected.len()
        )));
    }
    let mut worst = 0.0f32;
    for (k, (record, line)) in got.chunks(out_bytes).zip(&expected).enumerate() {
        let answer = decode(kind, record);
        let fail = |why: &str| {
            Err(Error::PolicyFile(format!(
                "{name}: observation {k}: the AVR answered {answer}, Rust {line} ({why})"
            )))
        };
        if kind != "squashed" {
            if answer != *line {
                return fail("tables must agree exactly");
            }
            continue;
        }
        let avr = parse_f32s(&answer)?;
        let rust = parse_f32s(line)?;
        let n = avr.len();
        for (a, b) in avr.iter().zip(&rust[..n]) {
            if !within(*a, *b, FLOAT_TOLERANCE) {
                return fail(&format!("more than {FLOAT_TOLERANCE:e} apart"));
            }
            worst = worst.max((a - b).abs());
        }
        if rust.len() == 2 * n + 1 {
            let stated = rust[2 * n];
            for (a, b) in avr.iter().zip(&rust[n..2 * n]) {
                if (a - b).abs() > stated + FLOAT_TOLERANCE {
                    return fail(&format!("past the header's stated int8 error {stated:e}"));
                }
            }
        }
    }
    Ok(worst)
}

fn check(dir: &Path, names: &[String]) -> Result<()> {
    let index = read_text(&dir.join("cases.tsv"))?;
    for name in names {
        let row: Vec<&str> = index
            .lines()
            .map(|l| l.split('\t').collect::<Vec<_>>())
            .find(|r| r.first() == Some(&name.as_str()))
            .ok_or_else(|| Error::PolicyFile(format!("{name} is not in cases.tsv")))?;
        let out_bytes: usize = row
            .get(4)
            .and_then(|v| v.parse().ok())
            .ok_or_else(|| Error::PolicyFile(format!("{name}: bad cases.tsv row")))?;
        let worst = check_case(dir, name, row[1], out_bytes)?;
        println!(
            "{name}: all {RECORDED} answers equal Rust's (largest float difference {worst:.1e})"
        );
    }
    Ok(())
}

fn main() -> Result<()> {
    let args: Vec<String> = std::env::args().skip(1).collect();
    match (args.first().map(String::as_str), args.get(1)) {
        (Some("write"), Some(dir)) => write(&PathBuf::from(dir)),
        (Some("check"), Some(dir)) => check(&PathBuf::from(dir), &args[2..]),
        _ => Err(Error::PolicyFile(
            "usage: avr_policies write DIR | avr_policies check DIR NAME...".into(),
        )),
    }
}
