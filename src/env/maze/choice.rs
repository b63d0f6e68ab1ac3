//! Which maze to build, as a config names it: the paper's, a seeded random one or one given cell
//! by cell.

use serde::{Deserialize, Serialize};

use super::{Maze, MazeSpec};
use crate::error::Result;

/// Which maze to load.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum MazeChoice {
    /// The paper's maze with (13,11) opened. The default.
    #[default]
    PaperRepaired,
    /// The paper's maze as printed; refused, since its goal is unreachable.
    PaperPrinted,
    /// A seeded random maze (see [`Maze::generate`]).
    Generated {
        /// Rows, 3..=64.
        rows: usize,
        /// Columns, 3..=64.
        cols: usize,
        /// Share (0..=1) of the inner walls between corridors knocked out.
        loops: f64,
        /// Seeds the generator.
        seed: u64,
    },
    /// A maze given cell by cell.
    Custom(MazeSpec),
}

impl MazeChoice {
    /// The maze this choice names.
    pub fn build(&self) -> Result<Maze> {
        match self {
            MazeChoice::PaperRepaired => Ok(Maze::paper_repaired()),
            MazeChoice::PaperPrinted => Ok(Maze::paper_printed()),
            MazeChoice::Generated { rows, cols, loops, seed } => {
                Maze::generate(*rows, *cols, *loops, *seed)
            }
            MazeChoice::Custom(spec) => Maze::new(spec),
        }
    }
}
