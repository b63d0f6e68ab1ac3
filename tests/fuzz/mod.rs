//! The fuzzers' shared parts: a seeded generator of JSON inputs (random shapes and mutations of
//! real configs and files) and a harness that runs each case under `catch_unwind` and reports
//! the seed and the input of every panic.

use serde_json::{Map, Value, json};
use snakelab::rng::Rng;
use std::cell::RefCell;
use std::panic::{self, AssertUnwindSafe};
use std::sync::Once;

/// JSON has no NaN or infinity: a string the generator leaves in a value and [`to_text`] turns
/// into `1e400`, a number literal too large for an `f64` (the nearest a file gets to one).
const OVERFLOW: &str = "__fuzz_overflow__";

/// Numbers that catch off-by-one, sign, overflow and fraction mistakes.
const NUMBERS: &[f64] = &[
    0.0,
    1.0,
    2.0,
    3.0,
    -1.0,
    -2.0,
    0.5,
    -0.5,
    1.5,
    1e-300,
    -1e-300,
    7.0,
    64.0,
    65.0,
    255.0,
    256.0,
    1e6,
    1e9,
    4294967296.0,
    9007199254740993.0,
    1e19,
    1e300,
    -1e300,
    f64::MAX,
    f64::MIN,
];

/// Words a mutated config might mean: every enum name the labs read, and a few they do not.
const WORDS: &[&str] = &[
    "pendulum",
    "cartpole",
    "crawler",
    "sac",
    "dqn",
    "sb3",
    "paper",
    "browser",
    "cleanrl",
    "tabular-q",
    "hamiltonian",
    "flood-fill",
    "a-star",
    "greedy",
    "random",
    "fear",
    "pso",
    "cmaes",
    "paper_repaired",
    "paper_printed",
    "generated",
    "custom",
    "board",
    "endless",
    "",
    "NaN",
    "Infinity",
    "-0",
    "null",
    "\u{0}",
    "é𝄞",
    OVERFLOW,
];

/// A seeded source of JSON inputs.
pub struct Gen {
    rng: Rng,
}

impl Gen {
    /// The generator for one case.
    pub fn new(seed: u64) -> Gen {
        Gen { rng: Rng::seed(seed) }
    }

    /// A number in `0..n`.
    pub fn below(&mut self, n: usize) -> usize {
        self.rng.below(n)
    }

    fn number(&mut self) -> Value {
        match self.below(4) {
            0 => json!(self.below(20)),
            1 => json!(NUMBERS[self.below(NUMBERS.len())]),
            2 => json!(u64::MAX - self.below(2) as u64),
            _ => json!(i64::MIN + self.below(2) as i64),
        }
    }

    fn string(&mut self) -> Value {
        match self.below(4) {
            0 => json!("x".repeat(1 + self.below(5000))),
            _ => json!(WORDS[self.below(WORDS.len())]),
        }
    }

    /// An arbitrary value, at most `depth` levels deep, small enough to build quickly.
    pub fn value(&mut self, depth: usize) -> Value {
        let kinds = if depth == 0 { 5 } else { 7 };
        match self.below(kinds) {
            0 => Value::Null,
            1 => json!(self.rng.chance(0.5)),
            2 | 3 => self.number(),
            4 => self.string(),
            5 => Value::Array((0..self.below(5)).map(|_| self.value(depth - 1)).collect()),
            _ => {
                let mut map = Map::new();
                for _ in 0..self.below(5) {
                    let key = match self.string() {
                        Value::String(s) => s,
                        _ => unreachable!("string() makes strings"),
                    };
                    map.insert(key, self.value(depth - 1));
                }
                Value::Object(map)
            }
        }
    }

    /// `base` with one (mostly) to three mutations, each at a random place in it.
    pub fn mutate(&mut self, base: &Value) -> Value {
        let mut value = base.clone();
        let count = if self.rng.chance(0.6) { 1 } else { 2 + self.below(2) };
        for _ in 0..count {
            let target = self.pick(&mut value);
            let old = target.take();
            *target = self.mutation(old);
        }
        value
    }

    /// A random node of `value`: the root, or some child reached by walking down.
    fn pick<'a>(&mut self, value: &'a mut Value) -> &'a mut Value {
        let children = match value {
            Value::Object(map) => map.len(),
            Value::Array(items) => items.len(),
            _ => 0,
        };
        if children == 0 || self.rng.chance(0.2) {
            return value;
        }
        let index = self.below(children);
        match value {
            Value::Object(map) => {
                let child = map.values_mut().nth(index).expect("index below the length");
                self.pick(child)
            }
            Value::Array(items) => self.pick(&mut items[index]),
            _ => unreachable!("only containers have children"),
        }
    }

    /// One change to one node: a nearby number, a removed, added or emptied field, a value of
    /// another type, a deep nesting or a long string.
    fn mutation(&mut self, old: Value) -> Value {
        let keep_type = self.rng.chance(0.6);
        match old {
            Value::Number(n) if keep_type => {
                let x = n.as_f64().unwrap_or(0.0);
                let y = [x + 1.0, x - 1.0, x * 2.0, -x, x * 1e6, x + 0.5, x / 3.0][self.below(7)];
                json!(y)
            }
            Value::Object(mut map) if keep_type && !map.is_empty() => {
                if self.rng.chance(0.5) {
                    let key = map.keys().nth(self.below(map.len())).cloned().expect("non-empty");
                    map.remove(&key);
                } else {
                    map.insert("unknown_field".into(), self.value(1));
                }
                Value::Object(map)
            }
            Value::Array(mut items) if keep_type => {
                match self.below(3) {
                    0 => items.clear(),
                    1 => items.truncate(1),
                    _ => {
                        let copies: Vec<Value> = items.iter().take(20).cloned().collect();
                        items.extend(copies);
                    }
                }
                Value::Array(items)
            }
            Value::String(_) if keep_type => self.string(),
            _ => match self.below(4) {
                0 => (0..20 + self.below(200)).fold(json!(1), |inner, _| json!([inner])),
                1 => json!(OVERFLOW),
                _ => self.value(2),
            },
        }
    }
}

