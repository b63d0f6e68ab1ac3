//! Sizes that multiply (replay × observation, batch × layers, layers × widths, episodes × steps)
//! are refused from the config before anything is allocated, with a typed error: the cases that
//! trapped a wasm instance (a 32-bit `usize` wrapping, or memory running out halfway through a
//! step) and one that asked for 36 GB at construction.

use snakelab::agent::dqn::DqnConfig;
use snakelab::agent::sac::SacConfig;
use snakelab::codesign::CodesignConfig;
use snakelab::codesign::job::DesignJob;
use snakelab::env::serpent::SerpentConfig;
use snakelab::lab::deep::{DeepLab, DeepLabConfig, DeepTask};
use snakelab::lab::snake_game::{SnakeGameLab, SnakeGameLabConfig};
use snakelab::memory::MEMORY_LIMIT;
use snakelab::{CodesignRun, Error};

fn pendulum(sac: SacConfig) -> Result<DeepLab, Error> {
    DeepLab::new(DeepLabConfig { task: DeepTask::Pendulum, sac: Some(sac), ..Default::default() })
}

fn cartpole(dqn: DqnConfig) -> Result<DeepLab, Error> {
    DeepLab::new(DeepLabConfig { task: DeepTask::Cartpole, dqn: Some(dqn), ..Default::default() })
}

fn too_large(result: Result<impl Sized, Error>) -> String {
    match result {
        Err(e @ Error::TooLarge { .. }) => e.to_string(),
        Err(other) => panic!("expected Error::TooLarge, got {other}"),
        Ok(_) => panic!("expected Error::TooLarge, the config was accepted"),
    }
}

#[test]
fn the_limit_is_stated_per_target() {
    assert_eq!(MEMORY_LIMIT, 8 << 30, "native labs may have 8 GiB");
}

#[test]
fn a_replay_buffer_of_a_billion_transitions_is_refused_with_its_size() {
    let sac = SacConfig { buffer_size: 1_000_000_000, ..SacConfig::default() };
    let message = too_large(pendulum(sac));
    assert_eq!(
        message,
        "replay buffer of 1000000000 × 3 observations needs 36.0 GB, over the 8 GiB limit"
    );
}

#[test]
fn replay_sizes_that_wrap_a_32_bit_usize_are_refused() {
    // 1,431,655,766 × 3 and 1,073,741,824 × 4 observations pass 2³² floats.
    assert!(1_431_655_766 * 3 > u64::from(u32::MAX));
    assert!(1_073_741_824 * 4 > u64::from(u32::MAX));
    let sac = SacConfig { buffer_size: 1_431_655_766, ..SacConfig::default() };
    assert!(too_large(pendulum(sac)).starts_with("replay buffer of 1431655766 × 3"));
    let dqn = DqnConfig { buffer_size: 1_073_741_824, ..DqnConfig::default() };
    assert!(too_large(cartpole(dqn)).starts_with("replay buffer of 1073741824 × 4"));
    let huge = SacConfig { buffer_size: usize::MAX, ..SacConfig::default() };
    // The lab names the field by its path in the lab's config.
    let err = pendulum(huge).expect_err("refused");
    assert!(
        matches!(&err, Error::InvalidConfig { field, .. } if field == "sac.buffer_size"),
        "{err}"
    );
}

#[test]
fn a_batch_of_a_million_is_refused() {
    let sac = SacConfig { buffer_size: 1_000_000, batch_size: 1_000_000, ..SacConfig::default() };
    assert!(too_large(pendulum(sac)).starts_with("a batch of 1000000 transitions"));
}

#[test]
fn forty_hidden_layers_of_4096_are_refused() {
    let sac = SacConfig { hidden: vec![4096; 40], ..SacConfig::default() };
    assert!(too_large(pendulum(sac)).starts_with("SAC 5 networks with hidden layers"));
    let dqn = DqnConfig { hidden: vec![4096; 40], ..DqnConfig::default() };
    assert!(too_large(cartpole(dqn)).starts_with("DQN 2 networks"));
}

#[test]
fn the_snake_games_dqn_is_held_to_the_limit() {
    let mut config: SnakeGameLabConfig = serde_json::from_str(r#"{"racers": ["dqn"]}"#).unwrap();
    config.dqn.buffer_size = 1_000_000_000;
    too_large(SnakeGameLab::new(config));
}

#[test]
fn a_population_buffer_that_wraps_is_refused() {
    let mut config = CodesignConfig::default();
    config.sac.buffer_size = 153_391_690;
    too_large(CodesignRun::new(config));
}

#[test]
fn a_design_job_of_six_million_episodes_is_refused() {
    let mut sac = CodesignConfig::default_sac();
    sac.hidden = vec![16];
    let config = CodesignConfig {
        env: SerpentConfig { episode_steps: 700, ..SerpentConfig::default() },
        sac,
        ..CodesignConfig::default()
    };
    let mut run = CodesignRun::new(config).unwrap();
    let mut spec = run.next_jobs().unwrap().remove(0);
    spec.episodes = 6_135_668;
    too_large(DesignJob::new(&spec));
    spec.episodes = usize::MAX;
    assert!(
        matches!(DesignJob::new(&spec), Err(Error::InvalidConfig { field, .. }) if field == "episodes")
    );
}

#[test]
fn a_q_table_over_the_limit_is_refused() {
    use snakelab::agent::q_table::QTable;
    too_large(QTable::new(1 << 40, 4, 0.0));
    assert!(matches!(QTable::new(usize::MAX, 4, 0.0), Err(Error::InvalidConfig { .. })));
    assert!(QTable::new(64 * 64, 4, 0.0).is_ok());
}

#[test]
fn a_run_whose_jobs_would_not_fit_is_refused_at_construction() {
    let config = CodesignConfig {
        episodes: 1_000_000,
        env: SerpentConfig { episode_steps: 1_000_000, ..SerpentConfig::default() },
        ..CodesignConfig::default()
    };
    assert!(too_large(CodesignRun::new(config)).starts_with("replay buffer of 1000000000000 ×"));
}
