//! DQN on CartPole-v1: trains for `steps` environment steps, printing the 100-episode mean of
//! the training returns as it goes, then evaluates the greedy policy on 100 episodes.
//! `cargo run --release --example dqn_cartpole -- [preset] [steps] [seed]`, preset `cartpole`
//! (RL Zoo's tuned settings, the default), `browser` (the same, training every 4 steps; the
//! lab's default) or `cleanrl` (CleanRL's `dqn.py` defaults, meant for 500,000 steps).

use std::time::Instant;

use snakelab::agent::Mode;
use snakelab::lab::deep::{DeepLab, DeepLabConfig, DeepTask};

fn main() -> snakelab::Result<()> {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let preset = args.first().cloned().unwrap_or_else(|| "cartpole".into());
    let steps: u64 = args.get(1).and_then(|s| s.parse().ok()).unwrap_or(50_000);
    let seed: u64 = args.get(2).and_then(|s| s.parse().ok()).unwrap_or(0);
    let mut lab = DeepLab::new(DeepLabConfig {
        task: DeepTask::Cartpole,
        preset: Some(preset.clone()),
        seed,
        ..DeepLabConfig::default()
    })?;
    let untrained = mean(&lab.evaluate(100, 1_000_000)?);
    let start = Instant::now();
    let mut first_195: Option<(u64, usize)> = None;
    let mut best_mean100 = f64::NEG_INFINITY;
    while lab.total_steps() < steps {
        lab.advance(5_000, Mode::Train)?;
        let returns: Vec<f64> = lab.history().iter().map(|e| e.total_reward).collect();
        // The rolling 100-episode mean after each episode, to find where it first reaches 195.
        for end in 100..=returns.len() {
            let m = mean(&returns[end - 100..end]);
            best_mean100 = best_mean100.max(m);
            if m >= 195.0 && first_195.is_none() {
                first_195 = Some((lab.history()[end - 1].end_step, end));
            }
        }
        let last100 = &returns[returns.len().saturating_sub(100)..];
        println!(
            "{{\"steps\":{},\"episodes\":{},\"train_mean_last_100\":{:.1},\"epsilon\":{:.3},\"updates\":{},\"wall_s\":{:.1}}}",
            lab.total_steps(),
            returns.len(),
            mean(last100),
            lab.learner_stats().epsilon.unwrap_or(0.0),
            lab.learner_stats().updates,
            start.elapsed().as_secs_f64()
        );
    }
    let greedy = mean(&lab.evaluate(100, 1_000_000)?);
    println!(
        "{{\"result\":\"dqn_cartpole\",\"preset\":\"{preset}\",\"seed\":{seed},\"steps\":{},\"untrained_greedy_mean_100\":{untrained:.1},\"greedy_mean_100\":{greedy:.1},\"best_train_mean_100\":{best_mean100:.1},\"train_mean_100_first_reached_195\":{},\"wall_s\":{:.1}}}",
        lab.total_steps(),
        first_195.map_or("null".into(), |(step, episode)| format!(
            "{{\"step\":{step},\"episode\":{episode}}}"
        )),
        start.elapsed().as_secs_f64()
    );
    Ok(())
}

fn mean(xs: &[f64]) -> f64 {
    if xs.is_empty() { f64::NAN } else { xs.iter().sum::<f64>() / xs.len() as f64 }
}
