//! The figures: each one's lab, config, budget and checkpoint evaluation, as its single-run
//! figure had them, and the protocol that trains one run and evaluates it.

use serde_json::{Value, json};
use snakelab::Result;
use snakelab::env::snake::{Features, MapConfig, MapEnv, SnakeConfig};
use snakelab::lab::deep::DeepLab;
use snakelab::lab::experiment::{Checkpoint, Goal, Threshold};
use snakelab::lab::light_snake::{Evaluation, LightSnakeLab, evaluate};
use snakelab::lab::maze::MazeLab;
use snakelab::lab::snake_game::rollout::play_games;
use snakelab::lab::snake_game::{AgentKind, LearnerKind, SnakeGameLab, SnakeGameLabConfig};
use snakelab::lab::{Lab, LabKind};

use crate::bad;

/// A figure: its lab and config, what a checkpoint evaluates, the level it should reach, and
/// the protocol that trains one run and evaluates it.
pub struct Figure {
    pub name: &'static str,
    pub lab: LabKind,
    /// The lab's config as the runs are built from it (without the seed).
    pub config: Value,
    /// What a checkpoint's value is, and when checkpoints are taken.
    pub evaluation: &'static str,
    pub threshold: Threshold,
    /// What reaching the threshold means.
    pub goal: &'static str,
    /// The training budget, as the single-run figure had it.
    pub budget: &'static str,
    /// The single-run figure this replaces.
    pub single_run: &'static str,
    pub run: fn(&Value, u64) -> Result<Vec<Checkpoint>>,
}

pub fn figure(name: &str) -> Result<Figure> {
    Ok(match name {
        "maze" => Figure {
            name: "maze",
            lab: LabKind::Maze,
            config: json!({
                "env": {"encoding": "position"},
                "learning": {"learning_rate": 0.2, "epsilon": {"start": 1.0, "decay": 0.9, "min": 0.0}},
            }),
            evaluation: "greedy actions to the goal (the time limit when it does not arrive), after every training episode",
            threshold: Threshold { value: 30.0, goal: Goal::AtMost },
            goal: "episodes until the greedy policy takes a shortest route (30 actions, 25 cell moves)",
            budget: "200 training episodes",
            single_run: "README: \"with it [position states] Q-learning finds a shortest route\" (tests/maze_learning.rs, seeds 0-2, 200 episodes)",
            run: maze_run,
        },
        "light-snake" => Figure {
            name: "light-snake",
            lab: LabKind::LightSnake,
            config: json!({}),
            evaluation: "starts (of 5, seeds 100-104) from which the greedy table circles the light for 120 s (tip 0.15-1.0 m from it, light on the right >= 95 % of decisions), after every 5 trials",
            threshold: Threshold { value: 4.0, goal: Goal::AtLeast },
            goal: "trials until the greedy table circles from at least 4 of the 5 starts",
            budget: "50 trials of \"circle the light\" (alpha 0.2, gamma 0.5, epsilon 0.1, 50 s trials)",
            single_run: "tests/light_snake_learning.rs: seed 1's table circles from at least 4 of 5 starts after 50 trials (the test's bar)",
            run: light_snake_run,
        },
        "pendulum" => Figure {
            name: "pendulum",
            lab: LabKind::Deep,
            config: json!({"task": "pendulum", "preset": "browser"}),
            evaluation: "mean return of 10 greedy episodes (seeds 1,000,000 on), every 1,000 steps",
            threshold: Threshold { value: -250.0, goal: Goal::AtLeast },
            goal: "steps until the greedy mean return is at least -250",
            budget: "15,000 steps, SAC (64, 64) (the lab's default, `browser`)",
            single_run: "BENCHMARKS.md Learning runs: `sac_pendulum -- browser 15000 0`: -141.5, >= -250 from 3,000 steps",
            run: pendulum_run,
        },
        "snake-dqn" => Figure {
            name: "snake-dqn",
            lab: LabKind::SnakeGame,
            config: serde_json::to_value(snake_config()).map_err(|e| bad("config", e))?,
            evaluation: "greedy mean length over the leaderboard's 1000 games (8x8, game seeds 0-999), every 20,000 steps",
            threshold: Threshold { value: 24.44, goal: Goal::AtLeast },
            goal: "steps until the greedy mean length passes chuyangliu's DQN record (24.44)",
            budget: "100,000 DQN training steps on `safe-moves`, 8x8, the lab's DQN defaults",
            single_run: "README/BENCHMARKS.md: mean length 47-49 after 100,000 steps (seeds 0 and 1: 47.08, 47.50)",
            run: snake_dqn_run,
        },
        "crawler" => Figure {
            config: json!({"task": "crawler", "crawler": {"reward": "forward"}}),
            budget: "15,000 steps, SAC preset `crawler` (the page's `browser`, 4-step returns), forward reward",
            single_run: "BENCHMARKS.md: `crawler_gait -- 0-9 15000 crawler`: median 10,200 steps, one seed without a gait; README: a gait after about 15 s in the page",
            ..crawler_figure("crawler")
        },
        "crawler-crossq" => Figure {
            config: json!({"task": "crawler", "algo": "crossq", "crawler": {"reward": "forward"}}),
            budget: "15,000 steps, CrossQ preset `crawler` (actor (64, 64), critics (256, 256) with batch renormalisation, policy delay 3; SAC's `crawler` replay, warm-up, discount and 4-step returns), forward reward",
            single_run: "none: the `crawler` figure's protocol and seeds with CrossQ for SAC (issue 27 item 3)",
            ..crawler_figure("crawler-crossq")
        },
        other => {
            return Err(bad(
                "FIGURE",
                format!(
                    "unknown figure {other}: maze, light-snake, pendulum, snake-dqn, crawler or crawler-crossq"
                ),
            ));
        }
    })
}

