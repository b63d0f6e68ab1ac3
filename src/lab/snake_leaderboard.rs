//! The Snake leaderboard: every entrant plays the same games (game `i` is seeded `seed + i`),
//! scored by final length and steps, with their spread. Resumable, so the page's worker can
//! play it in slices and show it filling up.

use serde::{Deserialize, Serialize};

use crate::env::snake_game::{Death, SnakeConfig, SnakeEnv, StateBits, Status};
use crate::env::{Env, Step};
use crate::error::{Error, Result};
use crate::planner::snake::SnakePolicy;

#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct LeaderboardConfig {
    /// Board and rules. Default: 8×8 (the board of chuyangliu/snake's records), other fields
    /// as [`SnakeConfig::default`].
    pub env: SnakeConfig,
    /// Games per entrant. Default 1000.
    pub games: usize,
    /// Game `i` is seeded `seed + i`. Default 0.
    pub seed: u64,
}

impl Default for LeaderboardConfig {
    fn default() -> Self {
        LeaderboardConfig { env: SnakeConfig::square(8), games: 1000, seed: 0 }
    }
}

impl LeaderboardConfig {
    pub fn validate(&self) -> Result<()> {
        self.env.validate()?;
        if self.games == 0 {
            return Err(Error::config("games", "must be at least 1"));
        }
        Ok(())
    }
}

/// How a game ended.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum End {
    /// The body filled the board.
    Won,
    Died(Death),
    /// Went `max_steps_per_food` steps without eating (truncated).
    Starved,
}

#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub struct GameResult {
    pub length: usize,
    pub steps: usize,
    pub end: End,
}

/// Plays one game from `env.reset(Some(seed))` to its end.
pub fn play_game(env: &mut SnakeEnv<StateBits>, policy: &mut dyn SnakePolicy, seed: u64) -> Result<GameResult> {
    env.reset(Some(seed));
    policy.reset(env.game());
    loop {
        let action = policy.act(env.game())?;
        let Step { terminated, truncated, .. } = env.step(&action)?;
        if terminated || truncated {
            let game = env.game();
            let end = match game.status() {
                Status::Won => End::Won,
                Status::Dead(death) => End::Died(death),
                Status::Playing => End::Starved,
            };
            return Ok(GameResult { length: game.len(), steps: game.steps(), end });
        }
    }
}

/// Mean, population standard deviation, min and max.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct Spread {
    pub mean: f64,
    pub std: f64,
    pub min: f64,
    pub max: f64,
}

impl Spread {
    pub fn of(values: impl Iterator<Item = f64> + Clone) -> Spread {
        let n = values.clone().count().max(1) as f64;
        let mean = values.clone().sum::<f64>() / n;
        let var = values.clone().map(|v| (v - mean) * (v - mean)).sum::<f64>() / n;
        let min = values.clone().fold(f64::INFINITY, f64::min);
        let max = values.fold(f64::NEG_INFINITY, f64::max);
        Spread { mean, std: libm::sqrt(var), min, max }
    }
}

/// One row of the table.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Standing {
    pub name: String,
    /// How the entrant got its policy (e.g. a learner's training budget); empty for planners.
    pub note: String,
    pub games: usize,
    pub length: Spread,
    pub steps: Spread,
    pub won: usize,
    pub died_wall: usize,
    pub died_obstacle: usize,
    pub died_body: usize,
    pub starved: usize,
}

pub struct Entrant {
    pub name: String,
    pub note: String,
    pub policy: Box<dyn SnakePolicy>,
    pub results: Vec<GameResult>,
}

pub struct Leaderboard {
    config: LeaderboardConfig,
    env: SnakeEnv<StateBits>,
    entrants: Vec<Entrant>,
}

impl Leaderboard {
    pub fn new(config: LeaderboardConfig) -> Result<Leaderboard> {
        config.validate()?;
        let env = SnakeEnv::new(config.env.clone(), config.seed)?;
        Ok(Leaderboard { config, env, entrants: Vec::new() })
    }

    pub fn config(&self) -> &LeaderboardConfig {
        &self.config
    }

    pub fn add(&mut self, name: impl Into<String>, note: impl Into<String>, policy: Box<dyn SnakePolicy>) {
        self.entrants.push(Entrant { name: name.into(), note: note.into(), policy, results: Vec::new() });
    }

    pub fn entrants(&self) -> &[Entrant] {
        &self.entrants
    }

    /// Games finished by every entrant.
    pub fn games_played(&self) -> usize {
        self.entrants.iter().map(|e| e.results.len()).min().unwrap_or(0)
    }

    pub fn done(&self) -> bool {
        self.games_played() >= self.config.games
    }

    /// Plays up to `games` more games for every entrant (fewer once the total is reached).
    pub fn play(&mut self, games: usize) -> Result<()> {
        for entrant in &mut self.entrants {
            let first = entrant.results.len();
            let last = (first + games).min(self.config.games);
            for i in first..last {
                let result = play_game(&mut self.env, entrant.policy.as_mut(), self.config.seed.wrapping_add(i as u64))?;
                entrant.results.push(result);
            }
        }
        Ok(())
    }

    /// Plays until every entrant has played all its games.
    pub fn play_all(&mut self) -> Result<()> {
        self.play(self.config.games)
    }

    /// Rows by mean length, best first (fewer steps first on ties).
    pub fn standings(&self) -> Vec<Standing> {
        let mut rows: Vec<Standing> = self.entrants.iter().map(standing).collect();
        rows.sort_by(|a, b| b.length.mean.total_cmp(&a.length.mean).then(a.steps.mean.total_cmp(&b.steps.mean)));
        rows
    }

    /// The table as markdown.
    pub fn markdown(&self) -> String {
        markdown(&self.standings(), &self.config)
    }
}

fn standing(e: &Entrant) -> Standing {
    let count = |pred: fn(&End) -> bool| e.results.iter().filter(|r| pred(&r.end)).count();
    Standing {
        name: e.name.clone(),
        note: e.note.clone(),
        games: e.results.len(),
        length: Spread::of(e.results.iter().map(|r| r.length as f64)),
        steps: Spread::of(e.results.iter().map(|r| r.steps as f64)),
        won: count(|e| *e == End::Won),
        died_wall: count(|e| *e == End::Died(Death::Wall)),
        died_obstacle: count(|e| *e == End::Died(Death::Obstacle)),
        died_body: count(|e| *e == End::Died(Death::Body)),
        starved: count(|e| *e == End::Starved),
    }
}

/// Renders standings as a markdown table.
pub fn markdown(rows: &[Standing], config: &LeaderboardConfig) -> String {
    let env = &config.env;
    let mut out = format!(
        "Snake leaderboard: {}x{} board, start length {}, {} games per agent (seeds {}..{}), truncated after {} steps without food.\n\n",
        env.rows,
        env.cols,
        env.initial_length,
        config.games,
        config.seed,
        config.seed.wrapping_add(config.games as u64),
        env.hunger_limit()
    );
    out.push_str("| agent | mean length | std | min | max | mean steps | std | min | max | full board | wall | body | starved | notes |\n");
    out.push_str("|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---|\n");
    for r in rows {
        out.push_str(&format!(
            "| {} | {:.2} | {:.2} | {} | {} | {:.2} | {:.2} | {} | {} | {} | {} | {} | {} | {} |\n",
            r.name,
            r.length.mean,
            r.length.std,
            r.length.min,
            r.length.max,
            r.steps.mean,
            r.steps.std,
            r.steps.min,
            r.steps.max,
            r.won,
            r.died_wall + r.died_obstacle,
            r.died_body,
            r.starved,
            r.note
        ));
    }
    out
}
