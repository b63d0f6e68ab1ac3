//! A student's agent runs through the labs' own runner, records and evaluation: a Rust learner
//! wrapped as a student (`StudentAgent` for `QLearning`) trains and is evaluated exactly as the
//! lab's own learner with the same seeds is.

use snakelab::agent::q_table::QLearning;
use snakelab::env::light_snake::{ACTIONS, STATES};
use snakelab::env::snake::STATE_COUNT;
use snakelab::lab::deep::{DeepLabConfig, DeepTask};
use snakelab::lab::light_snake::{LightSnakeLab, LightSnakeLabConfig};
use snakelab::lab::maze::{MazeLab, MazeLabConfig};
use snakelab::lab::snake_game::SnakeGameLabConfig;
use snakelab::lab::snake_learner::{LearnerOps, TabularLearner};
use snakelab::lab::student::StudentAgent;
use snakelab::lab::student::crawler::StudentCrawler;
use snakelab::lab::student::light_snake::StudentLightSnake;
use snakelab::lab::student::maze::StudentMaze;
use snakelab::lab::student::snake_game::StudentSnakeGame;
use snakelab::{Agent, Mode};

/// The lab's tabular learner as a student brings it: it explores and learns as `QLearning`, and
/// acts greedily as the lab's frozen evaluation policy does (first best action on ties, where
/// `QLearning` would draw from its own generator).
struct Tabular(QLearning);

impl Agent for Tabular {
    type Obs = usize;
    type Action = usize;
    fn act(&mut self, obs: &usize, explore: bool) -> snakelab::error::Result<usize> {
        if explore { self.0.act(obs, true) } else { Ok(self.0.table().argmax(*obs)) }
    }
    fn observe(
        &mut self,
        t: &snakelab::agent::Transition<'_, usize, usize>,
    ) -> snakelab::error::Result<()> {
        self.0.observe(t)
    }
    fn end_episode(&mut self) {
        self.0.end_episode()
    }
}

impl StudentAgent for Tabular {
    fn epsilon(&mut self) -> snakelab::error::Result<f64> {
        Ok(self.0.epsilon())
    }
}

#[test]
fn a_student_snake_agent_is_evaluated_on_the_labs_seeds_with_its_spread() {
    let config =
        SnakeGameLabConfig { seed: 5, eval_every: 20, eval_games: 10, ..Default::default() };
    let agent = QLearning::new(STATE_COUNT, 3, config.learning.clone(), config.seed).unwrap();
    let mut student = StudentSnakeGame::new(config.clone(), Tabular(agent)).unwrap();
    let mut own = TabularLearner::tabular(
        &config.map,
        config.learning.clone(),
        config.seed,
        config.eval_every,
        config.eval_games,
    )
    .unwrap();
    own.train_episodes(60).unwrap();
    // The student's curve starts from its untrained self, then follows the lab's schedule.
    while student.evaluations().len() < 4 {
        student.advance(1000).unwrap();
    }
    let evaluations = student.evaluations();
    assert_eq!(evaluations[0].episode, 0);
    assert_eq!(evaluations[0].steps_trained, 0);
    assert_eq!(&evaluations[1..], own.evaluations(), "same games, seeds and spread as the lab's");
    let records: Vec<_> = student.history().since(0).take(60).cloned().collect();
    let lab_records: Vec<_> = own.history().since(0).cloned().collect();
    assert_eq!(records, lab_records, "the same training episodes, recorded alike");
}

#[test]
fn a_student_maze_agent_trains_on_the_labs_maze_with_its_records() {
    let config = MazeLabConfig { seed: 3, ..Default::default() };
    let mut lab = MazeLab::new(config.clone()).unwrap();
    let agent = QLearning::new(
        lab.env().state_count(),
        config.env.moves.count(),
        config.learning.clone(),
        config.seed,
    )
    .unwrap();
    let mut student = StudentMaze::new(config, agent).unwrap();
    lab.advance(20_000, Mode::Train).unwrap();
    student.advance(20_000, false).unwrap();
    let records: Vec<_> = student.history().since(0).cloned().collect();
    let lab_records: Vec<_> = lab.history().since(0).cloned().collect();
    assert!(records.len() > 10, "only {} episodes", records.len());
    assert_eq!(records, lab_records);
    assert_eq!(student.trail_cells().count(), student.current().steps + 1);
}

#[test]
fn a_student_light_snake_agent_runs_the_labs_trials() {
    let config = LightSnakeLabConfig { seed: 2, trial_seconds: 10.0, ..Default::default() };
    let mut lab = LightSnakeLab::new(config.clone()).unwrap();
    let seed = config.seed ^ 0x9e37_79b9_7f4a_7c15; // the lab's learner's seed
    let agent = QLearning::new(STATES, ACTIONS, config.learning.clone(), seed).unwrap();
    let mut student = StudentLightSnake::new(config, agent).unwrap();
    lab.train_trials(3).unwrap();
    while student.history().len() < 3 {
        student.advance(student.steps_per_decision(), false).unwrap();
    }
    assert_eq!(student.history(), &lab.history()[..3]);
    let arena = student.config().env.arena;
    assert_eq!(student.graph(arena), lab.graph(arena));
}

/// A crawler gait that swings every joint one way, then the other.
struct Swing(usize);

impl Agent for Swing {
    type Obs = Vec<f32>;
    type Action = Vec<f32>;
    fn act(&mut self, obs: &Vec<f32>, _explore: bool) -> snakelab::error::Result<Vec<f32>> {
        self.0 += 1;
        let rate = if self.0 % 8 < 4 { 1.0 } else { -1.0 };
        Ok(vec![rate; obs.len().min(5)])
    }
    fn observe(
        &mut self,
        _: &snakelab::agent::Transition<'_, Vec<f32>, Vec<f32>>,
    ) -> snakelab::error::Result<()> {
        Ok(())
    }
}

impl StudentAgent for Swing {}

#[test]
fn a_student_crawler_trains_to_its_budget_then_is_watched() {
    let config =
        DeepLabConfig { task: DeepTask::Crawler, max_steps: Some(10), ..Default::default() };
    let mut student = StudentCrawler::new(config, 25, Swing(0)).unwrap();
    assert_eq!(student.advance(40, false).unwrap(), 25, "training stops at the budget");
    let ends: Vec<u64> = student.history().iter().map(|e| e.end_step).collect();
    assert_eq!(ends, [10, 20]);
    assert!(student.history().iter().all(|e| e.distance.is_some() && e.steps == 10));
    assert_eq!(student.advance(5, false).unwrap(), 5);
    assert!(student.watching() && student.total_steps() == 25);
    let trace = student.trace(6).unwrap();
    assert_eq!(
        (trace.steps, trace.path.len()),
        (6, 2 * 7),
        "the tail module at the start and after each step"
    );
}
