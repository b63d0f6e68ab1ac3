//! Seeded fuzzing of everything that reads JSON: every lab's constructor, the co-design run and
//! its job specs, the leaderboard, and every loader (each lab's `import_json`, co-design resume,
//! job results, lab snapshots). Each case is an arbitrary value or a mutation of a real config or file; it must
//! come back `Ok` or a typed `Err`, never a panic (in wasm a panic aborts the lab), and an `Ok`
//! lab must survive a few steps: an error from a lab that built or loaded fails the case like a
//! panic (`runs`), it is not a refusal. Each base's cases must be neither all accepted nor all
//! refused (else its mutations reach one side only). A failure names the seed and the input;
//! rerun with `FUZZ_TRACE=1` to print every input as it is tried (an abort leaves the last one on
//! screen).

mod fuzz;

use fuzz::{Gen, Harness, to_text};
use serde::Serialize;
use serde_json::{Value, json};
use snakelab::codesign::job::{DesignJob, JobResult, JobSpec};
use snakelab::codesign::run::CodesignRun;
use snakelab::codesign::{CodesignConfig, PsoConfig};
use snakelab::env::serpent::SerpentConfig;
use snakelab::lab::deep::DeepLabConfig;
use snakelab::lab::maze::MazeChoice;
use snakelab::lab::snake_game::leaderboard::LeaderboardConfig;
use snakelab::lab::snake_game::{AgentKind, LearnerKind};
use snakelab::{
    DeepLab, LightSnakeLab, LightSnakeLabConfig, MazeLab, MazeLabConfig, Mode, SnakeGameLab,
    SnakeGameLabConfig,
};

/// Cases per base input: a tenth arbitrary values, the rest mutations of the base.
const CASES: usize = 1000;

fn value_of(config: &impl Serialize) -> Value {
    serde_json::to_value(config).expect("configs serialise")
}

/// Runs `CASES` inputs made from `base` through `case`, seeded by `what` and the case number.
fn fuzz(
    harness: &mut Harness,
    what: &str,
    base: &Value,
    cases: usize,
    mut case: impl FnMut(&str) -> bool,
) {
    let salt = what.bytes().fold(0u64, |h, b| h.wrapping_mul(31).wrapping_add(u64::from(b)));
    harness.base(what, |harness| {
        for i in 0..cases {
            let seed = salt ^ (i as u64) << 32;
            let mut generator = Gen::new(seed);
            let input =
                if generator.below(5) == 0 { generator.value(3) } else { generator.mutate(base) };
            let text = to_text(&input);
            harness.run(what, seed, &text, || case(&text));
        }
    });
}

/// What a lab that built (or loaded) does next must work: an error there fails the case (a
/// panic the harness records with the seed and input) instead of counting as a refusal.
fn runs<T>(what: &str, result: Result<T, snakelab::Error>) -> bool {
    if let Err(e) = result {
        panic!("accepted, then {what} failed: {e}");
    }
    true
}

/// A co-design schedule small enough for the dev profile: 2 + 2 designs of 2 episodes of 10
/// steps.
fn tiny_codesign() -> CodesignConfig {
    let mut sac = CodesignConfig::default_sac();
    sac.hidden = vec![8, 8];
    sac.batch_size = 8;
    sac.learning_starts = 5;
    CodesignConfig {
        initial_designs: 2,
        designs: 2,
        episodes: 2,
        batch: 2,
        env: SerpentConfig { episode_steps: 10, ..SerpentConfig::default() },
        sac,
        pso: PsoConfig { particles: 4, iterations: 2, ..PsoConfig::default() },
        ..CodesignConfig::default()
    }
}

/// The deep lab's task and algorithm pairs, with a small SAC/DQN so that steps are cheap.
fn deep_bases() -> Vec<(&'static str, Value)> {
    let small = |task: &str, algo: &str| {
        json!({"task": task, "algo": algo, "seed": 1, "max_steps": 50,
               algo: {"hidden": [8, 8], "batch_size": 8, "learning_starts": 5}})
    };
    vec![
        ("deep pendulum", value_of(&DeepLabConfig::default())),
        ("deep pendulum sac", small("pendulum", "sac")),
        ("deep cartpole", json!({"task": "cartpole"})),
        ("deep cartpole dqn", small("cartpole", "dqn")),
        ("deep crawler", json!({"task": "crawler", "max_steps": 20})),
        ("deep crawler sac", small("crawler", "sac")),
    ]
}

fn deep_case(text: &str) -> bool {
    let Ok(config) = DeepLabConfig::from_json(text) else { return false };
    let Ok(mut lab) = DeepLab::new(config) else { return false };
    runs("training", lab.advance(12, Mode::Train)) && runs("greedy", lab.advance(3, Mode::Greedy))
}

fn maze_case(text: &str) -> bool {
    let Ok(config) = MazeLabConfig::from_json(text) else { return false };
    let Ok(mut lab) = MazeLab::new(config) else { return false };
    runs("training", lab.advance(40, Mode::Train)) && runs("greedy", lab.advance(10, Mode::Greedy))
}

