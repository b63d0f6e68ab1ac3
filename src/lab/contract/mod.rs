//! The one contract every lab keeps, so an experiment (and, later, the wasm facade and Python)
//! drives any lab the same way: build it from its config JSON with a seed, [`Lab::advance`] it
//! by learner steps, read its clock and record layout from [`Lab::info`], read its learning curve
//! as numbered records with named numeric fields ([`Lab::records_since`]), and save and restore
//! it.
//!
//! The impls (in `labs`) only delegate to each lab's own methods: a lab driven through the
//! contract takes exactly the steps its own `advance` would, so its goldens hold.
//!
//! ```
//! use snakelab::lab::{Lab, LabKind};
//!
//! let mut lab = LabKind::Maze.build("{}", 7)?;
//! lab.advance(500)?;
//! let info = lab.info();
//! assert_eq!((info.record, info.clock.seconds_per_step), ("episode", None));
//! let records = lab.records_since(0);
//! assert_eq!(records.first, 1);
//! assert_eq!(records.len(), lab.record_count());
//! let steps = records.column("steps").expect("a maze record has steps");
//! assert!(steps.iter().sum::<f64>() <= 500.0);
//! # Ok::<(), snakelab::Error>(())
//! ```

mod labs;
pub mod page;

use serde::de::DeserializeOwned;
use serde::{Deserialize, Serialize};

use crate::error::{Error, Result};

/// What one learner step is, in the lab's own time.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Clock {
    /// What one learner step is: `move` (maze, Snake), `decision` (light snake), `step`
    /// (Pendulum, CartPole), `action` (crawler).
    pub step: &'static str,
    /// Simulated seconds one learner step stands for, from the config (the light snake's
    /// decision and the crawler's action: their physics steps per step × `world.dt`; Pendulum's
    /// 0.05 s and CartPole's 0.02 s); `None` where the task has no simulated time (maze, Snake).
    pub seconds_per_step: Option<f64>,
}

/// What does not change while a lab trains: its name, task, clock, record layout and the
/// config it runs.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct LabInfo {
    /// The lab, as [`LabKind::name`] spells it.
    pub lab: &'static str,
    /// The task it trains on: the lab's name, or the deep lab's task (`pendulum`, `cartpole`,
    /// `crawler`).
    pub task: &'static str,
    /// What one learner step is.
    pub clock: Clock,
    /// What one record is: `episode`, or `trial` (light snake). Records are numbered from 1.
    pub record: &'static str,
    /// The records' numeric fields, in the order [`Records::values`] holds them.
    pub fields: &'static [&'static str],
    /// The field that holds a record's learner steps (summed over the records, the steps
    /// trained up to the record's end).
    pub steps_field: &'static str,
    /// The config the lab runs, defaults written out.
    pub config: serde_json::Value,
}

/// A run of consecutive records of a learning curve, as a flat table.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Records {
    /// The field names, as in [`LabInfo::fields`].
    pub fields: &'static [&'static str],
    /// The number of the first record (from 1); the others follow without gaps.
    pub first: usize,
    /// The values record by record, `fields.len()` per record; flags (reached the goal,
    /// terminated) are 0 or 1.
    pub values: Vec<f64>,
}

impl Records {
    /// Records held.
    pub fn len(&self) -> usize {
        self.values.len().checked_div(self.fields.len()).unwrap_or(0)
    }

    /// True when no record is held.
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }

    /// The values of `field`, one per record; `None` for a field the records do not have.
    pub fn column(&self, field: &str) -> Option<Vec<f64>> {
        let at = self.fields.iter().position(|f| *f == field)?;
        Some(self.values.iter().skip(at).step_by(self.fields.len()).copied().collect())
    }

    /// Record `i` of those held (0-based), its values in field order.
    pub fn row(&self, i: usize) -> Option<&[f64]> {
        let width = self.fields.len();
        self.values.get(i * width..(i + 1) * width)
    }

    /// The records numbered `first, first + 1, …` from `items`, each turned into its values.
    fn collect<'a, T: 'a, const N: usize>(
        fields: &'static [&'static str; N],
        first: usize,
        items: impl Iterator<Item = &'a T>,
        row: impl Fn(&T) -> [f64; N],
    ) -> Records {
        Records { fields, first, values: items.flat_map(row).collect() }
    }
}

/// A lab the experiment, and later the wasm facade and Python, drive without knowing which.
/// Training only: watching, editing and exporting stay on each lab's own type.
///
/// The trait's methods are named as the labs' own are; on a concrete lab the lab's own method
/// wins (`lab.advance(n, mode)`), through the contract call `Lab::advance(&mut lab, n)` or use a
/// `dyn Lab`.
pub trait Lab: Send {
    /// The lab built from its config JSON (missing fields take their defaults, as the lab's own
    /// `from_json` reads them), with `seed` in place of the config's.
    fn from_config_json(json: &str, seed: u64) -> Result<Self>
    where
        Self: Sized;

