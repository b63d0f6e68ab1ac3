//! "Explain the last step" for SAC and CrossQ (`src/agent/sac_explain.rs`, the crawler page's
//! frame `explain`): the reported Q is each critic's own forward pass on the same state and
//! action (CrossQ's in evaluation mode), the policy's mean and σ are the actor head's (σ =
//! exp(clamped log σ), gSDE's √(latent²·σ² + ε)), the greedy action is `greedy_action`'s, the
//! losses and α are the learner's; asking twice gives the same numbers and leaves the training
//! bits alone (CrossQ's running statistics too); bad input is a typed error; and the crawler
//! page's frames carry it for the action each step commanded.

use serde_json::Value;
use snakelab::agent::crossq::{CrossQ, CrossQConfig};
use snakelab::agent::sac::{Sac, SacConfig};
use snakelab::agent::sac_explain::SacExplain;
use snakelab::agent::{Agent, Mode, Runner};
use snakelab::env::Env;
use snakelab::env::pendulum::Pendulum;
use snakelab::error::Error;
use snakelab::lab::page::{FrameValue, Pace, PageTask};
use snakelab::nn::Tape;
use snakelab::nn::dist::{GSDE_EPS, LOG_STD_MAX, LOG_STD_MIN};
use snakelab::nn::renorm_critic::RenormCriticTape;

fn sac_config(use_sde: bool) -> SacConfig {
    let browser = SacConfig::preset("browser").unwrap();
    SacConfig { hidden: vec![16, 16], batch_size: 16, learning_starts: 32, use_sde, ..browser }
}

fn crossq_config() -> CrossQConfig {
    CrossQConfig {
        actor_hidden: vec![8, 8],
        critic_hidden: vec![16, 16],
        batch_size: 16,
        learning_starts: 32,
        buffer_size: 1_000,
        renorm_warmup: 40,
        ..CrossQConfig::default()
    }
}

/// `steps` training steps on Pendulum seeded `seed`; the runner keeps the last step's state.
fn train<A: Agent<Obs = Vec<f32>, Action = Vec<f32>>>(agent: &mut A, steps: usize, seed: u64) {
    let mut env = Pendulum::v1(seed);
    let mut runner = Runner::default();
    for step in 0..steps {
        runner.step(&mut env, agent, Mode::Train, (step == 0).then_some(seed)).unwrap();
    }
}

/// The box's action in `[-1, 1]`, as SB3's `scale_action` writes it (the critics' input).
fn unit(action: &[f32], low: &[f32], high: &[f32]) -> Vec<f32> {
    let rows = action.iter().zip(low.iter().zip(high));
    rows.map(|(&a, (&lo, &hi))| (2.0 * (a - lo) / (hi - lo) - 1.0).clamp(-1.0, 1.0)).collect()
}

/// A state and an action to explain, off any training path.
fn probe() -> (Vec<f32>, Vec<f32>) {
    (vec![0.6, -0.8, 1.3], vec![0.7])
}

/// What both learners report alike: the policy's own head, the box, the band around greedy.
fn check_policy(e: &SacExplain, head: &[f32], greedy: &[f32], gsde_std: Option<&[f32]>) {
    let a = e.action.len();
    assert_eq!(e.mean, head[..a], "the mean is the actor's head");
    match gsde_std {
        None => {
            let std: Vec<f32> =
                head[a..2 * a].iter().map(|&ls| ls.clamp(LOG_STD_MIN, LOG_STD_MAX).exp()).collect();
            // std's exp and libm's expf may differ in the last bit.
            for (got, want) in e.std.iter().zip(&std) {
                assert!((got - want).abs() <= 1e-6 * want, "σ {got} is exp(log σ) = {want}");
            }
        }
        Some(std) => {
            for (got, want) in e.std.iter().zip(std) {
                assert!((got - want).abs() <= 1e-5 * want, "gSDE σ {got}, by hand {want}");
            }
        }
    }
    assert_eq!(e.greedy, greedy, "greedy is tanh(mean), as greedy_action gives it");
    for j in 0..a {
        let (lo, hi) = (e.low[j], e.high[j]);
        assert!(lo <= e.band_low[j] && e.band_low[j] < e.greedy[j], "{e:?}");
        assert!(e.greedy[j] < e.band_high[j] && e.band_high[j] <= hi, "{e:?}");
    }
}

