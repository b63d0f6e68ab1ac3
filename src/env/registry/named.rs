//! The environments by name, each with its config: the settings its lab uses for the robot
//! (never the learner's), plus `max_steps`, the time limit.

use serde::{Deserialize, Serialize};

use super::{AnyEnv, Convert, Value};
use crate::env::cartpole::{self, CartPole};
use crate::env::crawler::{self, Crawler, CrawlerConfig};
use crate::env::light_snake::{self, LightSnakeConfig, LightSnakeEnv};
use crate::env::maze::{self, MazeChoice, MazeConfig, MazeEnv};
use crate::env::pendulum::{self, Pendulum};
use crate::env::serpent::{MAX_VARIABLE_LENGTH, SEGMENTS, SerpentConfig, SerpentEnv};
use crate::env::snake::{Featured, Features, MapConfig, MapEnv};
use crate::env::{Env, MAX_EPISODE_STEPS, Step, TimeLimit};
use crate::error::{Error, Result, config_from_value};
use crate::space::Space;

/// The names [`make`] knows, in the order the docs list them.
pub const ENV_NAMES: [&str; 7] =
    ["maze", "light-snake", "snake", "crawler", "serpent", "cartpole", "pendulum"];

/// The Gymnasium id of each name, as the Python package registers them, in [`ENV_NAMES`] order.
pub const GYM_IDS: [(&str, &str); 7] = [
    ("snakelab/Maze-v0", "maze"),
    ("snakelab/LightSnake-v0", "light-snake"),
    ("snakelab/SnakeGame-v0", "snake"),
    ("snakelab/Crawler-v0", "crawler"),
    ("snakelab/Serpent-v0", "serpent"),
    ("snakelab/CartPole-v0", "cartpole"),
    ("snakelab/Pendulum-v0", "pendulum"),
];

/// The serpent's design when none is given: every variable length at half its maximum, the
/// middle of the design space.
pub const DEFAULT_DESIGN: [f64; SEGMENTS] = [MAX_VARIABLE_LENGTH / 2.0; SEGMENTS];

/// The name a Gymnasium id (`snakelab/Maze-v0`, ...) stands for; an unknown id is refused.
pub fn name_of_id(id: &str) -> Result<&'static str> {
    GYM_IDS.iter().find(|(known, _)| *known == id).map(|(_, name)| *name).ok_or_else(|| {
        let known: Vec<&str> = GYM_IDS.iter().map(|(id, _)| *id).collect();
        Error::config("id", format!("unknown environment '{id}' (known: {})", known.join(", ")))
    })
}

/// `"maze"`: the grid maze with the paper's sensor robot.
#[cfg_attr(feature = "ts", derive(specta::Type))]
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct MazeEnvConfig {
    /// Default the repaired paper maze.
    pub maze: MazeChoice,
    /// Encoding, moves and rewards. Default the paper's.
    pub env: MazeConfig,
    /// Default 1000, as the maze lab.
    pub max_steps: usize,
}

impl Default for MazeEnvConfig {
    fn default() -> Self {
        MazeEnvConfig {
            maze: MazeChoice::default(),
            env: MazeConfig::default(),
            max_steps: maze::EPISODE_STEPS,
        }
    }
}

/// `"light-snake"`: the wire-driven snake and its light, in the arena `env.arena` names.
#[cfg_attr(feature = "ts", derive(specta::Type))]
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct LightSnakeEnvConfig {
    /// Default the light-snake lab's (circle the light, empty arena).
    pub env: LightSnakeConfig,
    /// Decisions per trial. Default 50 s of decisions, as the lab's `trial_seconds`.
    pub max_steps: Option<usize>,
}

/// `"snake"`: the Snake game, on a board or the endless map.
#[cfg_attr(feature = "ts", derive(specta::Type))]
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct SnakeEnvConfig {
    /// Default a 10×10 board.
    pub map: MapConfig,
    /// Float observations for networks; default none: the 11-bit state as one index.
    pub features: Option<Features>,
    /// Default 1,000,000: the game's own hunger limit (or the endless map's limits) cuts first.
    pub max_steps: usize,
}

