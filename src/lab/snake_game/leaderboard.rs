//! The Snake leaderboard: every entrant plays the same games (game `i` is seeded `seed + i`),
//! scored by final length and steps, with their spread. Resumable, so the page's worker can
//! play it in slices and show it filling up.

use serde::{Deserialize, Serialize};

use crate::env::snake::{Death, SnakeConfig};
use crate::env::snake::{End, Game, GameResult, MapConfig, MapEnv};
use crate::error::{Error, Result};
use crate::lab::snake_game::rollout;
use crate::planner::snake::SnakePolicy;

/// What the leaderboard plays: the map, the number of games and the seed of the first.
#[cfg_attr(feature = "ts", derive(specta::Type))]
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct LeaderboardConfig {
    /// Map and rules. Default: an 8×8 board (the board of chuyangliu/snake's records), other
    /// fields as [`SnakeConfig::default`].
    pub map: MapConfig,
    /// Games per entrant. Default 1000.
    pub games: usize,
    /// Game `i` is seeded `seed + i`. Default 0.
    pub seed: u64,
}

impl Default for LeaderboardConfig {
    fn default() -> Self {
        LeaderboardConfig { map: MapConfig::Board(SnakeConfig::square(8)), games: 1000, seed: 0 }
    }
}

impl LeaderboardConfig {
    /// Checks the map and that at least one game is played.
    pub fn validate(&self) -> Result<()> {
        self.map.validate().map_err(|e| e.within("map"))?;
        if !(1..=1_000_000).contains(&self.games) {
            return Err(Error::config(
                "games",
                format!("must be in 1..=1000000, got {}", self.games),
            ));
        }
        Ok(())
    }
}

/// Mean, population standard deviation, min and max (all 0 for no values).
#[cfg_attr(feature = "ts", derive(specta::Type))]
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct Spread {
    /// Mean.
    pub mean: f64,
    /// Standard deviation (population).
    pub std: f64,
    /// Smallest value.
    pub min: f64,
    /// Largest value.
    pub max: f64,
}

impl Spread {
    /// The spread of `values` (all zero when there are none).
    pub fn of(values: impl Iterator<Item = f64> + Clone) -> Spread {
        let n = values.clone().count() as f64;
        if n == 0.0 {
            return Spread { mean: 0.0, std: 0.0, min: 0.0, max: 0.0 };
        }
        let mean = values.clone().sum::<f64>() / n;
        let var = values.clone().map(|v| (v - mean) * (v - mean)).sum::<f64>() / n;
        let min = values.clone().fold(f64::INFINITY, f64::min);
        let max = values.fold(f64::NEG_INFINITY, f64::max);
        Spread { mean, std: libm::sqrt(var), min, max }
    }
}

/// One row of the table.
#[cfg_attr(feature = "ts", derive(specta::Type))]
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Standing {
    /// The entrant's name.
    pub name: String,
    /// How the entrant got its policy (e.g. a learner's training budget); empty for planners.
    pub note: String,
    /// Games played.
    pub games: usize,
    /// Final body length.
    pub length: Spread,
    /// Moves made.
    pub steps: Spread,
    /// Games that filled the board.
    pub won: usize,
    /// Games lost to a wall.
    pub died_wall: usize,
    /// Games lost to an obstacle.
    pub died_obstacle: usize,
    /// Games lost to the body.
    pub died_body: usize,
    /// Games cut for going too long without food.
    pub starved: usize,
    /// Hit the endless map's total step limit.
    pub time_up: usize,
}

impl Standing {
    /// The standing of one entrant from its results.
    pub fn of(name: &str, note: &str, results: &[GameResult]) -> Standing {
        let count = |end: End| results.iter().filter(|r| r.end == end).count();
        Standing {
            name: name.into(),
            note: note.into(),
            games: results.len(),
            length: Spread::of(results.iter().map(|r| r.length as f64)),
            steps: Spread::of(results.iter().map(|r| r.steps as f64)),
            won: count(End::Won),
            died_wall: count(End::Died(Death::Wall)),
            died_obstacle: count(End::Died(Death::Obstacle)),
            died_body: count(End::Died(Death::Body)),
            starved: count(End::Starved),
            time_up: count(End::TimeUp),
        }
    }

    /// By mean length, best first; fewer steps first on ties.
    pub fn sort(rows: &mut [Standing]) {
        rows.sort_by(|a, b| {
            b.length.mean.total_cmp(&a.length.mean).then(a.steps.mean.total_cmp(&b.steps.mean))
        });
    }
}

/// One entrant: its policy and the games it has played.
pub struct Entrant {
    /// The entrant's name.
    pub name: String,
    /// How it got its policy; empty for planners.
    pub note: String,
    /// What it plays with.
    pub policy: Box<dyn SnakePolicy>,
    /// Its finished games, in seed order.
    pub results: Vec<GameResult>,
}