/// The value as the text a file or a page would hand over.
pub fn to_text(value: &Value) -> String {
    serde_json::to_string(value)
        .expect("a Value serialises")
        .replace(&format!("\"{OVERFLOW}\""), "1e400")
}

thread_local! {
    /// The message of the last panic inside a case on this thread; `None` outside a case.
    static CASE_PANIC: RefCell<Option<String>> = const { RefCell::new(None) };
}

/// Panics inside a case are recorded, not printed; any other (a failing assertion) prints as
/// usual.
fn install_hook() {
    static HOOK: Once = Once::new();
    HOOK.call_once(|| {
        let default = panic::take_hook();
        panic::set_hook(Box::new(move |info| {
            let in_case = CASE_PANIC.with(|p| {
                let mut slot = p.borrow_mut();
                if let Some(message) = slot.as_mut() {
                    *message = info.to_string();
                }
                slot.is_some()
            });
            if !in_case {
                default(info);
            }
        }));
    });
}

/// Panics found by these fuzzers and not yet fixed, by where they panic: counted and printed,
/// not failed on, so the fuzzers guard everything else meanwhile. Remove an entry with its fix
/// (the fuzzer then fails if the bug comes back).
const KNOWN: &[(&str, &str)] = &[];

/// Counts cases and collects the ones that panicked.
#[derive(Default)]
pub struct Harness {
    /// Cases run.
    pub cases: usize,
    /// Cases that returned `Ok` (the rest returned a typed error).
    pub accepted: usize,
    /// One line per panic: what, the seed, the message and the input.
    pub panics: Vec<String>,
    /// Panics at a [`KNOWN`] place, by entry.
    pub known: [usize; KNOWN.len()],
    /// One line per base input whose cases were all accepted or all refused: its mutations then
    /// reached only one side of the code under test.
    pub one_sided: Vec<String>,
}

impl Harness {
    /// A harness whose cases' panics are recorded instead of printed.
    pub fn new() -> Harness {
        install_hook();
        Harness::default()
    }

    /// Runs one case; `case` returns whether the input was accepted.
    pub fn run(&mut self, what: &str, seed: u64, input: &str, case: impl FnOnce() -> bool) {
        if std::env::var_os("FUZZ_TRACE").is_some() {
            eprintln!("{what} seed {seed}: {input}");
        }
        self.cases += 1;
        CASE_PANIC.with(|p| *p.borrow_mut() = Some(String::new()));
        let outcome = panic::catch_unwind(AssertUnwindSafe(case));
        let message = CASE_PANIC.with(|p| p.borrow_mut().take()).unwrap_or_default();
        match outcome {
            Ok(accepted) => self.accepted += usize::from(accepted),
            Err(_) => {
                if let Some(bug) = KNOWN.iter().position(|(at, _)| message.contains(at)) {
                    self.known[bug] += 1;
                    return;
                }
                let shown: String = input.chars().take(300).collect();
                self.panics.push(format!("{what} seed {seed}: {message}\n  input: {shown}"));
            }
        }
    }

    /// Runs the cases made from one base input (`cases` calls [`Harness::run`]); the base is
    /// recorded as one-sided unless some of them were accepted and some refused.
    pub fn base(&mut self, what: &str, cases: impl FnOnce(&mut Harness)) {
        let (before, accepted_before) = (self.cases, self.accepted);
        cases(self);
        let (cases, accepted) = (self.cases - before, self.accepted - accepted_before);
        println!("fuzz: {what}: {accepted} of {cases} accepted");
        if accepted == 0 || accepted == cases {
            self.one_sided.push(format!("{what}: {accepted} of {cases} accepted"));
        }
    }

    /// Prints the counts and fails with every panic found and every one-sided base.
    pub fn finish(&self, what: &str) {
        println!(
            "fuzz: {} {what}, {} accepted, {} panics",
            self.cases,
            self.accepted,
            self.panics.len()
        );
        for ((at, bug), &count) in KNOWN.iter().zip(&self.known).filter(|(_, n)| **n > 0) {
            println!("fuzz: {count} {what} hit a known bug, {bug} ({at})");
        }
        assert!(
            self.panics.is_empty(),
            "{} panics:\n{}",
            self.panics.len(),
            self.panics.join("\n")
        );
        assert!(
            self.one_sided.is_empty(),
            "bases whose cases were not both accepted and refused (0 < accepted < cases fails):\n{}",
            self.one_sided.join("\n")
        );
    }
}