fn light_snake_case(text: &str) -> bool {
    let Ok(config) = LightSnakeLabConfig::from_json(text) else { return false };
    let Ok(mut lab) = LightSnakeLab::new(config) else { return false };
    runs("training", lab.advance_decisions(2, Mode::Train))
        && runs("greedy", lab.advance_time(0.5, Mode::Greedy))
}

fn snake_game_case(text: &str) -> bool {
    let Ok(config) = serde_json::from_str::<SnakeGameLabConfig>(text) else { return false };
    let Ok(mut lab) = SnakeGameLab::new(config) else { return false };
    for kind in [LearnerKind::TabularQ, LearnerKind::Dqn] {
        // Only the learners that race are there to train.
        if let Ok(learner) = lab.learner_mut(kind) {
            runs("training", learner.train(30));
        }
    }
    runs("the race", lab.race_step(5))
}

fn leaderboard_case(text: &str) -> bool {
    let Ok(config) = serde_json::from_str::<LeaderboardConfig>(text) else { return false };
    let mut lab = SnakeGameLab::new(SnakeGameLabConfig::default()).expect("the default lab");
    lab.leaderboard_start(config).is_ok() && runs("the games", lab.leaderboard_play(2))
}

fn codesign_case(text: &str) -> bool {
    let Ok(config) = CodesignConfig::from_json(text) else { return false };
    let Ok(mut run) = CodesignRun::new(config) else { return false };
    let mut first = None;
    runs("the first round", run.next_jobs().map(|jobs| first = jobs.into_iter().next()));
    // A job spec the run made must build and run.
    first.is_none_or(|spec| {
        runs("the first job", DesignJob::new(&spec).and_then(|mut job| job.advance(5)))
    })
}

fn job_case(spec: &JobSpec) -> bool {
    let Ok(mut job) = DesignJob::new(spec) else { return false };
    runs("the job", job.advance(5))
}

#[test]
fn configs_give_a_lab_or_a_typed_error() {
    let mut harness = Harness::new();
    let generated = MazeChoice::Generated { rows: 6, cols: 7, loops: 0.2, seed: 3 };
    let maze_bases = [
        value_of(&MazeLabConfig::default()),
        value_of(&MazeLabConfig { maze: generated, ..MazeLabConfig::default() }),
    ];
    for base in &maze_bases {
        fuzz(&mut harness, "maze config", base, CASES, maze_case);
    }
    let light = value_of(&LightSnakeLabConfig::default());
    fuzz(&mut harness, "light snake config", &light, CASES / 2, light_snake_case);
    let mut snake = SnakeGameLabConfig { eval_every: 0, ..SnakeGameLabConfig::default() };
    fuzz(&mut harness, "snake game config", &value_of(&snake), CASES, snake_game_case);
    snake.racers = vec!["dqn".to_string().try_into().expect("dqn races")];
    fuzz(&mut harness, "snake game dqn config", &value_of(&snake), CASES / 2, snake_game_case);
    let board = LeaderboardConfig { games: 4, ..LeaderboardConfig::default() };
    fuzz(&mut harness, "leaderboard config", &value_of(&board), CASES, leaderboard_case);
    for (what, base) in deep_bases() {
        fuzz(&mut harness, what, &base, CASES / 2, deep_case);
    }
    fuzz(&mut harness, "codesign config", &value_of(&tiny_codesign()), CASES / 2, codesign_case);
    let mut run = CodesignRun::new(tiny_codesign()).expect("the tiny run");
    let spec = run.next_jobs().expect("the first round").remove(0);
    fuzz(&mut harness, "design job spec", &value_of(&spec), CASES / 2, |text| {
        serde_json::from_str::<JobSpec>(text).is_ok_and(|spec| job_case(&spec))
    });
    harness.finish("configs");
}

/// A mutated snapshot (or saved run) with its checksum made to match its content, so the cases
/// reach the checks behind the checksum, which refuses every mutation (`snapshot::reseal`);
/// text that is no snapshot envelope as it is.
fn resealed(text: &str) -> Vec<u8> {
    snakelab::snapshot::reseal(text.as_bytes()).unwrap_or_else(|_| text.as_bytes().to_vec())
}