#[test]
fn sac_reports_its_critics_actor_and_losses() {
    for use_sde in [false, true] {
        let env = Pendulum::new(0);
        let (obs_space, act_space) = (env.observation_space(), env.action_space());
        let mut sac = Sac::new(&obs_space, &act_space, sac_config(use_sde), 4).unwrap();
        train(&mut sac, 80, 4);
        assert!(sac.updates() > 0);
        let (obs, action) = probe();
        let e = sac.explain(&obs, &action).unwrap();
        let (low, high) = sac.action_bounds();
        let u = unit(&action, low, high);
        for c in 0..2 {
            let q = sac.critics()[c].forward(&obs, &u, 1, &mut Tape::default())[0];
            assert_eq!(e.q[c], q, "gSDE {use_sde}: critic {c}'s own forward pass");
        }
        assert_ne!(e.q[0], e.q[1], "two critics, two values");
        let s = sac.stats();
        assert_eq!((e.update, e.steps, e.learning_starts), (sac.updates(), 80, 32));
        assert_eq!(
            (e.alpha, e.critic_loss, e.actor_loss),
            (sac.alpha(), s.critic_loss, s.actor_loss)
        );
        assert_eq!(e.action, action);
        let mut tape = Tape::default();
        let head = sac.actor().net().forward(&obs, 1, &mut tape).to_vec();
        let gsde = sac.actor().log_std().map(|log_std| {
            let latent = tape.layer_input(sac.actor().net().layers() - 1);
            (0..e.action.len())
                .map(|j| {
                    let var: f32 = latent
                        .iter()
                        .enumerate()
                        .map(|(i, x)| x * x * (2.0 * log_std[i * e.action.len() + j]).exp())
                        .sum();
                    (var + GSDE_EPS).sqrt()
                })
                .collect::<Vec<f32>>()
        });
        assert_eq!(gsde.is_some(), use_sde);
        let greedy = sac.greedy_action(&obs).unwrap();
        check_policy(&e, &head, &greedy, gsde.as_deref());
    }
}

#[test]
fn crossq_reports_its_critics_in_evaluation_mode() {
    let env = Pendulum::new(0);
    let (obs_space, act_space) = (env.observation_space(), env.action_space());
    let mut crossq = CrossQ::new(&obs_space, &act_space, crossq_config(), 5).unwrap();
    train(&mut crossq, 80, 5);
    let (obs, action) = probe();
    let norms = |agent: &CrossQ| agent.critics().each_ref().map(|c| c.norm_states());
    let before = norms(&crossq);
    let e = crossq.explain(&obs, &action).unwrap();
    assert_eq!(norms(&crossq), before, "the running statistics did not move");
    let (low, high) = crossq.action_bounds();
    let u = unit(&action, low, high);
    for c in 0..2 {
        let q = crossq.critics()[c].forward_eval(&obs, &u, 1, &mut RenormCriticTape::default())[0];
        assert_eq!(e.q[c], q, "critic {c} in evaluation mode");
    }
    let s = crossq.stats();
    assert_eq!(
        (e.update, e.alpha, e.critic_loss),
        (crossq.updates(), crossq.alpha(), s.critic_loss)
    );
    assert_eq!(e.actor_loss, s.actor_loss);
    let head = crossq.actor().net().forward(&obs, 1, &mut Tape::default()).to_vec();
    let greedy = crossq.greedy_action(&obs).unwrap();
    check_policy(&e, &head, &greedy, None);
}

/// Every network and the temperature (compared by value), and the next exploring action's bits.
fn sac_bits(agent: &mut Sac) -> (snakelab::agent::sac::SacNets, Vec<u32>) {
    let act = agent.act(&vec![0.1, 0.2, 0.3], true).unwrap();
    (agent.nets(), act.iter().map(|v| v.to_bits()).collect())
}

/// Every parameter, running statistic and the temperature, and the next action, as bits.
fn crossq_bits(agent: &mut CrossQ) -> Vec<u32> {
    let mut bits: Vec<u32> = agent.actor().net().params().iter().map(|v| v.to_bits()).collect();
    for critic in agent.critics() {
        bits.extend(critic.params().iter().map(|v| v.to_bits()));
        for norm in critic.norm_states() {
            bits.extend(norm.mean.iter().chain(&norm.var).map(|v| v.to_bits()));
        }
    }
    bits.push(agent.alpha().to_bits());
    bits.extend(agent.act(&vec![0.1, 0.2, 0.3], true).unwrap().iter().map(|v| v.to_bits()));
    bits
}

