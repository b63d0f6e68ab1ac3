//! Search: the exact answers learned policies are measured against.

pub mod maze;
pub mod snake;