/// Lab snapshots (the deep lab's SAC and DQN sessions, the maze): a mutated snapshot restores
/// to a lab that runs on, or is a typed error.
#[test]
fn snapshots_restore_or_give_a_typed_error() {
    let mut harness = Harness::new();
    for (what, base) in
        deep_bases().into_iter().filter(|(what, _)| what.ends_with("sac") || what.ends_with("dqn"))
    {
        let config = DeepLabConfig::from_json(&base.to_string()).expect("base");
        let mut lab = DeepLab::new(config).expect("the base config builds");
        lab.advance(10, Mode::Train).expect("training");
        lab.advance_to_episode_end(1_000).expect("training");
        let snapshot =
            parsed(std::str::from_utf8(&lab.snapshot().expect("between episodes")).expect("UTF-8"));
        fuzz(&mut harness, &format!("{what} snapshot"), &snapshot, CASES / 3, |text| {
            DeepLab::restore(&resealed(text))
                .is_ok_and(|mut lab| runs("training", lab.advance(3, Mode::Train)))
        });
    }
    let mut maze = MazeLab::new(MazeLabConfig::default()).expect("the default maze lab");
    maze.advance(300, Mode::Train).expect("training");
    let snapshot = parsed(std::str::from_utf8(&maze.snapshot()).expect("UTF-8"));
    fuzz(&mut harness, "maze snapshot", &snapshot, CASES, |text| {
        MazeLab::restore(&resealed(text))
            .is_ok_and(|mut lab| runs("training", lab.advance(20, Mode::Train)))
    });
    let mut snake = SnakeGameLab::new(SnakeGameLabConfig {
        racers: vec![
            AgentKind::Learner(LearnerKind::TabularQ),
            AgentKind::Learner(LearnerKind::Dqn),
        ],
        ..SnakeGameLabConfig::default()
    })
    .expect("a Snake game lab with DQN");
    for kind in [LearnerKind::TabularQ, LearnerKind::Dqn] {
        snake.learner_mut(kind).expect("races").train(200).expect("training");
        snake.train_to_episode_end(kind, 10_000).expect("training");
    }
    let snapshot =
        parsed(std::str::from_utf8(&snake.snapshot().expect("between episodes")).expect("UTF-8"));
    fuzz(&mut harness, "snake game snapshot", &snapshot, CASES / 3, |text| {
        SnakeGameLab::restore(&resealed(text)).is_ok_and(|mut lab| {
            runs("training", lab.learner_mut(LearnerKind::TabularQ).and_then(|l| l.train(20)))
        })
    });
    harness.finish("snapshots");
}

/// A file as JSON, to mutate.
fn parsed(text: &str) -> Value {
    serde_json::from_str(text).expect("exports are JSON")
}

#[test]
fn files_load_or_give_a_typed_error() {
    let mut harness = Harness::new();

    let mut maze = MazeLab::new(MazeLabConfig::default()).expect("the default maze lab");
    maze.advance(300, Mode::Train).expect("training");
    fuzz(&mut harness, "maze policy file", &parsed(&maze.export_json()), CASES, |text| {
        maze.import_json(text).is_ok() && runs("greedy", maze.advance(20, Mode::Greedy))
    });

    let mut light =
        LightSnakeLab::new(LightSnakeLabConfig::default()).expect("the light snake lab");
    light.advance_decisions(3, Mode::Train).expect("training");
    fuzz(&mut harness, "light snake policy file", &parsed(&light.export_json()), CASES, |text| {
        light.import_json(text).is_ok() && runs("greedy", light.advance_decisions(1, Mode::Greedy))
    });

    for (what, base) in deep_bases() {
        let Ok(mut lab) = DeepLab::new(DeepLabConfig::from_json(&base.to_string()).expect("base"))
        else {
            panic!("{what}: the base config builds");
        };
        lab.advance(10, Mode::Train).expect("training");
        fuzz(&mut harness, what, &parsed(&lab.export_json()), CASES / 3, |text| {
            lab.import_json(text).is_ok() && runs("training", lab.advance(3, Mode::Train))
        });
    }

    let config = SnakeGameLabConfig {
        racers: vec![
            "tabular-q".to_string().try_into().expect("known"),
            "dqn".to_string().try_into().expect("known"),
        ],
        eval_every: 0,
        ..SnakeGameLabConfig::default()
    };
    let mut snake = SnakeGameLab::new(config).expect("the snake lab");
    for kind in [LearnerKind::TabularQ, LearnerKind::Dqn] {
        let learner = snake.learner_mut(kind).expect("both race");
        learner.train(50).expect("training");
        let base = parsed(&learner.export_json());
        fuzz(&mut harness, kind.name(), &base, CASES / 2, |text| {
            let learner = snake.learner_mut(kind).expect("both race");
            learner.import_json(text).is_ok() && runs("training", learner.train(10))
        });
    }

    let mut run = CodesignRun::new(tiny_codesign()).expect("the tiny run");
    let specs = run.next_jobs().expect("the first round");
    let result = DesignJob::new(&specs[0]).and_then(DesignJob::run).expect("the first job");
    let saved = run.save_state();
    fuzz(&mut harness, "codesign save", &parsed(&saved), CASES / 2, |text| {
        let text = String::from_utf8(resealed(text)).expect("UTF-8");
        let next = |mut run: CodesignRun| runs("the next round", run.next_jobs());
        let resumed = CodesignRun::resume(&text).is_ok_and(next);
        CodesignRun::resume_sliced(&text).is_ok_and(next) || resumed
    });
    fuzz(&mut harness, "job result", &value_of(&result), CASES / 2, |text| {
        let Ok(result) = serde_json::from_str::<JobResult>(text) else { return false };
        let mut run = CodesignRun::resume(&saved).expect("the saved run resumes");
        // A resumed run takes results only for the round it has issued again.
        run.next_jobs().expect("the resumed run issues its round");
        run.submit(result).is_ok() && runs("the next round", run.next_jobs())
    });
    harness.finish("files");
}
