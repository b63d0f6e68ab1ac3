//! Snake planners (\[4\], section 3.2.4): policies that read the whole game state and search
//! it, the baselines the learners are measured against on the leaderboard.
//!
//! Every planner returns a relative action (0 straight, 1 left, 2 right). None of the searching
//! planners (all but `random`, the floor) ever picks a move that dies this step while a safe one
//! exists (the tests check it on every move).

mod hamiltonian;
mod search;
pub mod trace;

use serde::{Deserialize, Serialize};

use crate::env::snake::{Game, LEFT, RIGHT, STRAIGHT, SnakeConfig, action_towards};
use crate::error::Result;
use crate::grid::{Cell, Heading, heading_between};
use crate::rng::Rng;

pub use hamiltonian::Hamiltonian;
use search::Obstacles;
use trace::{Expansion, SafetyCheck, SearchTrace, Tracer};

/// A policy over the full game state. Planners implement it; learned agents are wrapped into it
/// for the leaderboard and the race (see `lab::snake_game`). `Send + Sync` so that a lab holding
/// policies can train on another thread (Python releases the GIL while it trains).
pub trait SnakePolicy: Send + Sync {
    /// Called before the first move of every game.
    fn reset(&mut self, _game: &Game) {}
    /// The relative action for the current state.
    fn act(&mut self, game: &Game) -> Result<usize>;
    /// Turns on (or off) recording what each decision searched ([`SnakePolicy::trace`]); a
    /// policy that does not search ignores it. Off unless asked: the race boards ask.
    fn set_tracing(&mut self, _on: bool) {}
    /// What the newest decision searched, while tracing is on (`None` before a decision of this
    /// game, and for a policy that does not search).
    fn trace(&self) -> Option<&SearchTrace> {
        None
    }
}

/// The planners by name, as configs and the page choose them.
#[cfg_attr(feature = "ts", derive(specta::Type))]
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum PlannerKind {
    /// Shortest path to the food by breadth-first search.
    Bfs,
    /// Shortest path to the food by A* (Manhattan heuristic).
    AStar,
    /// Any path to the food by depth-first search.
    Dfs,
    /// BFS to the food, taken only when a simulated copy that eats it can still reach its tail;
    /// otherwise follow the tail by a long path (chuyangliu's "greedy" solver).
    FloodFill,
    /// Follow a Hamiltonian cycle, with shortcuts while the snake is short.
    Hamiltonian,
    /// Greedy toward the food; when that is blocked, keep the obstacle on the right hand.
    WallFollower,
    /// Uniformly random actions: the floor.
    Random,
}

impl PlannerKind {
    /// Every planner, in the order the page lists them.
    pub const ALL: [PlannerKind; 7] = [
        PlannerKind::Hamiltonian,
        PlannerKind::FloodFill,
        PlannerKind::Bfs,
        PlannerKind::AStar,
        PlannerKind::Dfs,
        PlannerKind::WallFollower,
        PlannerKind::Random,
    ];

    /// What the page calls it, in its list of agents.
    pub fn label(self) -> &'static str {
        match self {
            PlannerKind::Bfs => "greedy BFS",
            PlannerKind::AStar => "greedy A*",
            PlannerKind::Dfs => "DFS",
            PlannerKind::FloodFill => {
                "safe BFS (eat only if the tail stays reachable, else follow it)"
            }
            PlannerKind::Hamiltonian => "Hamiltonian cycle + shortcuts",
            PlannerKind::WallFollower => "wall follower (greedy, else obstacle on the right)",
            PlannerKind::Random => "random (the floor)",
        }
    }

    /// The name configs and the page use.
    pub fn name(self) -> &'static str {
        match self {
            PlannerKind::Bfs => "bfs",
            PlannerKind::AStar => "a-star",
            PlannerKind::Dfs => "dfs",
            PlannerKind::FloodFill => "flood-fill",
            PlannerKind::Hamiltonian => "hamiltonian",
            PlannerKind::WallFollower => "wall-follower",
            PlannerKind::Random => "random",
        }
    }

    /// A planner for boards of `config`'s size; `seed` feeds the random one. The Hamiltonian
    /// planner needs an even side.
    pub fn build(self, config: &SnakeConfig, seed: u64) -> Result<Box<dyn SnakePolicy>> {
        Ok(match self {
            PlannerKind::Bfs => Box::new(PathToFood::new(search::bfs_traced, "bfs")),
            PlannerKind::AStar => Box::new(PathToFood::new(search::astar_traced, "a-star")),
            PlannerKind::Dfs => Box::new(PathToFood::new(search::dfs_traced, "dfs")),
            PlannerKind::FloodFill => Box::new(FloodFill::default()),
            PlannerKind::Hamiltonian => Box::new(Hamiltonian::new(config.rows, config.cols)?),
            PlannerKind::WallFollower => Box::new(WallFollower),
            PlannerKind::Random => Box::new(RandomPolicy(Rng::seed(seed))),
        })
    }
}