impl Default for SnakeEnvConfig {
    fn default() -> Self {
        SnakeEnvConfig { map: MapConfig::default(), features: None, max_steps: MAX_EPISODE_STEPS }
    }
}

/// `"crawler"`: the modular crawler.
#[cfg_attr(feature = "ts", derive(specta::Type))]
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct CrawlerEnvConfig {
    /// Default six 1 m modules, the paper's reward.
    pub crawler: CrawlerConfig,
    /// Default 200, the paper's horizon.
    pub max_steps: usize,
}

impl Default for CrawlerEnvConfig {
    fn default() -> Self {
        CrawlerEnvConfig { crawler: CrawlerConfig::default(), max_steps: crawler::EPISODE_STEPS }
    }
}

/// `"serpent"`: the co-design serpent with one body.
#[cfg_attr(feature = "ts", derive(specta::Type))]
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct SerpentEnvConfig {
    /// Default the co-design run's serpent.
    pub env: SerpentConfig,
    /// The 8 variable segment lengths, head to tail, m, each in [0, 0.149]. Default all 0.0745
    /// (half the maximum).
    pub design: Option<Vec<f64>>,
    /// Default `env.episode_steps` (200).
    pub max_steps: Option<usize>,
}

/// `"cartpole"` and `"pendulum"`: Gymnasium's classic tasks.
#[cfg_attr(feature = "ts", derive(specta::Type))]
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct ClassicEnvConfig {
    /// Default Gymnasium's: 500 for CartPole-v1, 200 for Pendulum-v1.
    pub max_steps: Option<usize>,
}

/// Makes the environment called `name` from `config` (an object with the fields of its config
/// struct above; `null` for all defaults), its generator seeded with `seed` (what `reset(None)`
/// goes on from; `reset(Some(seed))` reseeds it). An unknown name or a bad field is an [`Error`]
/// naming it.
pub fn make(name: &str, config: serde_json::Value, seed: u64) -> Result<Box<dyn AnyEnv>> {
    let config = if config.is_null() { serde_json::json!({}) } else { config };
    Ok(match name {
        "maze" => {
            let c: MazeEnvConfig = config_from_value(&config)?;
            let env = MazeEnv::new(c.maze.build()?, c.env)?;
            let mut maze = Named::new("maze", env, c.max_steps, |e| {
                let pose = e.pose();
                vec![pose.cell.0 as f32, pose.cell.1 as f32, pose.heading.index() as f32]
            })?;
            maze.scene = maze_scene;
            Box::new(maze)
        }
        "light-snake" => {
            let c: LightSnakeEnvConfig = config_from_value(&config)?;
            c.env.validate()?;
            let steps =
                c.max_steps.unwrap_or_else(|| c.env.decisions_in(light_snake::TRIAL_SECONDS));
            named("light-snake", LightSnakeEnv::new(c.env, seed)?, steps, LightSnakeEnv::pose)?
        }
        "snake" => {
            let c: SnakeEnvConfig = config_from_value(&config)?;
            let map_env = MapEnv::new(&c.map, seed)?;
            match c.features {
                None => named("snake", map_env, c.max_steps, board)?,
                Some(features) => {
                    named("snake", Featured { map_env, features }, c.max_steps, |f| {
                        board(&f.map_env)
                    })?
                }
            }
        }
        "crawler" => {
            let c: CrawlerEnvConfig = config_from_value(&config)?;
            named("crawler", Crawler::new(c.crawler)?, c.max_steps, Crawler::pose)?
        }
        "serpent" => {
            let c: SerpentEnvConfig = config_from_value(&config)?;
            c.env.validate()?;
            let steps = c.max_steps.unwrap_or(c.env.episode_steps);
            let design = c.design.as_deref().unwrap_or(&DEFAULT_DESIGN);
            named("serpent", SerpentEnv::new(c.env, design)?, steps, SerpentEnv::pose)?
        }
        "cartpole" => {
            let c: ClassicEnvConfig = config_from_value(&config)?;
            let steps = c.max_steps.unwrap_or(cartpole::EPISODE_STEPS);
            named("cartpole", CartPole::new(seed), steps, |e| e.state().map(|x| x as f32).to_vec())?
        }
        "pendulum" => {
            let c: ClassicEnvConfig = config_from_value(&config)?;
            let steps = c.max_steps.unwrap_or(pendulum::EPISODE_STEPS);
            named("pendulum", Pendulum::new(seed), steps, |e| {
                let (theta, theta_dot) = e.state();
                vec![theta as f32, theta_dot as f32, e.last_torque() as f32]
            })?
        }
        other => {
            return Err(Error::config(
                "name",
                format!("unknown environment '{other}' (known: {})", ENV_NAMES.join(", ")),
            ));
        }
    })
}

