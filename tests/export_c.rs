//! Every generated C header compiles as strict C99 (`cc -std=c99 -Wall -Wextra -Werror
//! -pedantic`) and as C++11 (what an Arduino sketch is), and a harness compiled from it runs
//! 1,000 recorded observations: the float networks give Rust's actions within 1e-5, the int8
//! ones stay within their stated error, the tables act exactly as Rust does; and a file that
//! includes a header without calling it compiles too. A machine without `cc` and `c++` fails
//! them; `SNAKELAB_SKIP_CC=1` skips them on purpose (`tests/c_compilers`).

#[path = "c_compilers/mod.rs"]
mod c_compilers;
mod export_policies;

use std::io::Write;
use std::path::{Path, PathBuf};
use std::process::{Command, Stdio};

use snakelab::agent::Mode;
use snakelab::env::light_snake::{BODY_STATES, TAIL_ANGLES_DEG, light_bin, state_index};
use snakelab::env::snake::{Game, MapConfig, state_bits};
use snakelab::export::c_mlp::{self, CChoice, CWeights};
use snakelab::export::int8::Int8Net;
use snakelab::export::neural::Head;
use snakelab::lab::deep::{DeepLab, DeepLabConfig, DeepTask};
use snakelab::lab::light_snake::{LightSnakeLab, LightSnakeLabConfig};
use snakelab::lab::maze::{MazeLab, MazeLabConfig};
use snakelab::lab::snake_game::learners::{LearnerOps, TabularLearner, snake_learning};
use snakelab::rng::Rng;

const TOLERANCE: f32 = 1e-5;

