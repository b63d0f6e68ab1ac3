//! SAC on Pendulum-v1 for 15,000 steps, evaluating the greedy policy on 10 episodes every 1,000
//! steps. `cargo run --release --example sac_pendulum -- [preset] [steps] [seed]`, preset one of
//! `pendulum` (RL Zoo's: SB3 defaults with lr 1e-3, (256, 256); the default), `browser` (the
//! same with (64, 64)), `sb3`, `paper`.

use std::time::Instant;

use snakelab::agent::Mode;
use snakelab::lab::deep::{DeepLab, DeepLabConfig, DeepTask};

fn main() -> snakelab::Result<()> {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let preset = args.first().cloned().unwrap_or_else(|| "pendulum".into());
    let steps: usize = args.get(1).and_then(|s| s.parse().ok()).unwrap_or(15_000);
    let seed: u64 = args.get(2).and_then(|s| s.parse().ok()).unwrap_or(0);
    let config = DeepLabConfig {
        task: DeepTask::Pendulum,
        preset: Some(preset.clone()),
        seed,
        ..DeepLabConfig::default()
    };
    let mut lab = DeepLab::new(config)?;
    let untrained = mean(&lab.evaluate(10, 1_000_000)?);
    println!(
        "{{\"preset\":\"{preset}\",\"seed\":{seed},\"steps\":0,\"eval_mean\":{untrained:.1}}}"
    );
    let start = Instant::now();
    let mut best = f64::NEG_INFINITY;
    let mut first_pass = None;
    while (lab.total_steps() as usize) < steps {
        lab.advance(1_000, Mode::Train)?;
        let eval = mean(&lab.evaluate(10, 1_000_000)?);
        best = best.max(eval);
        if eval >= -250.0 && first_pass.is_none() {
            first_pass = Some(lab.total_steps());
        }
        let s = lab.learner_stats();
        println!(
            "{{\"steps\":{},\"eval_mean\":{eval:.1},\"recent_train_mean\":{:.1},\"updates\":{},\"alpha\":{:.4},\"critic_loss\":{:.3},\"wall_s\":{:.1}}}",
            lab.total_steps(),
            lab.advance(0, Mode::Train)?.recent_mean.unwrap_or(f64::NAN),
            s.updates,
            s.alpha.unwrap_or(0.0),
            s.loss,
            start.elapsed().as_secs_f64()
        );
    }
    let last = mean(&lab.evaluate(10, 1_000_000)?);
    println!(
        "{{\"result\":\"sac_pendulum\",\"preset\":\"{preset}\",\"seed\":{seed},\"steps\":{},\"untrained_eval_mean\":{untrained:.1},\"final_eval_mean\":{last:.1},\"best_eval_mean\":{best:.1},\"first_step_at_or_above_-250\":{},\"wall_s\":{:.1}}}",
        lab.total_steps(),
        first_pass.map_or("null".to_string(), |s| s.to_string()),
        start.elapsed().as_secs_f64()
    );
    Ok(())
}

fn mean(xs: &[f64]) -> f64 {
    xs.iter().sum::<f64>() / xs.len() as f64
}
