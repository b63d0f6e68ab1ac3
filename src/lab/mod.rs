//! Interactive sessions: an environment, a learner and their history behind one object, so the
//! page's worker, the CLI and the tests drive exactly the same code.

pub mod maze;
pub mod snake_leaderboard;
