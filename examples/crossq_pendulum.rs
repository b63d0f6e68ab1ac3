//! CrossQ beside our SAC on Pendulum-v1, the same seeds and budget: each learner trains for
//! `steps` environment steps (one update per step), then its greedy policy runs 10 held-out
//! episodes; prints one JSON line per learner and seed (mean return, updates per second of the
//! whole run) and the medians. `cargo run --profile learning --example crossq_pendulum --
//! [steps] [seeds] [critic widths] [actor widths] [SAC widths]`, e.g. `-- 5000 0,1,2,3,4 256,256
//! 64,64 64,64`; SAC runs its browser preset with its widths (default the actor's) for both
//! its networks.

use std::time::Instant;

use snakelab::agent::crossq::{CrossQ, CrossQConfig};
use snakelab::agent::sac::{Sac, SacConfig};
use snakelab::agent::{Agent, Mode, Runner, run_episode};
use snakelab::env::Env;
use snakelab::env::pendulum::Pendulum;

/// Trains `agent` for `steps` on Pendulum seeded `seed`; the mean greedy return of 10 episodes
/// on an evaluation copy, and the wall-clock seconds of the training.
fn run<A: Agent<Obs = Vec<f32>, Action = Vec<f32>>>(
    agent: &mut A,
    steps: usize,
    seed: u64,
) -> snakelab::Result<(f64, f64)> {
    let mut env = Pendulum::v1(seed);
    let mut runner = Runner::default();
    let start = Instant::now();
    for step in 0..steps {
        runner.step(&mut env, agent, Mode::Train, (step == 0).then_some(seed))?;
    }
    let seconds = start.elapsed().as_secs_f64();
    let mut eval = Pendulum::v1(seed + 1);
    let mut sum = 0.0;
    for i in 0..10 {
        sum += run_episode(&mut eval, agent, Mode::Greedy, Some(1_000 + i))?.total_reward;
    }
    Ok((sum / 10.0, seconds))
}

fn widths(arg: Option<&String>, default: &[usize]) -> Vec<usize> {
    arg.map_or(default.to_vec(), |s| s.split(',').map(|w| w.parse().expect("a width")).collect())
}

fn median(mut xs: Vec<f64>) -> f64 {
    xs.sort_by(f64::total_cmp);
    let n = xs.len();
    if n % 2 == 1 { xs[n / 2] } else { 0.5 * (xs[n / 2 - 1] + xs[n / 2]) }
}

fn main() -> snakelab::Result<()> {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let steps: usize = args.first().map_or(5_000, |s| s.parse().expect("a step count"));
    let seeds: Vec<u64> = args
        .get(1)
        .map_or("0,1,2,3,4".into(), String::clone)
        .split(',')
        .map(|s| s.parse().expect("a seed"))
        .collect();
    let critic = widths(args.get(2), &[256, 256]);
    let actor = widths(args.get(3), &[64, 64]);
    let sac_hidden = widths(args.get(4), &actor);
    let space = Pendulum::new(0);
    let (obs, act) = (space.observation_space(), space.action_space());
    let mut results = [("crossq", Vec::new(), Vec::new()), ("sac", Vec::new(), Vec::new())];
    for &seed in &seeds {
        let config = CrossQConfig {
            actor_hidden: actor.clone(),
            critic_hidden: critic.clone(),
            ..CrossQConfig::default()
        };
        let mut crossq = CrossQ::new(&obs, &act, config, seed)?;
        let (untrained, _) = run(&mut crossq, 0, seed)?;
        let crossq_run = run(&mut crossq, steps, seed)?;
        let sac_config = SacConfig { hidden: sac_hidden.clone(), ..SacConfig::browser() };
        let mut sac = Sac::new(&obs, &act, sac_config, seed)?;
        let sac_run = run(&mut sac, steps, seed)?;
        let updates = [crossq.updates(), sac.updates()];
        for (k, (ret, secs)) in [crossq_run, sac_run].into_iter().enumerate() {
            let (name, returns, rates) = &mut results[k];
            let rate = updates[k] as f64 / secs;
            println!(
                "{{\"learner\":\"{name}\",\"seed\":{seed},\"steps\":{steps},\"untrained_crossq\":{untrained:.1},\"eval_mean\":{ret:.1},\"updates\":{},\"updates_per_s\":{rate:.0}}}",
                updates[k]
            );
            returns.push(ret);
            rates.push(rate);
        }
    }
    for (name, returns, rates) in results {
        let sizes = if name == "sac" {
            format!("\"hidden\":{sac_hidden:?}")
        } else {
            format!("\"critic\":{critic:?},\"actor\":{actor:?}")
        };
        println!(
            "{{\"learner\":\"{name}\",{sizes},\"seeds\":{},\"median_eval_mean\":{:.1},\"median_updates_per_s\":{:.0}}}",
            seeds.len(),
            median(returns),
            median(rates)
        );
    }
    Ok(())
}