#[test]
fn asking_twice_gives_the_same_numbers_and_leaves_training_alone() {
    let env = Pendulum::new(0);
    let (obs_space, act_space) = (env.observation_space(), env.action_space());
    let (obs, action) = probe();
    let mut asked = Sac::new(&obs_space, &act_space, sac_config(false), 7).unwrap();
    train(&mut asked, 60, 7);
    let mut quiet = asked.clone();
    let first = asked.explain(&obs, &action).unwrap();
    assert_eq!(asked.explain(&obs, &action).unwrap(), first, "the same numbers twice");
    train(&mut asked, 40, 8);
    train(&mut quiet, 40, 8);
    assert_eq!(sac_bits(&mut asked), sac_bits(&mut quiet), "SAC's next updates and draws");

    let mut asked = CrossQ::new(&obs_space, &act_space, crossq_config(), 7).unwrap();
    train(&mut asked, 60, 7);
    let mut quiet = asked.clone();
    let first = asked.explain(&obs, &action).unwrap();
    assert_eq!(asked.explain(&obs, &action).unwrap(), first);
    train(&mut asked, 40, 8);
    train(&mut quiet, 40, 8);
    assert_eq!(crossq_bits(&mut asked), crossq_bits(&mut quiet), "CrossQ's next updates");
}

#[test]
fn bad_input_is_a_typed_error() {
    let env = Pendulum::new(0);
    let (obs_space, act_space) = (env.observation_space(), env.action_space());
    let sac = Sac::new(&obs_space, &act_space, sac_config(false), 1).unwrap();
    let crossq = CrossQ::new(&obs_space, &act_space, crossq_config(), 1).unwrap();
    let bad: [(&[f32], &[f32]); 4] = [
        (&[0.0, 1.0], &[0.5]),
        (&[0.0, 1.0, f32::NAN], &[0.5]),
        (&[0.0, 1.0, 0.0], &[0.5, 0.5]),
        (&[0.0, 1.0, 0.0], &[f32::INFINITY]),
    ];
    for (obs, action) in bad {
        for result in [sac.explain(obs, action), crossq.explain(obs, action)] {
            match result {
                Err(Error::ShapeMismatch { .. } | Error::NotFinite { .. }) => {}
                other => panic!("{obs:?}, {action:?}: {other:?}"),
            }
        }
    }
}

fn frame_json(value: Option<&FrameValue>) -> Value {
    match value {
        Some(FrameValue::Json(text)) => serde_json::from_str(text).unwrap(),
        other => panic!("not JSON: {other:?}"),
    }
}

fn floats(v: &Value) -> Vec<f32> {
    v.as_array().unwrap().iter().map(|x| x.as_f64().unwrap() as f32).collect()
}

/// The crawler page, step by step: nothing before the first step; then each frame explains
/// the rates the step commanded, with the learner figures the frame shows beside it.
fn check_crawler_page(config: Value) {
    let mut page = PageTask::Crawler.build(config).unwrap();
    assert_eq!(frame_json(page.frame().get("explain")), Value::Null, "nothing to explain yet");
    let mut updated = 0;
    for _ in 0..24 {
        page.advance(1, Pace::Train).unwrap();
        let frame = page.frame();
        let e = frame_json(frame.get("explain"));
        let Some(FrameValue::F32(action)) = frame.get("action") else { panic!("no action") };
        assert_eq!(floats(&e["action"]), *action, "the step's commanded rates");
        let learner = frame_json(frame.get("learner"));
        assert_eq!(e["update"], learner["updates"]);
        assert_eq!(e["alpha"].as_f64(), learner["alpha"].as_f64());
        assert_eq!(e["criticLoss"].as_f64(), learner["loss"].as_f64());
        let joints = action.len();
        for field in ["mean", "std", "greedy", "bandLow", "bandHigh", "low", "high"] {
            assert_eq!(floats(&e[field]).len(), joints, "{field} per joint");
        }
        assert_eq!(floats(&e["q"]).len(), 2);
        // Asking again (the next frame, no step between) says the same.
        assert_eq!(frame_json(page.frame().get("explain")), e);
        updated += (e["update"].as_u64().unwrap() > 0) as usize;
    }
    assert!(updated > 0, "some steps were after learning started");
}

#[test]
fn the_crawler_page_explains_each_step() {
    let sac = serde_json::json!({"hidden": [16, 16], "batch_size": 8, "learning_starts": 8});
    check_crawler_page(serde_json::json!({"algo": "sac", "sac": sac, "seed": 2}));
    let crossq = serde_json::json!({"actor_hidden": [8, 8], "critic_hidden": [16, 16],
        "batch_size": 8, "learning_starts": 8});
    check_crawler_page(serde_json::json!({"algo": "crossq", "crossq": crossq, "seed": 2}));
}
