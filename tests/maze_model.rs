//! The compiled maze model is the maze: stepping its tables gives the environment's
//! observations, rewards and terminations, and training on it gives the same learning curve and
//! table, bit for bit, as the generic act → step → store → update loop on the environment.

use snakelab::agent::q_table::{QLearning, QLearningConfig};
use snakelab::agent::{Mode, run_episode};
use snakelab::env::maze::{Encoding, Maze, MazeConfig, MazeEnv, Moves, pose_index};
use snakelab::env::{Env, TimeLimit};
use snakelab::lab::maze::{MazeChoice, MazeLab, MazeLabConfig};
use snakelab::rng::Rng;

fn configs() -> Vec<MazeConfig> {
    let mut out = Vec::new();
    for encoding in [Encoding::Sensors, Encoding::Position] {
        for moves in [Moves::Relative, Moves::Absolute] {
            out.push(MazeConfig {
                encoding,
                moves,
                rewards: snakelab::env::maze::MazeRewards { bump: -3.0, ..Default::default() },
            });
        }
    }
    out
}

#[test]
fn model_steps_match_environment_steps() {
    for config in configs() {
        let mut env = MazeEnv::new(Maze::paper_repaired(), config.clone()).unwrap();
        let model = env.compile();
        let mut rng = Rng::seed(11);
        let mut obs = env.reset(None);
        let mut state = model.start as usize;
        for _ in 0..5000 {
            assert_eq!(model.obs[state] as usize, obs, "{config:?}");
            let action = rng.below(model.actions);
            let step = env.step(&action).unwrap();
            let next = model.next[state * model.actions + action] as usize;
            assert_eq!(next, pose_index(env.maze(), env.pose()));
            assert_eq!(model.reward[state * model.actions + action], step.reward);
            assert_eq!(model.terminal[next], step.terminated);
            (obs, state) = if step.terminated {
                (env.reset(None), model.start as usize)
            } else {
                (step.obs, next)
            };
        }
    }
}

#[test]
fn training_on_the_model_equals_training_on_the_environment() {
    for (i, config) in configs().into_iter().enumerate() {
        let seed = 100 + i as u64;
        let learning =
            QLearningConfig { learning_rate: 0.3, ..QLearningConfig::paper_explore_first() };
        let maze = MazeChoice::Generated { rows: 9, cols: 11, loops: 0.2, seed };
        let lab_config = MazeLabConfig {
            maze: maze.clone(),
            env: config.clone(),
            learning: learning.clone(),
            max_steps: 300,
            seed,
        };
        let mut lab = MazeLab::new(lab_config).unwrap();
        let lab_curve: Vec<_> = lab
            .train_episodes(60)
            .unwrap()
            .iter()
            .map(|r| (r.steps, r.total_reward, r.reached_goal))
            .collect();

        let mut env =
            TimeLimit::new(MazeEnv::new(maze.build().unwrap(), config.clone()).unwrap(), 300)
                .unwrap();
        let mut agent = QLearning::new(
            env.observation_space().size(),
            env.action_space().size(),
            learning,
            seed,
        )
        .unwrap();
        let env_curve: Vec<_> = (0..60)
            .map(|_| run_episode(&mut env, &mut agent, Mode::Train, None).unwrap())
            .map(|s| (s.steps, s.total_reward, s.terminated))
            .collect();
        assert_eq!(lab_curve, env_curve, "{config:?}");
        assert_eq!(lab.table(), agent.table(), "{config:?}");
    }
}
