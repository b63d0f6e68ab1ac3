//! What a Snake planner's newest decision searched, so a page can draw it on the board: the
//! cells its search expanded and the frontier it left, the path it follows, the Hamiltonian
//! cycle, the safety check's reach and verdict. Recorded only by a planner whose tracing is on
//! (the lab's race boards; never the leaderboard's or an evaluation's games), so the searches
//! pay one untaken branch per expanded cell otherwise.

use crate::grid::Cell;

/// A search's record: the cells it expanded (took off its queue, stack or heap to look at their
/// neighbours), in that order, and the cells still waiting when it stopped.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Expansion {
    /// Expanded cells, in order (a cell expanded twice, as A* may with a stale entry, once).
    pub expanded: Vec<Cell>,
    /// Cells queued but not expanded when it stopped (found its goal or ran dry).
    pub frontier: Vec<Cell>,
}

impl Expansion {
    /// Notes that `cell` was expanded.
    pub(crate) fn expand(trace: &mut Option<&mut Expansion>, cell: Cell) {
        if let Some(t) = trace {
            t.expanded.push(cell);
        }
    }

    /// Notes the frontier the search stopped with.
    pub(crate) fn stop(trace: &mut Option<&mut Expansion>, frontier: impl Iterator<Item = Cell>) {
        if let Some(t) = trace {
            for cell in frontier {
                if !t.expanded.contains(&cell) && !t.frontier.contains(&cell) {
                    t.frontier.push(cell);
                }
            }
        }
    }
}

/// The flood-fill planner's safety check: after a simulated copy has eaten the food along the
/// path, can its head still reach its tail (with slack)? `reached` are the cells that search
/// reached on the simulated board, `free` the cells free there.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct SafetyCheck {
    /// Whether the simulated copy survived the path to the food.
    pub survived: bool,
    /// Cells the search for the tail expanded or queued on the simulated board.
    pub reached: Vec<Cell>,
    /// Free cells on the simulated board (neither body nor obstacle).
    pub free: usize,
    /// Whether the tail was reachable (or the game was won): the path to the food is taken.
    pub safe: bool,
}

/// What one planner decision searched and chose.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct SearchTrace {
    /// The path search that ran toward the food: `bfs`, `a-star`, `dfs`; empty when none ran
    /// this move (a kept plan, or no food).
    pub search: &'static str,
    /// Whether the search ran at this decision (false: a plan kept from an earlier one, whose
    /// search this still is).
    pub fresh: bool,
    /// The search's goal (the food).
    pub goal: Option<Cell>,
    /// The search's expansion (empty when none ran).
    pub expansion: Expansion,
    /// The path the move follows, after the head, the goal last (a kept plan's rest too).
    pub path: Vec<Cell>,
    /// The Hamiltonian planner's cycle in the order it runs (empty for the others).
    pub cycle: Vec<Cell>,
    /// The flood-fill check of the path to the food, when one was made.
    pub check: Option<SafetyCheck>,
    /// How the move was chosen: `path` (along the found or kept path), `cycle` (the next cycle
    /// cell), `shortcut` (a cycle shortcut along the path), `tail` (toward the tail), `roomiest`
    /// (the move with most room).
    pub rule: &'static str,
    /// The relative action chosen (0 straight, 1 left, 2 right).
    pub action: usize,
}

/// A planner's tracing: whether it is on and the newest decision's trace, the state behind
/// [`super::SnakePolicy::set_tracing`] and [`super::SnakePolicy::trace`] that every searching
/// planner keeps alike. A decision takes a trace to fill from [`Tracer::start`] (or
/// [`Tracer::resume`]) and hands it back by [`Tracer::finish`]; while tracing is off both give
/// `None`, so the searches record nothing.
#[derive(Clone, Debug, Default)]
pub(crate) struct Tracer {
    on: bool,
    last: Option<SearchTrace>,
}

impl Tracer {
    /// Turns tracing on or off, forgetting the last trace either way.
    pub(crate) fn set(&mut self, on: bool) {
        self.on = on;
        self.last = None;
    }

    /// Forgets the last trace (a new game has no decision yet).
    pub(crate) fn clear(&mut self) {
        self.last = None;
    }

    /// A blank trace for the coming decision, while tracing is on.
    pub(crate) fn start(&self) -> Option<SearchTrace> {
        self.on.then(SearchTrace::default)
    }

    /// The last decision's trace taken out to carry on (blank if there is none), while tracing is
    /// on: for a planner whose kept plan keeps the trace of the search that made it.
    pub(crate) fn resume(&mut self) -> Option<SearchTrace> {
        self.on.then(|| self.last.take().unwrap_or_default())
    }

    /// Keeps `trace` as the newest decision's (what [`Tracer::start`] or [`Tracer::resume`]
    /// gave, filled in).
    pub(crate) fn finish(&mut self, trace: Option<SearchTrace>) {
        self.last = trace;
    }

    /// `decide` given a blank trace to fill while tracing is on ([`Tracer::start`]), its trace
    /// kept ([`Tracer::finish`]); its action returned. For a planner whose decision needs
    /// nothing else of it (one that does would borrow itself twice: it calls the two itself).
    pub(crate) fn record(
        &mut self,
        decide: impl FnOnce(Option<&mut SearchTrace>) -> usize,
    ) -> usize {
        let mut trace = self.start();
        let action = decide(trace.as_mut());
        self.finish(trace);
        action
    }

    /// The newest decision's trace, if tracing was on for it.
    pub(crate) fn get(&self) -> Option<&SearchTrace> {
        self.last.as_ref()
    }
}

/// `cells` as JSON: each `row * cols + col`.
fn cells_json(cells: &[Cell], cols: usize) -> String {
    let items: Vec<String> = cells.iter().map(|&(r, c)| (r * cols + c).to_string()).collect();
    format!("[{}]", items.join(","))
}

impl SearchTrace {
    /// The trace as a JSON object, cells as `row * cols + col` of a board `cols` wide:
    /// `{search, fresh, goal, expanded, frontier, path, cycle, check: {survived, reached, free,
    /// safe} | null, rule, action}` (`goal` a cell or `null`); `null` for none. Written by `format!`, as
    /// [`crate::agent::q_update::QUpdate::json`] is, for the wasm package's size limit.
    pub fn json(trace: Option<&SearchTrace>, cols: usize) -> String {
        let Some(t) = trace else { return "null".into() };
        let goal = t.goal.map_or_else(|| "null".into(), |(r, c)| (r * cols + c).to_string());
        let check = t.check.as_ref().map_or_else(
            || "null".into(),
            |c| {
                format!(
                    "{{\"survived\":{},\"reached\":{},\"free\":{},\"safe\":{}}}",
                    c.survived,
                    cells_json(&c.reached, cols),
                    c.free,
                    c.safe
                )
            },
        );
        format!(
            "{{\"search\":\"{}\",\"fresh\":{},\"goal\":{goal},\"expanded\":{},\"frontier\":{},\"path\":{},\
             \"cycle\":{},\"check\":{check},\"rule\":\"{}\",\"action\":{}}}",
            t.search,
            t.fresh,
            cells_json(&t.expansion.expanded, cols),
            cells_json(&t.expansion.frontier, cols),
            cells_json(&t.path, cols),
            cells_json(&t.cycle, cols),
            t.rule,
            t.action
        )
    }
}
