//! Our CrossQ and SAC, native, measured the way `bench/sb3_side_by_side.py` measures
//! Stable-Baselines3 and sb3-contrib, one process per measurement. The side-by-side runs our
//! CrossQ through this example (written before CrossQ reached the Python package, whose deep
//! `Learner` now takes `algo: "crossq"`), and our SAC here too, beside its Python path, to show
//! what that path costs.
//!
//! ```text
//! cargo run --profile learning --example peer_crossq -- rate ENV LEARNER SEED WARM STEPS
//! cargo run --profile learning --example peer_crossq -- curve LEARNER SEED BUDGET
//! ```
//!
//! `rate`: trains `WARM` steps (past `learning_starts`), then times `STEPS` more; prints the
//! updates per wall second and per CPU second (this thread's, as the Python side's
//! `time.process_time`) of that window, acting included, as SB3's `learn` loop has it. `ENV` is
//! `pendulum` or `crawler` (the crawler at the lab's defaults, 200-step episodes).
//! `curve`: Pendulum-v1, greedy evaluation (10 episodes on a held-out copy) every 500 steps
//! until the mean return reaches −200 or `BUDGET` steps pass; prints the steps it took and the
//! evaluations. `LEARNER` is `crossq` (its `browser` preset, the defaults: critics (256, 256),
//! actor (64, 64); on the crawler its `crawler` preset) or `sac` (its `browser` / `crawler`
//! preset).

use std::time::Instant;

use snakelab::agent::crossq::{CrossQ, CrossQConfig};
use snakelab::agent::sac::{Sac, SacConfig};
use snakelab::agent::{Agent, Mode, Runner, run_episode};
use snakelab::env::Env;
use snakelab::env::TimeLimit;
use snakelab::env::crawler::{self, Crawler, CrawlerConfig};
use snakelab::env::pendulum::Pendulum;

/// The level the side-by-side counts steps to, and how often it evaluates.
const LEVEL: f64 = -200.0;
const EVAL_EVERY: usize = 500;

/// CrossQ's `crawler` preset on the crawler (the defaults' sizes with the SAC crawler preset's
/// replay, start, discount and 4-step returns), its `browser` preset (the defaults) elsewhere.
fn crossq_config(env: &str) -> CrossQConfig {
    if env == "crawler" { CrossQConfig::crawler() } else { CrossQConfig::default() }
}

fn sac_config(env: &str) -> SacConfig {
    if env == "crawler" { SacConfig::crawler() } else { SacConfig::browser() }
}

/// This thread's CPU time in seconds (Linux's `/proc/thread-self/schedstat`, nanoseconds on
/// the CPU), what the Python side's `time.process_time` measures: on a machine shared with
/// higher-priority builds, wall time mostly measures the others.
fn cpu_seconds() -> f64 {
    std::fs::read_to_string("/proc/thread-self/schedstat")
        .ok()
        .and_then(|s| s.split_whitespace().next().and_then(|ns| ns.parse::<f64>().ok()))
        .map_or(f64::NAN, |ns| ns * 1e-9)
}

/// Times `steps` training steps after `warm`; (updates in the window, wall and CPU seconds).
/// [`rate`] of `learner` (`crossq`, else SAC) built for `env` with `env_name`'s settings.
fn learner_rate<E>(
    mut env: E,
    env_name: &str,
    learner: &str,
    seed: u64,
    warm: usize,
    steps: usize,
) -> snakelab::Result<(u64, f64, f64)>
where
    E: Env<Obs = Vec<f32>, Action = Vec<f32>>,
{
    let (obs, act) = (env.observation_space(), env.action_space());
    if learner == "crossq" {
        let mut a = CrossQ::new(&obs, &act, crossq_config(env_name), seed)?;
        rate(&mut env, &mut a, seed, warm, steps, CrossQ::updates)
    } else {
        let mut a = Sac::new(&obs, &act, sac_config(env_name), seed)?;
        rate(&mut env, &mut a, seed, warm, steps, Sac::updates)
    }
}

