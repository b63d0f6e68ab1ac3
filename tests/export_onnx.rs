//! The ONNX exports load in onnxruntime and give Rust's outputs within 1e-5 on the 1,000
//! observations each policy saw last. onnxruntime is Python's (PyPI): scripts/test.sh installs
//! it into a cached venv and points `SNAKELAB_ONNX_PYTHON` at its interpreter (and runs this test
//! on its own, so its plain `cargo test` leaves it out by name). Without that variable the test
//! fails rather than passing unrun; `SNAKELAB_SKIP_ONNX=1` skips it on purpose, saying so.

mod export_policies;

use std::process::Command;

use snakelab::export::neural::Head;
use snakelab::export::onnx;

fn floats(values: impl Iterator<Item = f32>) -> Vec<u8> {
    values.flat_map(f32::to_le_bytes).collect()
}

#[test]
fn onnx_models_run_in_onnxruntime_as_in_rust() {
    if std::env::var("SNAKELAB_SKIP_ONNX").is_ok_and(|v| v == "1") {
        eprintln!("SKIPPED by SNAKELAB_SKIP_ONNX=1: the ONNX exports are not run in onnxruntime");
        return;
    }
    let python = std::env::var("SNAKELAB_ONNX_PYTHON").expect(
        "SNAKELAB_ONNX_PYTHON is not set: point it at a python with onnxruntime \
         (scripts/onnx-venv.sh makes one; scripts/test.sh does both), or set SNAKELAB_SKIP_ONNX=1 \
         to skip this test on purpose",
    );
    let dir = std::env::temp_dir().join(format!("snakelab-onnx-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let mut manifest = Vec::new();
    for case in export_policies::all() {
        let policy = &case.policy;
        let model = onnx::model(policy);
        assert!(model.len() > 4 * policy.parameters(), "{}: the weights must be inside", case.name);
        // Rust's outputs: the lab's own greedy action where it gives one (SAC), else the network.
        let outputs: Vec<Vec<f32>> = match (&policy.head, &case.lab_actions) {
            (Head::Squashed { .. }, Some(actions)) => actions.clone(),
            (Head::Squashed { .. }, None) => {
                case.observations.iter().map(|o| policy.act(o).unwrap()).collect()
            }
            (Head::Argmax, _) => {
                case.observations.iter().map(|o| policy.outputs(o).unwrap()).collect()
            }
        };
        std::fs::write(dir.join(format!("{}.onnx", case.name)), &model).unwrap();
        std::fs::write(
            dir.join(format!("{}.obs", case.name)),
            floats(case.observations.iter().flatten().copied()),
        )
        .unwrap();
        std::fs::write(
            dir.join(format!("{}.out", case.name)),
            floats(outputs.iter().flatten().copied()),
        )
        .unwrap();
        manifest.push(serde_json::json!({
            "name": case.name,
            "count": case.observations.len(),
            "inputs": policy.inputs(),
            "outputs": outputs[0].len(),
            "head": if policy.head == Head::Argmax { "argmax" } else { "squashed" },
        }));
    }
    std::fs::write(dir.join("manifest.json"), serde_json::to_string(&manifest).unwrap()).unwrap();
    let script = concat!(env!("CARGO_MANIFEST_DIR"), "/scripts/onnx_check.py");
    let out = Command::new(&python).arg(script).arg(&dir).output().expect("the venv's python");
    println!("{}", String::from_utf8_lossy(&out.stdout));
    assert!(
        out.status.success(),
        "onnxruntime check failed:\n{}",
        String::from_utf8_lossy(&out.stderr)
    );
}