/// The crawler figures' protocol (the learner and its budget are the figure's own).
fn crawler_figure(name: &'static str) -> Figure {
    Figure {
        name,
        lab: LabKind::Deep,
        config: Value::Null,
        evaluation: "the shortest of the last three greedy 100-step traces (0 before the third), after every third finished training episode; the run stops when it reaches 15 m",
        threshold: Threshold { value: 15.0, goal: Goal::AtLeast },
        goal: "steps to a stable forward gait (three traces in a row >= 15 m)",
        budget: "",
        single_run: "",
        run: crawler_run,
    }
}

/// The lab for one run, built as the experiment core builds its runs.
fn build<L: Lab>(config: &Value, seed: u64) -> Result<L> {
    L::from_config_json(&config.to_string(), seed)
}

/// Trains `lab` until it has finished `records` records, one learner step at a time so that no
/// step of the next record is taken.
fn train_to_record(lab: &mut dyn Lab, records: usize) -> Result<u64> {
    let mut steps = 0;
    while lab.record_count() < records {
        steps += lab.advance(1)? as u64;
    }
    Ok(steps)
}

fn maze_run(config: &Value, seed: u64) -> Result<Vec<Checkpoint>> {
    let mut lab: MazeLab = build(config, seed)?;
    let limit = lab.config().max_steps as f64;
    let greedy = |lab: &MazeLab| -> Result<f64> {
        Ok(lab.greedy_steps_to_goal()?.map_or(limit, |s| s as f64))
    };
    let mut out = vec![Checkpoint { steps: 0, records: 0, value: greedy(&lab)? }];
    let mut steps = 0;
    for episode in 1..=200 {
        steps += train_to_record(&mut lab, episode)?;
        out.push(Checkpoint { steps, records: episode, value: greedy(&lab)? });
    }
    Ok(out)
}

/// tests/light_snake_learning.rs's test of circling: the whole 120 s, the head's tip in the
/// band, the light on the right.
fn circles(e: &Evaluation) -> bool {
    e.end == "time-limit"
        && e.min_distance >= 0.15
        && e.max_distance <= 1.0
        && e.light_right_fraction >= 0.95
}