fn rate<E, A>(
    env: &mut E,
    agent: &mut A,
    seed: u64,
    warm: usize,
    steps: usize,
    updates: impl Fn(&A) -> u64,
) -> snakelab::Result<(u64, f64, f64)>
where
    E: Env,
    A: Agent<Obs = E::Obs, Action = E::Action>,
{
    let mut runner = Runner::default();
    for step in 0..warm {
        runner.step(env, agent, Mode::Train, (step == 0).then_some(seed))?;
    }
    let before = updates(agent);
    let (start, cpu) = (Instant::now(), cpu_seconds());
    for _ in 0..steps {
        runner.step(env, agent, Mode::Train, None)?;
    }
    Ok((updates(agent) - before, start.elapsed().as_secs_f64(), cpu_seconds() - cpu))
}

/// Greedy evaluations made on the way: (steps trained, mean return).
type Evaluations = Vec<(usize, f64)>;

/// Steps until the greedy mean return on Pendulum reaches [`LEVEL`] (None within `budget`),
/// and the evaluations made on the way as (steps, mean return).
fn curve<A: Agent<Obs = Vec<f32>, Action = Vec<f32>>>(
    agent: &mut A,
    seed: u64,
    budget: usize,
) -> snakelab::Result<(Option<usize>, Evaluations)> {
    let mut env = Pendulum::v1(seed);
    let mut eval = Pendulum::v1(seed + 1);
    let mut runner = Runner::default();
    let mut evals = Vec::new();
    for step in 0..budget {
        runner.step(&mut env, agent, Mode::Train, (step == 0).then_some(seed))?;
        if (step + 1) % EVAL_EVERY == 0 {
            let mut sum = 0.0;
            for i in 0..10 {
                sum += run_episode(&mut eval, agent, Mode::Greedy, Some(1_000 + i))?.total_reward;
            }
            evals.push((step + 1, sum / 10.0));
            if sum / 10.0 >= LEVEL {
                return Ok((Some(step + 1), evals));
            }
        }
    }
    Ok((None, evals))
}

fn crawler_env() -> snakelab::Result<TimeLimit<Crawler>> {
    TimeLimit::new(Crawler::new(CrawlerConfig::default())?, crawler::EPISODE_STEPS)
}

fn main() -> snakelab::Result<()> {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let arg = |i: usize| args.get(i).map(String::as_str).unwrap_or("");
    let num = |i: usize| arg(i).parse::<usize>().expect("a number");
    match arg(0) {
        "rate" => {
            let (env_name, learner, seed, warm, steps) =
                (arg(1), arg(2), num(3) as u64, num(4), num(5));
            let (updates, secs, cpu) = match (env_name, learner) {
                ("crawler", _) => {
                    learner_rate(crawler_env()?, env_name, learner, seed, warm, steps)?
                }
                _ => learner_rate(Pendulum::v1(seed), env_name, learner, seed, warm, steps)?,
            };
            println!(
                "{{\"impl\":\"snakelab-native\",\"learner\":\"{learner}\",\"env\":\"{env_name}\",\"seed\":{seed},\"updates\":{updates},\"seconds\":{secs:.3},\"cpu_seconds\":{cpu:.3},\"updates_per_s\":{:.1},\"updates_per_cpu_s\":{:.1}}}",
                updates as f64 / secs,
                updates as f64 / cpu
            );
        }
        "curve" => {
            let (learner, seed, budget) = (arg(1), num(2) as u64, num(3));
            let space = Pendulum::new(0);
            let (obs, act) = (space.observation_space(), space.action_space());
            let start = Instant::now();
            let (reached, evals) = if learner == "crossq" {
                curve(&mut CrossQ::new(&obs, &act, crossq_config("pendulum"), seed)?, seed, budget)?
            } else {
                curve(&mut Sac::new(&obs, &act, sac_config("pendulum"), seed)?, seed, budget)?
            };
            let evals: Vec<String> = evals.iter().map(|(s, r)| format!("[{s},{r:.1}]")).collect();
            println!(
                "{{\"impl\":\"snakelab-native\",\"learner\":\"{learner}\",\"env\":\"pendulum\",\"seed\":{seed},\"budget\":{budget},\"steps_to_level\":{},\"seconds\":{:.1},\"evals\":[{}]}}",
                reached.map_or("null".into(), |s| s.to_string()),
                start.elapsed().as_secs_f64(),
                evals.join(",")
            );
        }
        other => panic!("unknown mode '{other}' (rate or curve)"),
    }
    Ok(())
}
