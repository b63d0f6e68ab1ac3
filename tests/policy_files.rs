//! Saved policy files are checked entry by entry before they replace anything: a `null`, an
//! overflowing number or a wrong length is refused with an error naming the entry, and the lab
//! that refused it is left exactly as it was.

use serde_json::Value;
use snakelab::agent::Mode;
use snakelab::lab::deep::{Algo, DeepLab, DeepLabConfig, DeepTask};
use snakelab::{Error, LightSnakeLab, LightSnakeLabConfig, MazeLab, MazeLabConfig};

/// The file with the value at `pointer` (a JSON pointer) replaced by `with`.
fn corrupt(json: &str, pointer: &str, with: Value) -> String {
    let mut file: Value = serde_json::from_str(json).unwrap();
    *file.pointer_mut(pointer).unwrap_or_else(|| panic!("no {pointer} in the file")) = with;
    file.to_string()
}

/// `import` refuses the file with a `PolicyFile` error whose message has `names`, and the lab's
/// export is the same afterwards.
fn refused(
    export: impl Fn() -> String,
    mut import: impl FnMut(&str) -> Result<(), Error>,
    bad: &str,
    names: &str,
) {
    let before = export();
    match import(bad) {
        Err(e @ Error::PolicyFile(_)) => {
            let message = e.to_string();
            assert!(message.contains(names), "message {message:?} does not name {names:?}");
        }
        other => panic!("expected a PolicyFile error naming {names}, got {other:?}"),
    }
    assert_eq!(export(), before, "a refused import changed the lab");
}

fn deep(task: DeepTask) -> DeepLab {
    let mut lab = DeepLab::new(DeepLabConfig { task, ..DeepLabConfig::default() }).unwrap();
    lab.advance(5, Mode::Train).unwrap();
    lab
}

#[test]
fn a_null_or_overflow_among_the_actors_params_is_refused() {
    let mut lab = deep(DeepTask::Pendulum);
    let good = lab.export_json();
    let cases = [
        ("/data/net/layers/0/weight/0", Value::Null, "data.net.layers[0].weight[0] is null"),
        ("/data/net/layers/1/bias/2", Value::Null, "data.net.layers[1].bias[2] is null"),
        ("/data/net/layers/0/weight/3", serde_json::json!(1e39), "layers[0].weight[3] is inf"),
        ("/data/net/layers/0/inputs", serde_json::json!(u64::MAX), "layers[0] is"),
    ];
    for (pointer, with, names) in cases {
        let bad = corrupt(&good, pointer, with);
        let export = lab.export_json();
        refused(|| export.clone(), |json| lab.import_json(json), &bad, names);
        assert_eq!(lab.export_json(), good);
    }
    lab.import_json(&good).unwrap();
}

#[test]
fn a_null_in_the_q_network_is_refused() {
    let mut lab = deep(DeepTask::Cartpole);
    let good = lab.export_json();
    let bad = corrupt(&good, "/data/layers/0/bias/1", Value::Null);
    refused(|| good.clone(), |json| lab.import_json(json), &bad, "data.layers[0].bias[1] is null");
    assert_eq!(lab.export_json(), good);
}

#[test]
fn a_null_in_a_q_table_is_refused() {
    let mut maze = MazeLab::new(MazeLabConfig::default()).unwrap();
    let good = maze.export_json();
    let bad = corrupt(&good, "/data/values/5", Value::Null);
    refused(|| good.clone(), |json| maze.import_json(json), &bad, "data.values[5] is null");
    assert_eq!(maze.export_json(), good);

    let mut light = LightSnakeLab::new(LightSnakeLabConfig::default()).unwrap();
    let good = light.export_json();
    let bad = corrupt(&good, "/data/values/0", Value::Null);
    refused(|| good.clone(), |json| light.import_json(json), &bad, "data.values[0] is null");
    assert_eq!(light.export_json(), good);
}

#[test]
fn sizes_in_a_file_whose_product_overflows_are_refused_not_a_panic() {
    // Found by the fuzzer (tests/fuzz_inputs.rs): `states × actions` and an actor's `2 × actions`
    // computed from a file's numbers overflowed `usize`, a panic (in wasm: the instance dies).
    let mut maze = MazeLab::new(MazeLabConfig::default()).unwrap();
    let good = maze.export_json();
    let bad = corrupt(&good, "/data/states", serde_json::json!(u64::MAX));
    let err = maze.import_json(&bad).expect_err("an overflowing table is refused");
    assert!(
        matches!(&err, Error::ShapeMismatch { what: "q-table values", .. }),
        "wrong refusal: {err}"
    );
    assert_eq!(maze.export_json(), good);

    let mut lab = deep(DeepTask::Pendulum);
    let good = lab.export_json();
    let bad = corrupt(&good, "/data/actions", serde_json::json!(u64::MAX - 1));
    refused(|| good.clone(), |json| lab.import_json(json), &bad, "more than memory holds");
    assert_eq!(lab.export_json(), good);
}

#[test]
fn a_huge_layer_of_the_wrong_shape_is_refused_before_it_is_read() {
    // A 40 MB file whose first layer holds 20 million zeros: read whole, its numbers alone were
    // over a gigabyte as JSON values before the wrong length was noticed.
    let mut lab = deep(DeepTask::Pendulum);
    let good = lab.export_json();
    let weights = format!("[{}0]", "0,".repeat(20_000_000));
    let start = good.find("\"weight\": [").expect("a weight array") + "\"weight\": ".len();
    let end = start + good[start..].find(']').unwrap() + 1;
    let bad = format!("{}{weights}{}", &good[..start], &good[end..]);
    assert!(bad.len() > 40_000_000);
    let shape = format!(
        "{:?}",
        serde_json::from_str::<Value>(&good).unwrap()["shape"]
            .as_array()
            .unwrap()
            .iter()
            .map(|v| v.as_u64().unwrap())
            .collect::<Vec<_>>()
    );
    refused(
        || good.clone(),
        |json| lab.import_json(json),
        &bad,
        &format!("a policy of shape {shape} holds at most"),
    );
    let err = lab.import_json(&bad).unwrap_err().to_string();
    assert!(err.contains("data.net.layers[0].weight["), "{err}");
    // A file of the right shape still loads.
    lab.import_json(&good).unwrap();
}

#[test]
fn a_crossq_actor_file_loads_into_a_crossq_lab_and_not_into_a_sac_lab() {
    let crossq = || {
        let config =
            DeepLabConfig { algo: Some(Algo::CrossQ), seed: 1, ..DeepLabConfig::default() };
        let mut lab = DeepLab::new(config).unwrap();
        lab.advance(5, Mode::Train).unwrap();
        lab
    };
    let (saved, mut other) = (crossq(), deep(DeepTask::Pendulum));
    let mut fresh = DeepLab::new(DeepLabConfig { seed: 2, ..saved.config().clone() }).unwrap();
    let file = saved.export_json();
    assert_ne!(fresh.export_json(), file);
    fresh.import_json(&file).unwrap();
    assert_eq!(fresh.export_json(), file, "a CrossQ lab loads its learner's file");
    // Actors of the same shape, but each lab loads only its own learner's files.
    let sac_file = other.export_json();
    let own = fresh.export_json();
    refused(|| own.clone(), |json| fresh.import_json(json), &sac_file, "sac-actor");
    assert_eq!(fresh.export_json(), own);
    refused(|| sac_file.clone(), |json| other.import_json(json), &file, "crossq-actor");
    assert_eq!(other.export_json(), sac_file);
}