/// Every entrant playing the same seeded games, and their standings.
pub struct Leaderboard {
    config: LeaderboardConfig,
    map_env: MapEnv,
    entrants: Vec<Entrant>,
    /// Rows of games played by hand (a person at the page), one game each.
    players: Vec<Standing>,
}

impl Leaderboard {
    /// An empty leaderboard.
    pub fn new(config: LeaderboardConfig) -> Result<Leaderboard> {
        config.validate()?;
        let map_env = MapEnv::new(&config.map, config.seed)?;
        Ok(Leaderboard { config, map_env, entrants: Vec::new(), players: Vec::new() })
    }

    /// The settings it was built with.
    pub fn config(&self) -> &LeaderboardConfig {
        &self.config
    }

    /// Adds an entrant.
    pub fn add(
        &mut self,
        name: impl Into<String>,
        note: impl Into<String>,
        policy: Box<dyn SnakePolicy>,
    ) {
        self.entrants.push(Entrant {
            name: name.into(),
            note: note.into(),
            policy,
            results: Vec::new(),
        });
    }

    /// The entrants, in the order they were added.
    pub fn entrants(&self) -> &[Entrant] {
        &self.entrants
    }

    /// Games finished by every entrant.
    pub fn games_played(&self) -> usize {
        self.entrants.iter().map(|e| e.results.len()).min().unwrap_or(0)
    }

    /// Whether every entrant has played every game.
    pub fn done(&self) -> bool {
        self.games_played() >= self.config.games
    }

    /// Plays up to `games` more games for every entrant (fewer once the total is reached).
    pub fn play(&mut self, games: usize) -> Result<()> {
        for entrant in &mut self.entrants {
            let first = entrant.results.len();
            let last = (first + games).min(self.config.games);
            for i in first..last {
                let seed = self.config.seed.wrapping_add(i as u64);
                let result = rollout::play(&mut self.map_env, entrant.policy.as_mut(), seed)?;
                entrant.results.push(result);
            }
        }
        Ok(())
    }

    /// Enters `name`'s game played by hand: its relative `moves` (0 straight, 1 left, 2 right)
    /// replayed on game 0's seed, the game every entrant plays first, as one more row (in place
    /// of an earlier row of that name). A game the moves do not end, or moves past its end, are
    /// an error naming `moves`; the leaderboard is then unchanged.
    pub fn add_played(&mut self, name: &str, moves: &[usize]) -> Result<GameResult> {
        let mut hand = Moves(moves.iter());
        let result = rollout::play(&mut self.map_env, &mut hand, self.config.seed)?;
        if hand.0.len() > 0 {
            let why = format!("the game ended after {} of {} moves", result.steps, moves.len());
            return Err(Error::config("moves", why));
        }
        let note =
            format!("played by hand: game 1 of {} (seed {})", self.config.games, self.config.seed);
        self.players.retain(|row| row.name != name);
        self.players.push(Standing::of(name, &note, &[result]));
        Ok(result)
    }

    /// Plays until every entrant has played all its games.
    pub fn play_all(&mut self) -> Result<()> {
        self.play(self.config.games)
    }

    /// Rows by mean length, best first (fewer steps first on ties).
    pub fn standings(&self) -> Vec<Standing> {
        let mut rows: Vec<Standing> =
            self.entrants.iter().map(|e| Standing::of(&e.name, &e.note, &e.results)).collect();
        rows.extend(self.players.iter().cloned());
        Standing::sort(&mut rows);
        rows
    }

    /// The table as markdown.
    pub fn markdown(&self) -> String {
        markdown(&self.standings(), &self.config)
    }
}

/// Renders standings as a markdown table.
pub fn markdown(rows: &[Standing], config: &LeaderboardConfig) -> String {
    let rules = match &config.map {
        MapConfig::Board(c) => format!(
            "start length {}, truncated after {} steps without food",
            c.initial_length,
            c.hunger_limit()
        ),
        MapConfig::Endless(c) => format!(
            "start length {}, truncated after {} steps without charging",
            c.initial_length, c.max_steps_per_charge
        ),
    };
    let mut out = format!(
        "Snake leaderboard: {}, {rules}; {} games per agent on seeds {}..{}.\n\n",
        config.map.name(),
        config.games,
        config.seed,
        config.seed.wrapping_add(config.games as u64),
    );
    out.push_str("| agent | mean length | std | min | max | mean steps | std | min | max | full board | wall or rock | body | starved | time up | notes |\n");
    out.push_str("|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---|\n");
    for r in rows {
        out.push_str(&format!(
            "| {} | {:.2} | {:.2} | {} | {} | {:.2} | {:.2} | {} | {} | {} | {} | {} | {} | {} | {} |\n",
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
            r.time_up,
            r.note
        ));
    }
    out
}

/// Moves made by hand, as a policy: the next one each turn.
struct Moves<'a>(std::slice::Iter<'a, usize>);

impl SnakePolicy for Moves<'_> {
    fn act(&mut self, _game: &Game) -> Result<usize> {
        let why = "the game is not over when the moves run out";
        self.0.next().copied().ok_or_else(|| Error::config("moves", why))
    }
}
