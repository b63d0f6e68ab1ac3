//! One move ahead: for each relative action, whether it kills the snake, whether the snake can
//! still reach its own tail afterwards, and how much free room the head has then. A snake that can
//! reach its tail can always follow it and so cannot be trapped yet; the room tells a dead end
//! from open space when no move keeps the tail in reach.

use super::rules::{Game, LEFT, MAX_SIDE, RIGHT, STRAIGHT};
use crate::grid::{Cell, Heading, neighbour};

/// Cells on the largest board ([`MAX_SIDE`] squared): the search's fixed buffers hold them all.
const MAX_CELLS: usize = MAX_SIDE * MAX_SIDE;

/// What one relative action leads to on the board as it is after the move.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct MoveOutlook {
    /// The move kills the snake (wall, obstacle or body).
    pub fatal: bool,
    /// After the move no path over free cells joins the head to the tail (always true of a fatal
    /// move).
    pub trapped: bool,
    /// Free cells the head can reach after the move (0 for a fatal move). The tail's cell moves
    /// on unless the move eats, and it is then free.
    pub room: usize,
}

const FATAL: MoveOutlook = MoveOutlook { fatal: true, trapped: true, room: 0 };

/// The outlook of straight, left and right, in that order (the actions' numbers).
///
/// Runs one breadth-first search per action on fixed buffers: no allocation.
pub fn outlooks(game: &Game) -> [MoveOutlook; 3] {
    let mut search = Search { seen: [false; MAX_CELLS], queue: [0; MAX_CELLS] };
    [STRAIGHT, LEFT, RIGHT].map(|action| search.outlook(game, action))
}

/// Buffers of a flood fill, reused across the three actions.
struct Search {
    /// Visited, or blocked after the move, indexed `row * cols + col`.
    seen: [bool; MAX_CELLS],
    /// Cell indices waiting to be expanded.
    queue: [u16; MAX_CELLS],
}

impl Search {
    fn outlook(&mut self, game: &Game, action: usize) -> MoveOutlook {
        let Some(head) = game.cell_after(action).filter(|&cell| !game.is_blocked(cell)) else {
            return FATAL;
        };
        let (rows, cols) = (game.rows(), game.cols());
        let body = game.body();
        let eats = game.food() == Some(head);
        // Old body cells still in the body after the move: all of them when it eats, else all
        // but the tail's.
        let kept = if eats { body.len() } else { body.len().saturating_sub(1) };
        let tail = if kept == 0 { head } else { body[kept - 1] };
        let seen = &mut self.seen[..rows * cols];
        for (i, s) in seen.iter_mut().enumerate() {
            *s = game.is_obstacle((i / cols, i % cols));
        }
        for &(r, c) in body.iter().take(kept) {
            seen[r * cols + c] = true;
        }
        let index = |(r, c): Cell| r * cols + c;
        seen[index(head)] = true;
        self.queue[0] = index(head) as u16;
        let (mut read, mut write) = (0, 1);
        let mut tail_reached = tail == head;
        while read < write {
            let at = self.queue[read] as usize;
            read += 1;
            for heading in Heading::ALL {
                let Some(next) = neighbour(rows, cols, (at / cols, at % cols), heading) else {
                    continue;
                };
                tail_reached |= next == tail;
                if !seen[index(next)] {
                    seen[index(next)] = true;
                    self.queue[write] = index(next) as u16;
                    write += 1;
                }
            }
        }
        // Every cell enters the queue at most once, the head included: `write - 1` free cells.
        MoveOutlook { fatal: false, trapped: !tail_reached, room: write - 1 }
    }
}
