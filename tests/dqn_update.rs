//! DQN's explanation of its newest gradient step (`Dqn::last_update`, the Snake game frames'
//! `learners.dqn.explain`): the transition is one of the replay buffer's, `Q(s, ·)` before is
//! what the network gave before the step and `Q_target(s′, ·)` what the target network gave
//! (both recomputed here from clones taken before the step), `y = r + γ (1 − done) max`, the
//! row's loss `(Q(s, a) − y)²` is one term of the batch's mean, `Q(s, a)` after is the stepped
//! network's, and ε / explored / the greedy action are the acting rule's.

use serde_json::Value;
use snakelab::agent::dqn::{Dqn, DqnConfig};
use snakelab::agent::dqn_update::DqnUpdate;
use snakelab::agent::{Agent, Transition};
use snakelab::env::Env;
use snakelab::env::cartpole::CartPole;
use snakelab::lab::page::{FrameValue, Pace, PageTask};
use snakelab::nn::Tape;

fn config() -> DqnConfig {
    DqnConfig {
        hidden: vec![16, 16],
        batch_size: 8,
        buffer_size: 500,
        learning_starts: 20,
        train_frequency: 1,
        gradient_steps: 1,
        // Refreshed now and then right after an update: the kept `Q_target(s′, ·)` must be the
        // one the target was computed from, not the refreshed network's.
        target_network_frequency: 7,
        learning_rate: 1e-2,
        total_timesteps: 400,
        ..DqnConfig::default()
    }
}

/// Whether the replay buffer holds the transition `u` names (each stored row is `[obs, action,
/// reward, next_obs, terminated, horizon]`).
fn stored(dqn: &Dqn, u: &DqnUpdate) -> bool {
    let flat = dqn.buffer().to_flat();
    let o = u.obs.len();
    flat.chunks_exact(dqn.buffer().row_len()).any(|row| {
        row[..o] == u.obs[..]
            && row[o] == u.action as f32
            && row[o + 1] == u.reward
            && row[o + 2..2 * o + 2] == u.next_obs[..]
            && (row[2 * o + 2] != 0.0) == u.terminated
    })
}

#[test]
fn every_gradient_step_explains_itself_with_the_networks_numbers() {
    let mut env = CartPole::v1(3);
    let cfg = config();
    let mut dqn = Dqn::new(&env.observation_space(), &env.action_space(), cfg.clone(), 5).unwrap();
    assert_eq!(dqn.last_update(None), None, "no step yet");
    let mut obs = env.reset(Some(3));
    let (mut checked, mut ends, mut explored, mut moved, mut refreshed) = (0, 0, 0, 0, 0);
    for _ in 0..400 {
        // The acting rule's ε and greedy action, as the learner had them before it acted.
        let (epsilon, greedy_before) = {
            let q = dqn.q_values(&obs).unwrap();
            (dqn.epsilon(), snakelab::nn::nets::argmax(&q))
        };
        let action = dqn.act(&obs, true).unwrap();
        let step = env.step(&action).unwrap();
        let before = dqn.clone();
        let t = Transition {
            obs: &obs,
            action: &action,
            reward: step.reward,
            next_obs: &step.obs,
            terminated: step.terminated,
            truncated: step.truncated,
        };
        dqn.observe(&t).unwrap();
        let current = if step.terminated || step.truncated { None } else { Some(step.obs.clone()) };
        if dqn.updates() == before.updates() {
            // No gradient step (before learning starts): nothing new to explain.
            let u = dqn.last_update(current.as_deref());
            assert_eq!(u.map(|u| u.update), before.clone().last_update(None).map(|u| u.update));
        } else {
            assert_eq!(dqn.updates(), before.updates() + 1, "one gradient step per env step");
            let u = dqn.last_update(current.as_deref()).expect("a step was taken");
            assert_eq!((u.update, u.step, u.batch), (dqn.updates(), dqn.steps(), cfg.batch_size));
            assert!(stored(&dqn, &u), "the transition is one the buffer holds");
            // Q(s, ·) before the step, from the network as it was.
            let mut old = before.clone();
            assert_eq!(old.q_values(&u.obs).unwrap(), u.q_before, "Q(s, ·) before the step");
            assert_eq!(u.q_old, u.q_before[u.action]);
            // Q_target(s′, ·) from the target network as it was (a refresh may follow the step).
            let mut tape = Tape::default();
            let next_q = before.target_net().net().forward(&u.next_obs, 1, &mut tape).to_vec();
            assert_eq!(next_q, u.next_q, "Q_target(s′, ·) the target was computed from");
            let max = next_q.iter().copied().fold(f32::NEG_INFINITY, f32::max);
            assert_eq!((u.max_next, u.next_q[u.next_action]), (max, max));
            assert_eq!(u.gamma, cfg.gamma as f32);
            let done = if u.terminated { 1.0 } else { 0.0 };
            assert_eq!(u.target, u.reward + u.gamma * u.max_next * (1.0 - done), "y");
            if u.terminated {
                assert_eq!(u.target, u.reward, "a terminal target is r alone");
            }
            // The loss: this row's squared error, one term of the batch's mean.
            assert_eq!(u.error, u.q_old - u.target);
            assert_eq!(u.loss, u.error * u.error);
            assert_eq!(u.batch_loss, dqn.stats().loss, "the learner's batch loss");
            assert!(u.loss / cfg.batch_size as f32 <= u.batch_loss * 1.000_001, "{u:?}");
            // Q(s, a) after: the stepped network's.
            assert_eq!(u.q_new, dqn.q_values(&u.obs).unwrap()[u.action], "Q(s, a) after");
            moved += (u.q_new != u.q_old) as usize;
            // How the newest action was chosen.
            assert_eq!(u.epsilon, epsilon, "ε of the newest action");
            if !u.explored {
                assert_eq!(action, greedy_before, "a greedy action is the argmax");
            }
            explored += u.explored as usize;
            match (&current, &u.greedy) {
                (Some(s), Some(g)) => {
                    let q = dqn.q_values(s).unwrap();
                    assert_eq!((&g.values, g.q), (&q, q[g.action]));
                    assert_eq!(g.action, snakelab::nn::nets::argmax(&q));
                }
                (None, None) => {}
                other => panic!("greedy at the current state: {other:?}"),
            }
            ends += u.terminated as usize;
            refreshed +=
                (dqn.target_net().net().params() != before.target_net().net().params()) as usize;
            // The page's JSON carries the same numbers.
            let sent: Value = serde_json::from_str(&DqnUpdate::json(Some(&u))).unwrap();
            assert_eq!(sent["target"].as_f64(), Some(f64::from(u.target)));
            assert_eq!(sent["qOld"].as_f64(), Some(f64::from(u.q_old)));
            assert_eq!(sent["batchLoss"].as_f64(), Some(f64::from(u.batch_loss)));
            checked += 1;
        }
        obs = match step.terminated || step.truncated {
            true => {
                dqn.end_episode();
                env.reset(None)
            }
            false => step.obs,
        };
    }
    assert!(checked > 300, "gradient steps checked: {checked}");
    assert!(moved > 300 && explored > 10 && refreshed > 10, "{moved} {explored} {refreshed}");
    assert!(ends > 0, "some sampled transition ended a game: {ends}");
    assert_eq!(DqnUpdate::json(None), "null");
}

