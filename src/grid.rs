//! The grid vocabulary the maze and the Snake game share: cells as `(row, col)` with rows growing
//! downwards, the four compass headings, and the moves between neighbouring cells.

use serde::{Deserialize, Serialize};

/// A grid cell as `(row, col)`; row 0 is the top.
pub type Cell = (usize, usize);

/// One of the four compass directions, numbered clockwise from up (the order of
/// [`Heading::ALL`], of [`Heading::index`] and of every layout and observation that encodes one).
#[cfg_attr(feature = "ts", derive(specta::Type))]
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Heading {
    /// Towards row 0.
    Up,
    /// Towards higher columns.
    Right,
    /// Towards higher rows.
    Down,
    /// Towards column 0.
    Left,
}

impl Heading {
    /// All four, clockwise from [`Heading::Up`]: searches try neighbours in this order.
    pub const ALL: [Heading; 4] = [Heading::Up, Heading::Right, Heading::Down, Heading::Left];

    /// 0 up, 1 right, 2 down, 3 left.
    pub fn index(self) -> usize {
        self as usize
    }

    /// The heading numbered `i` (modulo 4, so `index + 1` turns right).
    pub fn from_index(i: usize) -> Heading {
        Heading::ALL[i % 4]
    }

    /// A quarter turn anticlockwise.
    pub fn turned_left(self) -> Heading {
        Heading::from_index(self.index() + 3)
    }

    /// A quarter turn clockwise.
    pub fn turned_right(self) -> Heading {
        Heading::from_index(self.index() + 1)
    }

    /// `(d_row, d_col)` of one step this way.
    pub fn delta(self) -> (isize, isize) {
        match self {
            Heading::Up => (-1, 0),
            Heading::Right => (0, 1),
            Heading::Down => (1, 0),
            Heading::Left => (0, -1),
        }
    }
}

/// The cell one step from `cell` towards `heading`, if it is on a `rows`×`cols` grid.
pub fn neighbour(rows: usize, cols: usize, (r, c): Cell, heading: Heading) -> Option<Cell> {
    let (dr, dc) = heading.delta();
    let (nr, nc) = (r as isize + dr, c as isize + dc);
    (nr >= 0 && nc >= 0 && (nr as usize) < rows && (nc as usize) < cols)
        .then_some((nr as usize, nc as usize))
}

/// The heading of the step from `from` to the adjacent cell `to`; `None` if they are not
/// 4-neighbours.
pub fn heading_between(from: Cell, to: Cell) -> Option<Heading> {
    Heading::ALL.into_iter().find(|h| {
        let (dr, dc) = h.delta();
        from.0 as isize + dr == to.0 as isize && from.1 as isize + dc == to.1 as isize
    })
}