fn work_dir(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("snakelab-export-{}-{name}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

/// Compiles `driver` with `header` beside it as C99 and as C++11 (both with warnings as errors)
/// and returns the C executable. `libm` links the maths library.
fn compile(dir: &Path, header: &str, driver: &str, libm: bool) -> PathBuf {
    std::fs::write(dir.join("policy.h"), header).unwrap();
    std::fs::write(dir.join("main.c"), driver).unwrap();
    std::fs::write(dir.join("main.cpp"), driver).unwrap();
    let runs = [
        ("cc", "main.c", "act-c", &["-std=c99", "-Wall", "-Wextra", "-Werror", "-pedantic"][..]),
        ("c++", "main.cpp", "act-cpp", &["-std=c++11", "-Wall", "-Werror"][..]),
    ];
    for (compiler, src, exe, flags) in runs {
        let mut cmd = Command::new(compiler);
        cmd.args(flags).args(["-O2", "-o"]).arg(dir.join(exe)).arg(dir.join(src));
        if libm {
            cmd.arg("-lm");
        }
        let out = cmd.output().unwrap_or_else(|e| panic!("{compiler}: {e}"));
        assert!(
            out.status.success(),
            "{compiler} {flags:?} failed on {}:\n{}",
            dir.display(),
            String::from_utf8_lossy(&out.stderr)
        );
    }
    dir.join("act-c")
}

fn run(exe: &Path, input: &str) -> Vec<String> {
    let mut child = Command::new(exe).stdin(Stdio::piped()).stdout(Stdio::piped()).spawn().unwrap();
    child.stdin.take().unwrap().write_all(input.as_bytes()).unwrap();
    let out = child.wait_with_output().unwrap();
    assert!(out.status.success(), "{} failed", exe.display());
    String::from_utf8(out.stdout).unwrap().lines().map(str::to_string).collect()
}

/// Reads the observations, prints one line of outputs per observation (SAC: the action; DQN:
/// the Q-values, then the greedy action), then `ns <time per inference>`.
fn network_driver(prefix: &str, argmax: bool) -> String {
    let up = prefix.to_uppercase();
    let (declare, compute, print) = if argmax {
        (
            format!("float q[{up}_ACTIONS]; int best;"),
            format!("{prefix}_q_values(obs[i], q); best = {prefix}_act(obs[i]);"),
            format!(
                "for (j = 0; j < {up}_ACTIONS; ++j) printf(\"%.9e \", q[j]); printf(\"%d\\n\", best);"
            ),
        )
    } else {
        (
            format!("float q[{up}_ACTIONS];"),
            format!("{prefix}_act(obs[i], q);"),
            format!("for (j = 0; j < {up}_ACTIONS; ++j) printf(\"%.9e \", q[j]); printf(\"\\n\");"),
        )
    };
    format!(
        "#include <stdio.h>\n#include <time.h>\n#include \"policy.h\"\n\
         static float obs[1000][{up}_OBSERVATIONS];\n\
         int main(void) {{\n\
         \x20 int n = 0, i, j, reps = 0;\n\
         \x20 volatile float sink = 0.0f;\n\
         \x20 clock_t start;\n\
         \x20 double seconds;\n\
         \x20 {declare}\n\
         \x20 if (scanf(\"%d\", &n) != 1 || n < 1 || n > 1000) return 2;\n\
         \x20 for (i = 0; i < n; ++i) for (j = 0; j < {up}_OBSERVATIONS; ++j)\n\
         \x20   if (scanf(\"%f\", &obs[i][j]) != 1) return 3;\n\
         \x20 for (i = 0; i < n; ++i) {{ {compute} {print} }}\n\
         \x20 start = clock();\n\
         \x20 do {{\n\
         \x20   for (i = 0; i < n; ++i) {{ {compute} sink = sink + q[0]; }}\n\
         \x20   ++reps;\n\
         \x20   seconds = (double)(clock() - start) / CLOCKS_PER_SEC;\n\
         \x20 }} while (seconds < 0.2);\n\
         \x20 printf(\"ns %.1f\\n\", 1e9 * seconds / ((double)reps * n));\n\
         \x20 return 0;\n\
         }}\n"
    )
}

fn observations_text(observations: &[Vec<f32>]) -> String {
    let mut text = format!("{}\n", observations.len());
    for obs in observations {
        let row: Vec<String> = obs.iter().map(|v| format!("{v:e}")).collect();
        text.push_str(&row.join(" "));
        text.push('\n');
    }
    text
}

fn parse_floats(line: &str) -> Vec<f32> {
    line.split_whitespace().map(|v| v.parse().unwrap()).collect()
}

/// Whether the two best of `q` are within the tolerance, so either could be the argmax.
fn near_tie(q: &[f32]) -> bool {
    let mut sorted = q.to_vec();
    sorted.sort_by(|a, b| b.total_cmp(a));
    sorted.len() > 1 && sorted[0] - sorted[1] <= TOLERANCE * sorted[0].abs().max(1.0)
}

#[test]
fn network_headers_compile_and_act_as_rust_does() {
    if !c_compilers::available("the C export") {
        return;
    }
    println!(
        "| policy | layers | parameters | variant | header bytes | flash B | RAM B | Mega | C µs / inference | max error |"
    );
    for case in export_policies::all() {
        let policy = &case.policy;
        let obs = &case.observations;
        let reference: Vec<Vec<f32>> = obs.iter().map(|o| policy.act(o).unwrap()).collect();
        if let Some(lab) = &case.lab_actions {
            assert_eq!(
                lab, &reference,
                "{}: the exported network must be the lab's policy",
                case.name
            );
        }
        let int8 = Int8Net::quantise(&policy.net);
        for (variant, choice) in [
            ("float", CChoice::default()),
            ("float, own tanh", CChoice { own_tanh: true, int8: false }),
            ("int8", CChoice { own_tanh: false, int8: true }),
        ] {
            let header = c_mlp::export(policy, choice, obs).unwrap();
            let weights = if choice.int8 {
                CWeights::Int8(int8.error(policy, obs).unwrap())
            } else {
                CWeights::Float
            };
            let dir = work_dir(&format!("{}-{}", case.name, variant.replace([',', ' '], "")));
            let prefix = policy.identifier();
            let argmax = policy.head == Head::Argmax;
            let exe = compile(&dir, &header, &network_driver(&prefix, argmax), !choice.own_tanh);
            let lines = run(&exe, &observations_text(obs));
            assert_eq!(
                lines.len(),
                obs.len() + 1,
                "{}: one line per observation and the time",
                case.name
            );
            let mut worst = 0.0f32;
            for (k, o) in obs.iter().enumerate() {
                let c = parse_floats(&lines[k]);
                let (c_values, rust_values) = if argmax {
                    let q = &c[..c.len() - 1];
                    let rust_q = if choice.int8 {
                        int8.forward(o).unwrap()
                    } else {
                        policy.outputs(o).unwrap()
                    };
                    let c_action = c[c.len() - 1];
                    if !near_tie(&rust_q) {
                        let rust_action = policy.head.apply(&rust_q)[0];
                        assert_eq!(
                            c_action, rust_action,
                            "{} {variant}: observation {k}",
                            case.name
                        );
                    }
                    (q.to_vec(), rust_q)
                } else if choice.int8 {
                    (c, policy.head.apply(&int8.forward(o).unwrap()))
                } else {
                    (c, reference[k].clone())
                };
                for (a, b) in c_values.iter().zip(&rust_values) {
                    let err = (a - b).abs();
                    assert!(
                        err <= TOLERANCE * b.abs().max(1.0),
                        "{} {variant}: observation {k}: C {a} vs Rust {b}",
                        case.name
                    );
                    worst = worst.max(err);
                }
                if let (CWeights::Int8(stated), false) = (&weights, argmax) {
                    // Against the float policy: within the error the header states.
                    for (a, b) in c_values.iter().zip(&reference[k]) {
                        assert!(
                            (a - b).abs() <= stated.max_abs + TOLERANCE,
                            "{}: {a} vs {b}",
                            case.name
                        );
                    }
                }
            }
            let ns: f64 = lines[obs.len()].trim_start_matches("ns ").parse().unwrap();
            let fp = c_mlp::footprint(policy, &weights);
            let stated = match &weights {
                CWeights::Int8(e) => {
                    format!("{:.1e} vs float, {} flips", e.max_abs, e.disagreements)
                }
                CWeights::Float => format!("{worst:.1e} vs Rust"),
            };
            println!(
                "| {} | {:?} | {} | {variant} | {} | {} | {} | {} | {:.1} | {stated} |",
                case.name,
                policy.net.sizes(),
                policy.parameters(),
                header.len(),
                fp.flash,
                fp.ram,
                fp.mega_verdict().split(" (").next().unwrap_or_default(),
                ns / 1000.0
            );
        }
    }
}

#[test]
fn light_snake_header_bins_raw_readings_as_the_paper_does() {
    if !c_compilers::available("the C export") {
        return;
    }
    let mut lab = LightSnakeLab::new(LightSnakeLabConfig::default()).unwrap();
    lab.train_trials(5).unwrap();
    // 1,000 decisions recorded as the robot sees them: the CdS direction reading (negative
    // when out of view) and the tail angle in degrees.
    let mut readings = Vec::new();
    while readings.len() < 1000 {
        lab.advance_decisions(1, Mode::Train).unwrap();
        let x = lab.env().reading().x.unwrap_or(-1.0);
        readings.push((x, TAIL_ANGLES_DEG[lab.env().tail_bin()]));
    }
    let header = lab.export_c();
    let driver = "#include <stdio.h>\n#include \"policy.h\"\n\
        int main(void) {\n\
        \x20 int n, i, a;\n\
        \x20 float x, tail;\n\
        \x20 if (scanf(\"%d\", &n) != 1) return 2;\n\
        \x20 for (i = 0; i < n; ++i) {\n\
        \x20   if (scanf(\"%f %f\", &x, &tail) != 2) return 3;\n\
        \x20   a = act(light_snake_state(x, tail));\n\
        \x20   printf(\"%d %d %.1f\\n\", light_snake_state(x, tail), a, a < 0 ? 0.0 : tail_command_deg(tail, a));\n\
        \x20 }\n\
        \x20 return 0;\n\
        }\n";
    let exe = compile(&work_dir("light-snake"), &header, driver, false);
    let input: String = std::iter::once(format!("{}\n", readings.len()))
        .chain(readings.iter().map(|(x, t)| format!("{x:e} {t:e}\n")))
        .collect();
    let lines = run(&exe, &input);
    let mut in_view = 0;
    for (k, ((x, tail), line)) in readings.iter().zip(&lines).enumerate() {
        let tail_bin = TAIL_ANGLES_DEG.iter().position(|t| t == tail).unwrap();
        let expected = if *x < 0.0 {
            "-1 -1 0.0".to_string()
        } else {
            in_view += 1;
            let state = state_index(light_bin(*x), tail_bin);
            let action = lab.table().argmax(state);
            let next = (tail_bin + action).saturating_sub(1).min(BODY_STATES - 1);
            format!("{state} {action} {:.1}", TAIL_ANGLES_DEG[next])
        };
        assert_eq!(line, &expected, "reading {k}: x {x}, tail {tail}");
    }
    assert!(in_view > 500, "most recorded readings must see the light, {in_view} did");
}

#[test]
fn snake_game_header_computes_the_state_from_the_board() {
    if !c_compilers::available("the C export") {
        return;
    }
    let map = MapConfig::default();
    let mut learner = TabularLearner::tabular(&map, snake_learning(), 4, 0, 1).unwrap();
    learner.train(20_000).unwrap();
    let table = learner.agent.table().clone();
    let header = learner.export_c(CChoice::default()).unwrap();
    // 1,000 positions from games played greedily with one move in five random.
    let mut game = Game::new(10, 10, 3, 9).unwrap();
    let mut rng = Rng::seed(1);
    let mut input = String::from("1000 10 10\n");
    let mut expected = Vec::new();
    while expected.len() < 1000 {
        if game.is_over() {
            game.restart();
        }
        let state = state_bits(&game);
        expected.push(format!("{state} {}", table.argmax(state)));
        let (hr, hc) = game.head();
        let (fr, fc) = game.food().map_or((-1, -1), |(r, c)| (r as i64, c as i64));
        input.push_str(&format!("{hr} {hc} {} {fr} {fc}", game.heading().index()));
        for r in 0..game.rows() {
            for c in 0..game.cols() {
                input.push_str(if game.is_blocked((r, c)) { " 1" } else { " 0" });
            }
        }
        input.push('\n');
        let action = if rng.uniform_f32(0.0, 1.0) < 0.2 {
            (rng.uniform_f32(0.0, 3.0) as usize).min(2)
        } else {
            table.argmax(state)
        };
        game.step(action).unwrap();
    }
    let driver = "#include <stdio.h>\n#include \"policy.h\"\n\
        static unsigned char board[64 * 64];\n\
        int main(void) {\n\
        \x20 int n, rows, cols, i, k, hr, hc, h, fr, fc, v, s;\n\
        \x20 if (scanf(\"%d %d %d\", &n, &rows, &cols) != 3) return 2;\n\
        \x20 for (i = 0; i < n; ++i) {\n\
        \x20   if (scanf(\"%d %d %d %d %d\", &hr, &hc, &h, &fr, &fc) != 5) return 3;\n\
        \x20   for (k = 0; k < rows * cols; ++k) { if (scanf(\"%d\", &v) != 1) return 4; board[k] = (unsigned char)v; }\n\
        \x20   s = snake_state(board, rows, cols, hr, hc, h, fr, fc);\n\
        \x20   printf(\"%d %d\\n\", s, act(s));\n\
        \x20 }\n\
        \x20 return 0;\n\
        }\n";
    let exe = compile(&work_dir("snake-table"), &header, driver, false);
    let lines = run(&exe, &input);
    assert_eq!(lines, expected);
    let distinct: std::collections::BTreeSet<&String> = expected.iter().collect();
    assert!(distinct.len() > 20, "the positions must cover many states, {} did", distinct.len());
}

/// Every kind of header the crate writes (tables and networks, each network variant), briefly
/// trained: compiling them is the point, not what they act.
fn every_header() -> Vec<(String, String)> {
    let mut headers = Vec::new();
    let maze = MazeLab::new(MazeLabConfig::default()).unwrap();
    headers.push(("maze table".to_string(), maze.export_c()));
    let light = LightSnakeLab::new(LightSnakeLabConfig::default()).unwrap();
    headers.push(("light snake table".to_string(), light.export_c()));
    let snake = TabularLearner::tabular(&MapConfig::default(), snake_learning(), 4, 0, 1).unwrap();
    headers.push(("snake game table".to_string(), snake.export_c(CChoice::default()).unwrap()));
    for task in [DeepTask::Pendulum, DeepTask::Cartpole] {
        let mut lab = DeepLab::new(DeepLabConfig { task, ..DeepLabConfig::default() }).unwrap();
        lab.advance(50, Mode::Train).unwrap();
        for choice in [
            CChoice::default(),
            CChoice { own_tanh: true, int8: false },
            CChoice { own_tanh: false, int8: true },
        ] {
            headers.push((format!("{task:?} {choice:?}"), lab.export_c(choice).unwrap()));
        }
    }
    headers
}

/// A sketch may include a header and call none of its functions (or only some): that compiles
/// under `-Wall -Wextra -Werror` too, since every function is `static inline` (a plain `static`
/// one is an unused-function error there).
#[test]
fn every_header_included_but_never_called_compiles_without_warnings() {
    if !c_compilers::available("the C export") {
        return;
    }
    for (name, header) in every_header() {
        let dir =
            work_dir(&format!("uncalled-{}", name.replace(|c: char| !c.is_alphanumeric(), "")));
        std::fs::write(dir.join("policy.h"), &header).unwrap();
        std::fs::write(dir.join("main.c"), "#include \"policy.h\"\nint main(void) { return 0; }\n")
            .unwrap();
        let out = Command::new("cc")
            .args(["-std=c99", "-Wall", "-Wextra", "-Werror", "-pedantic", "-c", "-o"])
            .arg(dir.join("main.o"))
            .arg(dir.join("main.c"))
            .output()
            .unwrap();
        assert!(
            out.status.success(),
            "{name}: a translation unit that includes the header without calling it fails:\n{}",
            String::from_utf8_lossy(&out.stderr)
        );
    }
}
