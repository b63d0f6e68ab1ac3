//! A learned maze table survives export: the JSON loads back into the same table, a file for
//! another task or shape is refused without touching the current table, and the Arduino C header
//! compiles (as C and as C++, which is what an .ino sketch is) and picks the same actions (a
//! machine without `cc` and `c++` fails it; `SNAKELAB_SKIP_CC=1` skips it: `tests/c_compilers`).

#[path = "c_compilers/mod.rs"]
mod c_compilers;

use std::process::Command;

use snakelab::env::maze::{Encoding, MazeConfig};
use snakelab::lab::maze::{MazeChoice, MazeLab, MazeLabConfig};

fn trained(config: MazeLabConfig) -> MazeLab {
    let mut lab = MazeLab::new(config).unwrap();
    lab.train_episodes(30).unwrap();
    lab
}

#[test]
fn json_round_trip_restores_the_table() {
    let lab = trained(MazeLabConfig { seed: 5, ..MazeLabConfig::default() });
    let json = lab.export_json();
    let mut fresh = MazeLab::new(MazeLabConfig::default()).unwrap();
    assert_ne!(fresh.table(), lab.table());
    fresh.import_json(&json).unwrap();
    assert_eq!(fresh.table(), lab.table());
    assert!(
        json.contains("\"task\": \"maze/sensors\"") && json.contains("\"version\": 1"),
        "{json}"
    );
}

#[test]
fn a_table_for_another_task_or_shape_is_refused_and_nothing_is_lost() {
    let sensors = trained(MazeLabConfig::default());
    let position = trained(MazeLabConfig {
        env: MazeConfig { encoding: Encoding::Position, ..MazeConfig::default() },
        ..MazeLabConfig::default()
    });
    let mut target = sensors.clone();
    let err = target.import_json(&position.export_json()).unwrap_err().to_string();
    assert!(err.contains("for task 'maze/position', not 'maze/sensors'"), "{err}");
    assert_eq!(target.table(), sensors.table());

    let small = MazeChoice::Generated { rows: 5, cols: 5, loops: 0.0, seed: 1 };
    let other_shape = trained(MazeLabConfig {
        maze: small,
        env: MazeConfig { encoding: Encoding::Position, ..MazeConfig::default() },
        ..MazeLabConfig::default()
    });
    let mut target = position.clone();
    let err = target.import_json(&other_shape.export_json()).unwrap_err().to_string();
    assert!(err.contains("shape [100, 3], expected [720, 3]"), "{err}");
    assert_eq!(target.table(), position.table());
}

#[test]
fn corrupt_policy_files_are_refused_with_a_reason() {
    let mut lab = trained(MazeLabConfig::default());
    let before = lab.table().clone();
    let good = lab.export_json();
    let cases = [
        ("not json at all", "not a JSON policy object"),
        (
            "{\"format\": \"something-else\", \"version\": 1}",
            "\"format\" must be \"snakelab-policy\"",
        ),
        (&good.replace("\"version\": 1", "\"version\": 99"), "version 99 is not supported"),
        (
            &good.replace("\"kind\": \"q-table\"", "\"kind\": \"mlp\""),
            "holds a 'mlp', not a 'q-table'",
        ),
        (
            &good.replacen("\"values\": [", "\"values\": [1.0, ", 1),
            "wrong shape for q-table values",
        ),
        (&good.replacen("\"values\": [", "\"values\": [\"x\", ", 1), "bad \"data\""),
    ];
    for (json, expected) in cases {
        let err = lab.import_json(json).unwrap_err().to_string();
        assert!(err.contains(expected), "expected {expected:?} in {err:?}");
        assert_eq!(lab.table(), &before);
    }
}

/// Compiles the header with a small driver that prints `act(s)` for every state, runs it, and
/// returns the actions it printed.
fn c_actions(header: &str, compiler: &str, extra: &[&str], states: usize) -> Vec<usize> {
    let dir = std::env::temp_dir().join(format!("snakelab-c-{}-{compiler}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    std::fs::write(dir.join("qtable.h"), header).unwrap();
    let ext = if compiler == "c++" { "cpp" } else { "c" };
    let driver = format!(
        "#include <stdio.h>\n#include \"qtable.h\"\nint main(void) {{ for (int s = -1; s <= {states}; ++s) printf(\"%d\\n\", act(s)); return 0; }}\n"
    );
    let src = dir.join(format!("main.{ext}"));
    std::fs::write(&src, driver).unwrap();
    let exe = dir.join(format!("act-{ext}"));
    let status = Command::new(compiler)
        .args(extra)
        .args(["-Wall", "-Werror", "-o"])
        .arg(&exe)
        .arg(&src)
        .status()
        .unwrap_or_else(|e| panic!("{compiler}: {e}"));
    assert!(status.success(), "{compiler} failed on the exported header:\n{header}");
    let out = Command::new(&exe).output().unwrap();
    let printed: Vec<i64> =
        String::from_utf8(out.stdout).unwrap().lines().map(|l| l.parse().unwrap()).collect();
    assert_eq!(printed.first(), Some(&-1), "state -1 must be refused");
    assert_eq!(printed.last(), Some(&-1), "state {states} must be refused");
    printed[1..printed.len() - 1].iter().map(|&a| a as usize).collect()
}

#[test]
fn arduino_header_compiles_and_acts_like_the_table() {
    if !c_compilers::available("the maze's Arduino header") {
        return;
    }
    let lab = trained(MazeLabConfig { seed: 2, ..MazeLabConfig::default() });
    let header = lab.export_c();
    assert!(header.contains("static const float Q_TABLE[8][3]"), "{header}");
    let expected: Vec<usize> = (0..8).map(|s| lab.table().argmax(s)).collect();
    assert_eq!(c_actions(&header, "cc", &["-std=c99", "-pedantic"], 8), expected);
    assert_eq!(c_actions(&header, "c++", &["-std=c++11"], 8), expected);
}
