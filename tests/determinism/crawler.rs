//! A seeded SAC run on the crawler (three 200-step episodes, learning from step 200) gives the
//! same episode returns and distances, learner figures, greedy actions, final pose and Fig. 4
//! trace, bit for bit, natively and in wasm; and so does a CrossQ run of the same length.

use snakelab::agent::Mode;
use snakelab::agent::crossq::CrossQConfig;
use snakelab::agent::sac::SacConfig;
use snakelab::env::crawler::{CrawlerConfig, CrawlerReward};
use snakelab::lab::deep::{Algo, DeepLab, DeepLabConfig, DeepTask};

use super::learners::{bits32, summarize};

/// The golden run's lab, untrained.
pub fn golden_lab() -> DeepLab {
    let sac = SacConfig {
        hidden: vec![32, 32],
        batch_size: 64,
        learning_starts: 200,
        ..SacConfig::crawler()
    };
    let crawler = CrawlerConfig { reward: CrawlerReward::Forward, ..CrawlerConfig::default() };
    DeepLab::new(DeepLabConfig {
        task: DeepTask::Crawler,
        sac: Some(sac),
        crawler,
        seed: 9,
        ..DeepLabConfig::default()
    })
    .expect("lab")
}

/// Steps the golden run trains.
pub const GOLDEN_STEPS: usize = 600;

/// Checks the golden run's figures on `lab` after its training.
pub fn check_golden(lab: &mut DeepLab) {
    let text = figures(lab);
    super::golden::check(
        "crawler_sac_seed9.txt",
        include_str!("../fixtures/crawler_sac_seed9.txt"),
        &text,
    );
}

/// A trained crawler lab's figures as text: [`summarize`]'s, each episode's distance, the
/// final pose and a Fig. 4 trace of the greedy policy.
fn figures(lab: &mut DeepLab) -> String {
    let mut text = summarize(lab, &[vec![0.0; 5], vec![0.5, -0.5, 1.0, -1.0, 0.2]]);
    for e in lab.history() {
        text +=
            &format!("distance {} {:016x}\n", e.episode, e.distance.unwrap_or(f64::NAN).to_bits());
    }
    let pose = lab.crawler_pose().expect("pose");
    text += &format!("pose {}\n", pose.iter().map(|&v| bits32(v)).collect::<Vec<_>>().join(" "));
    let trace = lab.crawler_trace(20).expect("trace");
    text += &format!(
        "trace {} {:016x} {:016x}\n",
        trace.steps,
        trace.total_reward.to_bits(),
        trace.distance.to_bits()
    );
    text += &format!(
        "trace path {}\n",
        trace.path.iter().map(|&v| bits32(v)).collect::<Vec<_>>().join(" ")
    );
    text
}

#[cfg_attr(target_arch = "wasm32", wasm_bindgen_test::wasm_bindgen_test)]
#[cfg_attr(not(target_arch = "wasm32"), test)]
fn crawler_sac_run_matches_golden() {
    let mut lab = golden_lab();
    lab.advance(GOLDEN_STEPS, Mode::Train).expect("train");
    check_golden(&mut lab);
}

/// CrossQ's crawler preset at the golden run's sizes, with a renormalisation warm-up short
/// enough that the run's last 200 updates apply `r` and `d`.
#[cfg_attr(target_arch = "wasm32", wasm_bindgen_test::wasm_bindgen_test)]
#[cfg_attr(not(target_arch = "wasm32"), test)]
fn crawler_crossq_run_matches_golden() {
    let crossq = CrossQConfig {
        actor_hidden: vec![32, 32],
        critic_hidden: vec![64, 64],
        batch_size: 64,
        learning_starts: 200,
        renorm_warmup: 200,
        ..CrossQConfig::crawler()
    };
    let crawler = CrawlerConfig { reward: CrawlerReward::Forward, ..CrawlerConfig::default() };
    let mut lab = DeepLab::new(DeepLabConfig {
        task: DeepTask::Crawler,
        algo: Some(Algo::CrossQ),
        crossq: Some(crossq),
        crawler,
        seed: 9,
        ..DeepLabConfig::default()
    })
    .expect("lab");
    lab.advance(GOLDEN_STEPS, Mode::Train).expect("train");
    super::golden::check(
        "crawler_crossq_seed9.txt",
        include_str!("../fixtures/crawler_crossq_seed9.txt"),
        &figures(&mut lab),
    );
}
