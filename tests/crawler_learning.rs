//! SAC with the crawler's browser preset, seeded, learns a forward gait within 8,000 steps: its
//! greedy 200-step run travels over 8 m (the full gait, ~12,000 steps on, does 50–70 m), where
//! the same lab's untrained greedy run and random joint rates on the same seeds wander by a
//! metre or two.

use snakelab::agent::Mode;
use snakelab::env::crawler::{Crawler, CrawlerConfig, CrawlerReward, EPISODE_STEPS};
use snakelab::env::{Env, TimeLimit};
use snakelab::lab::deep::{DeepLab, DeepLabConfig, DeepTask};
use snakelab::rng::Rng;

fn forward() -> CrawlerConfig {
    CrawlerConfig { reward: CrawlerReward::Forward, ..CrawlerConfig::default() }
}

/// Forward return (= distance, m) of one 200-step episode of uniformly random joint rates.
fn random_return(seed: u64) -> f64 {
    let mut env = TimeLimit::new(Crawler::new(forward()).unwrap(), EPISODE_STEPS).unwrap();
    let mut rng = Rng::seed(seed);
    env.reset(Some(seed));
    let mut total = 0.0;
    loop {
        let action: Vec<f32> = (0..5).map(|_| rng.uniform_f32(-1.0, 1.0)).collect();
        let step = env.step(&action).unwrap();
        total += step.reward;
        if step.truncated || step.terminated {
            return total;
        }
    }
}

#[test]
fn sac_learns_to_crawl_forward_far_beyond_random_actions() {
    let seed = 0;
    let mut lab = DeepLab::new(DeepLabConfig {
        task: DeepTask::Crawler,
        crawler: forward(),
        seed,
        ..DeepLabConfig::default()
    })
    .unwrap();
    let before = lab.crawler_trace(EPISODE_STEPS).unwrap().distance;
    lab.advance(8_000, Mode::Train).unwrap();
    let trace = lab.crawler_trace(EPISODE_STEPS).unwrap();
    let random: Vec<f64> = (seed..seed + 3).map(random_return).collect();
    println!(
        "greedy distance untrained {before:.2} m, after 8,000 steps {:.2} m (return {:.2}); random {random:?}",
        trace.distance, trace.total_reward
    );
    assert!(random.iter().all(|r| r.abs() < 3.0), "random rates should not get far: {random:?}");
    assert!(before.abs() < 3.0, "the untrained greedy crawler should not get far: {before:.2} m");
    assert!(
        trace.distance > before + 5.0,
        "training moved the greedy crawler only from {before:.2} m to {:.2} m",
        trace.distance
    );
    assert!(trace.distance > 8.0, "SAC's greedy crawler travelled only {:.2} m", trace.distance);
    assert!(trace.total_reward > random.iter().cloned().fold(f64::MIN, f64::max) + 5.0);
}