    /// The lab a [`Lab::snapshot`] was taken of, as the lab's own `restore` reads it.
    fn restore(bytes: &[u8]) -> Result<Self>
    where
        Self: Sized;

    /// Its name, clock, record layout and config.
    fn info(&self) -> LabInfo;

    /// Trains `steps` learner steps (episodes run on across calls); returns the steps taken.
    fn advance(&mut self, steps: usize) -> Result<usize>;

    /// Records finished since the start (dropped ones included), the number of the newest.
    fn record_count(&self) -> usize;

    /// The records numbered `from + 1` and later that are still kept (`from` = records the
    /// reader already has; 0 for all).
    fn records_since(&self, from: usize) -> Records;

    /// The lab as bytes [`Lab::restore`] reads; refused where the lab's own snapshot refuses
    /// (the light snake, deep and Snake labs save between episodes only).
    fn snapshot(&self) -> Result<Vec<u8>>;
}

/// Every lab behind the contract, by name.
#[cfg_attr(feature = "ts", derive(specta::Type))]
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum LabKind {
    /// [`crate::lab::maze::MazeLab`]. The default.
    #[default]
    Maze,
    /// [`crate::lab::light_snake::LightSnakeLab`].
    LightSnake,
    /// [`crate::lab::deep::DeepLab`]: Pendulum, CartPole or the crawler, by its `task`.
    Deep,
    /// [`crate::lab::snake_game::SnakeGameLab`], through its learners.
    SnakeGame,
}

impl LabKind {
    /// Every lab, in this order.
    pub const ALL: [LabKind; 4] =
        [LabKind::Maze, LabKind::LightSnake, LabKind::Deep, LabKind::SnakeGame];

    /// The name configs use: `maze`, `light-snake`, `deep`, `snake-game`.
    pub fn name(self) -> &'static str {
        match self {
            LabKind::Maze => "maze",
            LabKind::LightSnake => "light-snake",
            LabKind::Deep => "deep",
            LabKind::SnakeGame => "snake-game",
        }
    }

    /// The lab called `name`; the error lists the known names.
    pub fn parse(name: &str) -> Result<LabKind> {
        LabKind::ALL.into_iter().find(|k| k.name() == name).ok_or_else(|| {
            let known: Vec<&str> = LabKind::ALL.iter().map(|k| k.name()).collect();
            Error::config("lab", format!("unknown lab '{name}' (known: {})", known.join(", ")))
        })
    }

    /// This lab built from `json` with `seed` (see [`Lab::from_config_json`]).
    pub fn build(self, json: &str, seed: u64) -> Result<Box<dyn Lab>> {
        use crate::lab::{deep, light_snake, maze, snake_game};
        Ok(match self {
            LabKind::Maze => Box::new(maze::MazeLab::from_config_json(json, seed)?),
            LabKind::LightSnake => {
                Box::new(light_snake::LightSnakeLab::from_config_json(json, seed)?)
            }
            LabKind::Deep => Box::new(deep::DeepLab::from_config_json(json, seed)?),
            LabKind::SnakeGame => Box::new(snake_game::SnakeGameLab::from_config_json(json, seed)?),
        })
    }

    /// This lab restored from a snapshot of it (see [`Lab::restore`]).
    pub fn restore(self, bytes: &[u8]) -> Result<Box<dyn Lab>> {
        use crate::lab::{deep, light_snake, maze, snake_game};
        Ok(match self {
            LabKind::Maze => Box::new(<maze::MazeLab as Lab>::restore(bytes)?),
            LabKind::LightSnake => Box::new(<light_snake::LightSnakeLab as Lab>::restore(bytes)?),
            LabKind::Deep => Box::new(<deep::DeepLab as Lab>::restore(bytes)?),
            LabKind::SnakeGame => Box::new(<snake_game::SnakeGameLab as Lab>::restore(bytes)?),
        })
    }

    /// `json` read as this lab's config and written back with every default filled in: the
    /// settings a config can name (an experiment checks a swept setting's path against it).
    pub fn full_config(self, json: &str) -> Result<serde_json::Value> {
        use crate::lab::{deep, light_snake, maze, snake_game};
        match self {
            LabKind::Maze => full::<maze::MazeLabConfig>(json),
            LabKind::LightSnake => full::<light_snake::LightSnakeLabConfig>(json),
            LabKind::Deep => full::<deep::DeepLabConfig>(json),
            LabKind::SnakeGame => full::<snake_game::SnakeGameLabConfig>(json),
        }
    }
}

fn full<T: Serialize + DeserializeOwned>(json: &str) -> Result<serde_json::Value> {
    let config: T = crate::error::config_from_json(json)?;
    Ok(to_json(&config))
}

/// A config as a JSON value; the configs are plain data, so this cannot fail.
fn to_json(config: &impl Serialize) -> serde_json::Value {
    serde_json::to_value(config).unwrap_or(serde_json::Value::Null)
}