fn light_snake_run(config: &Value, seed: u64) -> Result<Vec<Checkpoint>> {
    let mut lab: LightSnakeLab = build(config, seed)?;
    let circling = |lab: &LightSnakeLab| -> Result<f64> {
        let env = lab.env().config();
        let mut n = 0;
        for start in 100..105 {
            n += circles(&evaluate(env, lab.agent(), 120.0, start)?) as usize;
        }
        Ok(n as f64)
    };
    let mut out = vec![Checkpoint { steps: 0, records: 0, value: circling(&lab)? }];
    let mut steps = 0;
    for trials in (5..=50).step_by(5) {
        steps += train_to_record(&mut lab, trials)?;
        out.push(Checkpoint { steps, records: trials, value: circling(&lab)? });
    }
    Ok(out)
}

fn pendulum_run(config: &Value, seed: u64) -> Result<Vec<Checkpoint>> {
    let mut lab: DeepLab = build(config, seed)?;
    let greedy = |lab: &mut DeepLab| -> Result<f64> {
        let returns = lab.evaluate(10, 1_000_000)?;
        Ok(returns.iter().sum::<f64>() / returns.len() as f64)
    };
    let mut out = vec![Checkpoint { steps: 0, records: 0, value: greedy(&mut lab)? }];
    while lab.total_steps() < 15_000 {
        Lab::advance(&mut lab, 1_000)?;
        let value = greedy(&mut lab)?;
        out.push(Checkpoint { steps: lab.total_steps(), records: lab.history().len(), value });
    }
    Ok(out)
}

/// The Snake lab as `snake_dqn_curve` trains it: DQN alone on 8×8, each move's outlook, no
/// in-lab evaluations.
fn snake_config() -> SnakeGameLabConfig {
    SnakeGameLabConfig {
        map: MapConfig::Board(SnakeConfig::square(8)),
        racers: vec![AgentKind::Learner(LearnerKind::Dqn)],
        dqn_features: Features::SafeMoves,
        eval_every: 0,
        ..SnakeGameLabConfig::default()
    }
}

fn snake_dqn_run(config: &Value, seed: u64) -> Result<Vec<Checkpoint>> {
    let mut lab: SnakeGameLab = build(config, seed)?;
    let mut map_env = MapEnv::new(&lab.config().map, 0)?;
    let mut greedy = |lab: &SnakeGameLab| -> Result<f64> {
        let mut policy = lab.learner(LearnerKind::Dqn)?.greedy_policy();
        let games = play_games(&mut map_env, policy.as_mut(), 1000, 0)?;
        Ok(games.iter().map(|g| g.length as f64).sum::<f64>() / games.len() as f64)
    };
    let mut out = vec![Checkpoint { steps: 0, records: 0, value: greedy(&lab)? }];
    let mut steps = 0;
    while steps < 100_000 {
        steps += Lab::advance(&mut lab, 20_000)? as u64;
        let value = greedy(&lab)?;
        out.push(Checkpoint { steps, records: Lab::record_count(&lab), value });
    }
    Ok(out)
}

fn crawler_run(config: &Value, seed: u64) -> Result<Vec<Checkpoint>> {
    let mut lab: DeepLab = build(config, seed)?;
    let (mut out, mut traces) = (Vec::new(), Vec::new());
    while lab.total_steps() < 15_000 {
        let room = (15_000 - lab.total_steps()) as usize;
        lab.advance_to_episode_end(room)?;
        if !lab.at_episode_boundary() || !lab.history().len().is_multiple_of(3) {
            continue;
        }
        traces.push(lab.crawler_trace(100)?.distance);
        let last3 = &traces[traces.len().saturating_sub(3)..];
        let value = if last3.len() == 3 {
            last3.iter().copied().fold(f64::INFINITY, f64::min)
        } else {
            0.0
        };
        out.push(Checkpoint { steps: lab.total_steps(), records: lab.history().len(), value });
        if value >= 15.0 {
            break;
        }
    }
    Ok(out)
}