fn record<'a>(frame: &'a snakelab::lab::page::Frame, name: &str) -> &'a snakelab::lab::page::Frame {
    match frame.get(name) {
        Some(FrameValue::Record(r)) => r,
        other => panic!("{name} is not a record: {other:?}"),
    }
}

#[test]
fn the_snake_games_dqn_frame_carries_its_newest_step() {
    let config = serde_json::json!({
        "seed": 4, "racers": ["dqn", "a-star"],
        "map": {"board": {"rows": 6, "cols": 6}},
        "dqn": {"hidden": [16], "batch_size": 8, "learning_starts": 30, "buffer_size": 1000},
    });
    let mut page = PageTask::SnakeGame.build(config).unwrap();
    let explain = |page: &mut Box<dyn snakelab::lab::page::PageLab>| -> Value {
        let frame = page.frame();
        match record(record(&frame, "learners"), "dqn").get("explain") {
            Some(FrameValue::Json(text)) => serde_json::from_str(text).unwrap(),
            other => panic!("no explain: {other:?}"),
        }
    };
    assert_eq!(explain(&mut page), Value::Null, "nothing learned yet");
    let (mut seen, mut greedy) = (0, 0);
    for n in 1..=200u64 {
        page.advance(1, Pace::Train).unwrap();
        let u = explain(&mut page);
        if n <= 31 {
            assert_eq!(u, Value::Null, "no gradient step before learning starts ({n})");
            continue;
        }
        // One gradient step per page step, from step 32 (CleanRL's `step > learning_starts`).
        assert_eq!(u["update"].as_u64(), Some(n - 31), "{u}");
        assert_eq!(u["step"].as_u64(), Some(n));
        let f = |name: &str| u[name].as_f64().unwrap_or_else(|| panic!("{name} in {u}")) as f32;
        let done = if u["terminated"].as_bool().unwrap() { 1.0 } else { 0.0 };
        let next: Vec<f32> =
            u["nextQ"].as_array().unwrap().iter().map(|v| v.as_f64().unwrap() as f32).collect();
        let max = next.iter().copied().fold(f32::NEG_INFINITY, f32::max);
        assert_eq!(f("maxNext"), max);
        assert_eq!(f("target"), f("reward") + f("gamma") * f("maxNext") * (1.0 - done));
        assert_eq!(f("error"), f("qOld") - f("target"));
        assert_eq!(f("sampleLoss"), f("error") * f("error"));
        assert_eq!(u["obs"].as_array().unwrap().len(), 11, "the 11 state features");
        assert_eq!(u["lossKind"], "mse");
        greedy += u["greedy"].is_object() as usize;
        seen += 1;
    }
    assert!(seen > 150 && greedy > 100, "{seen} steps, {greedy} with a current state");
}