/// The action that moves the head onto the adjacent `cell` (straight if it is not adjacent or
/// behind, which no caller asks for).
pub fn action_to(game: &Game, cell: Cell) -> usize {
    heading_between(game.head(), cell)
        .and_then(|h| action_towards(game.heading(), h))
        .unwrap_or(STRAIGHT)
}

const ACTIONS: [usize; 3] = [STRAIGHT, LEFT, RIGHT];

/// The move with the most room after it: among the moves that do not die now, the one whose
/// cell reaches the most free cells once made (straight first on ties). Straight when every
/// move dies.
pub fn roomiest(game: &Game) -> usize {
    let mut best = (STRAIGHT, 0);
    for action in ACTIONS {
        if game.is_fatal(action) {
            continue;
        }
        let mut after = game.clone();
        // A non-fatal move on a live game cannot fail.
        if after.step(action).is_err() {
            continue;
        }
        let room = search::flood_area(&Obstacles::fixed(&after), after.head());
        if room > best.1 {
            best = (action, room);
        }
    }
    best.0
}

type PathSearch =
    fn(&Obstacles, (Cell, Heading), Cell, Option<&mut Expansion>) -> Option<Vec<Cell>>;

/// Follows a path to the food, planned when there is none to follow (the food moved, or the
/// next cell is blocked); with no path, the roomiest move. Keeping the plan matters for DFS,
/// whose re-planned paths would wander in circles; for BFS and A* a kept path stays shortest.
struct PathToFood {
    search: PathSearch,
    /// The search's name, as traces give it.
    name: &'static str,
    plan: Vec<Cell>,
    target: Option<Cell>,
    /// The newest decision's trace, when tracing (a kept plan keeps the search that made it).
    tracer: Tracer,
}

impl PathToFood {
    fn new(search: PathSearch, name: &'static str) -> Self {
        PathToFood { search, name, plan: Vec::new(), target: None, tracer: Tracer::default() }
    }
}

impl SnakePolicy for PathToFood {
    fn reset(&mut self, _game: &Game) {
        self.plan.clear();
        self.tracer.clear();
    }

    fn act(&mut self, game: &Game) -> Result<usize> {
        let stale = self.target != game.food()
            || self.plan.last().is_none_or(|&next| {
                heading_between(game.head(), next).is_none() || game.is_blocked(next)
            });
        // A kept plan keeps the trace of the search that made it.
        let mut trace = self.tracer.resume();
        if let Some(t) = trace.as_mut() {
            t.fresh = false;
        }
        if stale {
            self.target = game.food();
            if let Some(t) = trace.as_mut() {
                let (search, goal) = (self.name, game.food());
                *t = SearchTrace { search, fresh: true, goal, ..SearchTrace::default() };
            }
            let expansion = trace.as_mut().map(|t| &mut t.expansion);
            let start = (game.head(), game.heading());
            self.plan = game
                .food()
                .and_then(|food| (self.search)(&Obstacles::timed(game), start, food, expansion))
                .unwrap_or_default();
            self.plan.reverse();
        }
        let (action, rule) = match self.plan.last() {
            Some(&next) => (action_to(game, next), "path"),
            None => (roomiest(game), "roomiest"),
        };
        if let Some(t) = trace.as_mut() {
            t.path = self.plan.iter().rev().copied().collect();
            (t.rule, t.action) = (rule, action);
        }
        self.tracer.finish(trace);
        self.plan.pop();
        Ok(action)
    }

    fn set_tracing(&mut self, on: bool) {
        self.tracer.set(on);
    }

    fn trace(&self) -> Option<&SearchTrace> {
        self.tracer.get()
    }
}

/// How many extra moves the tail must be able to lag for the way back to it to count: food
/// appearing on that way and eaten would hold the tail back. Mean length on 8×8 over 2×2000
/// games: slack 0 → 57.8, 1 → 60.6, 2 → 61.0, 3 → 61.5, 4 → 61.2, 5 → 15 (it starves).
const TAIL_SLACK: u32 = 3;