/// A Snake board as the race view draws it: the layout `SnakeGameLab.boards()` hands out.
pub fn board(map_env: &MapEnv) -> Vec<f32> {
    let mut out = Vec::with_capacity(map_env.layout_len());
    map_env.write_layout(map_env.end(false), &mut out);
    out.into_iter().map(f32::from).collect()
}

/// The maze's [`AnyEnv::scene`]: its size, then every cell.
fn maze_scene(env: &MazeEnv) -> Vec<f32> {
    let maze = env.maze();
    let mut out = vec![maze.rows() as f32, maze.cols() as f32];
    for r in 0..maze.rows() {
        for c in 0..maze.cols() {
            let code = if (r, c) == maze.goal() { 2.0 } else { f32::from(maze.is_wall((r, c))) };
            out.push(code);
        }
    }
    out
}

/// An environment under its time limit, with how to render it and its scene.
struct Named<E> {
    name: &'static str,
    env: TimeLimit<E>,
    render: fn(&E) -> Vec<f32>,
    scene: fn(&E) -> Vec<f32>,
}

impl<E: Env> Named<E> {
    /// An environment with no scene.
    fn new(
        name: &'static str,
        env: E,
        max_steps: usize,
        render: fn(&E) -> Vec<f32>,
    ) -> Result<Named<E>> {
        Ok(Named { name, env: TimeLimit::new(env, max_steps)?, render, scene: |_| Vec::new() })
    }
}

fn named<E>(
    name: &'static str,
    env: E,
    max_steps: usize,
    render: fn(&E) -> Vec<f32>,
) -> Result<Box<dyn AnyEnv>>
where
    E: Env + Send + Sync + 'static,
    E::Obs: Convert,
    E::Action: Convert,
{
    Ok(Box::new(Named::new(name, env, max_steps, render)?))
}

impl<E> AnyEnv for Named<E>
where
    E: Env + Send + Sync,
    E::Obs: Convert,
    E::Action: Convert,
{
    fn name(&self) -> &'static str {
        self.name
    }

    fn observation_space(&self) -> Space {
        self.env.observation_space()
    }

    fn action_space(&self) -> Space {
        self.env.action_space()
    }

    fn reset(&mut self, seed: Option<u64>) -> Value {
        self.env.reset(seed).into_value()
    }

    fn step(&mut self, action: &Value) -> Result<Step<Value>> {
        let step = self.env.step(&E::Action::from_value(action)?)?;
        Ok(Step {
            obs: step.obs.into_value(),
            reward: step.reward,
            terminated: step.terminated,
            truncated: step.truncated,
        })
    }

    fn render(&self) -> Vec<f32> {
        (self.render)(&self.env.inner)
    }

    fn scene(&self) -> Vec<f32> {
        (self.scene)(&self.env.inner)
    }

    fn elapsed(&self) -> usize {
        self.env.elapsed()
    }

    fn max_steps(&self) -> usize {
        self.env.max_steps()
    }
}
