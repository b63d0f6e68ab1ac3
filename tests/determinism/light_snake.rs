//! A seeded light-snake run (three learning trials in the empty arena, then ten greedy decisions
//! among pegs) gives the same trajectory, table and trial records natively and in wasm.

use snakelab::agent::Mode;
use snakelab::lab::light_snake::{LightSnakeLab, LightSnakeLabConfig};

/// FNV-1a over the bits of every pose value.
fn hash(h: &mut u64, pose: &[f32]) {
    for v in pose {
        for b in v.to_bits().to_le_bytes() {
            *h ^= b as u64;
            *h = h.wrapping_mul(0x100_0000_01b3);
        }
    }
}

#[cfg_attr(target_arch = "wasm32", wasm_bindgen_test::wasm_bindgen_test)]
#[cfg_attr(not(target_arch = "wasm32"), test)]
fn light_snake_trajectory_matches_golden() {
    let mut lab =
        LightSnakeLab::new(LightSnakeLabConfig { seed: 21, ..LightSnakeLabConfig::default() })
            .expect("lab");
    let mut h = 0xcbf2_9ce4_8422_2325u64;
    let mut lines = Vec::new();
    while lab.history().len() < 3 {
        lab.advance_decisions(1, Mode::Train).expect("train");
        hash(&mut h, &lab.pose());
    }
    lab.apply_in_pegs();
    for _ in 0..10 {
        lab.advance_decisions(1, Mode::Greedy).expect("watch");
        hash(&mut h, &lab.pose());
    }
    for t in lab.history() {
        lines.push(format!(
            "{} {} {} {} {:016x} {}",
            t.trial,
            t.mode,
            t.decisions,
            t.total_reward,
            t.seconds.to_bits(),
            t.end
        ));
    }
    let pose: Vec<String> = lab.pose().iter().map(|v| format!("{:08x}", v.to_bits())).collect();
    let table: Vec<String> =
        lab.table().values.iter().map(|v| format!("{:016x}", v.to_bits())).collect();
    let actual = format!(
        "{}\nhash {h:016x}\npose {}\ntable {}\n",
        lines.join("\n"),
        pose.join(" "),
        table.join(" ")
    );
    super::golden::check(
        "light_snake_seed21.txt",
        include_str!("../fixtures/light_snake_seed21.txt"),
        &actual,
    );
}