/// Whether the snake in `game` has a way to where its tail is now, with [`TAIL_SLACK`] to spare
/// (the timed obstacles already keep the head out of the tail's cell on the first move); the
/// search's expansion goes to `trace` when one is given.
fn can_reach_tail(game: &Game, trace: Option<&mut Expansion>) -> bool {
    game.len() > 1
        && search::bfs_traced(
            &Obstacles::delayed(game, TAIL_SLACK),
            (game.head(), game.heading()),
            game.tail(),
            trace,
        )
        .is_some()
}

/// The first step toward the tail: along the longest path over the body as it stands, if
/// that path is longer than one step (a one-step path runs into the tail before it moves);
/// else along the shortest path through cells the body will have left in time.
pub fn follow_tail(game: &Game) -> Option<usize> {
    tail_path(game).map(|path| action_to(game, path[0]))
}

/// The path [`follow_tail`] takes its first step along.
fn tail_path(game: &Game) -> Option<Vec<Cell>> {
    if game.len() < 2 {
        return None;
    }
    let start = (game.head(), game.heading());
    let mut fixed = Obstacles::fixed(game);
    fixed.clear(game.tail());
    let long = search::longest(&fixed, start, game.tail()).filter(|p| p.len() > 1);
    long.or_else(|| search::bfs(&Obstacles::timed(game), start, game.tail()))
}

/// The flood-fill planner, tracing its decisions when asked.
#[derive(Default)]
struct FloodFill {
    tracer: Tracer,
}

impl SnakePolicy for FloodFill {
    fn reset(&mut self, _game: &Game) {
        self.tracer.clear();
    }

    fn act(&mut self, game: &Game) -> Result<usize> {
        Ok(self.tracer.record(|trace| flood_fill_action(game, trace)))
    }

    fn set_tracing(&mut self, on: bool) {
        self.tracer.set(on);
    }

    fn trace(&self) -> Option<&SearchTrace> {
        self.tracer.get()
    }
}

/// The flood-fill planner's decision (the Hamiltonian planner falls back on it too), noting its
/// searches, safety check and rule in `trace` when one is given.
pub(crate) fn flood_fill_action(game: &Game, mut trace: Option<&mut SearchTrace>) -> usize {
    let start = (game.head(), game.heading());
    if let Some(t) = trace.as_deref_mut() {
        (t.search, t.fresh, t.goal) = ("bfs", true, game.food());
    }
    let expansion = trace.as_deref_mut().map(|t| &mut t.expansion);
    if let Some(path) = game
        .food()
        .and_then(|food| search::bfs_traced(&Obstacles::timed(game), start, food, expansion))
    {
        let mut ahead = game.clone();
        let mut alive = true;
        for &cell in &path {
            let action = action_to(&ahead, cell);
            if ahead.step(action).map_or(true, |o| o.death.is_some()) {
                alive = false;
                break;
            }
        }
        let mut reach = trace.is_some().then(Expansion::default);
        let safe = alive && (ahead.is_over() || can_reach_tail(&ahead, reach.as_mut()));
        if let Some(t) = trace.as_deref_mut() {
            let reach = reach.unwrap_or_default();
            t.check = Some(SafetyCheck {
                survived: alive,
                reached: reach.expanded.into_iter().chain(reach.frontier).collect(),
                free: ahead.capacity().saturating_sub(ahead.len()),
                safe,
            });
        }
        if safe {
            let action = action_to(game, path[0]);
            if let Some(t) = trace {
                (t.path, t.rule, t.action) = (path, "path", action);
            }
            return action;
        }
    }
    let tail = tail_path(game);
    let (action, rule) = match &tail {
        Some(path) => (action_to(game, path[0]), "tail"),
        None => (roomiest(game), "roomiest"),
    };
    if let Some(t) = trace {
        (t.path, t.rule, t.action) = (tail.unwrap_or_default(), rule, action);
    }
    action
}

struct WallFollower;

impl SnakePolicy for WallFollower {
    fn act(&mut self, game: &Game) -> Result<usize> {
        let head = game.head();
        let closer = |action: usize| match (game.cell_after(action), game.food()) {
            (Some(cell), Some(food)) => {
                cell.0.abs_diff(food.0) + cell.1.abs_diff(food.1)
                    < head.0.abs_diff(food.0) + head.1.abs_diff(food.1)
            }
            _ => false,
        };
        let toward = ACTIONS.into_iter().find(|&a| !game.is_fatal(a) && closer(a));
        let right_hand = [RIGHT, STRAIGHT, LEFT].into_iter().find(|&a| !game.is_fatal(a));
        Ok(toward.or(right_hand).unwrap_or(STRAIGHT))
    }
}

struct RandomPolicy(Rng);

impl SnakePolicy for RandomPolicy {
    fn act(&mut self, _game: &Game) -> Result<usize> {
        Ok(self.0.below(3))
    }
}
