//! The layout of every environment's [`AnyEnv::render`](super::AnyEnv::render) array: the
//! record kinds it is made of, each a list of field names. The JS `renderLayout()`, the labs'
//! `layout()`s that share a record and the Python package's pictures all read these, so a field
//! is named and placed in one file.
//!
//! What each array holds, by environment:
//! - `maze`: one `pose`;
//! - `light-snake`: a `header`, then `header.links` `link`s and `header.pegs` `peg`s;
//! - `snake`: a `board` header, then `rows × cols` cells (the codes of
//!   [`MapEnv::write_layout`](crate::env::snake::MapEnv::write_layout));
//! - `crawler`: one `module` per module, front first;
//! - `serpent`: one `segment` per segment, head first;
//! - `cartpole` and `pendulum`: one `state`.

use crate::env::light_snake::{POSE_HEADER, POSE_LINK_STRIDE, POSE_PEG_STRIDE};
use crate::env::snake::LAYOUT_HEADER;

/// Names of the light snake's pose header numbers, in order (see
/// [`LightSnakeEnv::pose`](crate::env::light_snake::LightSnakeEnv::pose)).
pub const LIGHT_SNAKE_HEADER_FIELDS: [&str; POSE_HEADER] = [
    "links",
    "pegs",
    "time",
    "light_x",
    "light_y",
    "sensor_x",
    "state",
    "tail_angle",
    "tail_target",
    "tension_left",
    "tension_right",
    "wire_setting",
    "joint_sum",
    "light_bin",
    "tail_bin",
];

/// Names of one light-snake link's numbers, in order.
pub const LIGHT_SNAKE_LINK_FIELDS: [&str; POSE_LINK_STRIDE] =
    ["x", "y", "angle", "length", "width", "shape"];

/// Names of one light-snake peg's numbers, in order.
pub const LIGHT_SNAKE_PEG_FIELDS: [&str; POSE_PEG_STRIDE] = ["x", "y", "radius", "movable"];

/// Names of a Snake board's header numbers, in order.
pub const SNAKE_GAME_BOARD_HEADER_FIELDS: [&str; LAYOUT_HEADER] =
    ["rows", "cols", "length", "heading", "end", "steps_low", "steps_high", "hunger"];

/// A rigid body's place in the plane: centre x, y (m) and angle (rad).
pub const BODY_POSE_FIELDS: [&str; 3] = ["x", "y", "angle"];

const MAZE_POSE: [&str; 3] = ["row", "col", "heading"];
const CARTPOLE_STATE: [&str; 4] = ["x", "x_dot", "theta", "theta_dot"];
const PENDULUM_STATE: [&str; 3] = ["theta", "theta_dot", "torque"];

/// One kind of record in a render array: its name and its fields in order.
pub type RenderRecord = (&'static str, &'static [&'static str]);

/// The record kinds of the render array of the environment called `name` (one of
/// [`ENV_NAMES`](super::ENV_NAMES)); none for another name.
pub fn render_records(name: &str) -> &'static [RenderRecord] {
    match name {
        "maze" => &[("pose", &MAZE_POSE)],
        "light-snake" => &[
            ("header", &LIGHT_SNAKE_HEADER_FIELDS),
            ("link", &LIGHT_SNAKE_LINK_FIELDS),
            ("peg", &LIGHT_SNAKE_PEG_FIELDS),
        ],
        "snake" => &[("board", &SNAKE_GAME_BOARD_HEADER_FIELDS)],
        "crawler" => &[("module", &BODY_POSE_FIELDS)],
        "serpent" => &[("segment", &BODY_POSE_FIELDS)],
        "cartpole" => &[("state", &CARTPOLE_STATE)],
        "pendulum" => &[("state", &PENDULUM_STATE)],
        _ => &[],
    }
}

/// One record's layout as the facades hand it out: `{fields: {name: offset}, length}`.
pub fn record_json(names: &[&str]) -> serde_json::Value {
    let fields: serde_json::Map<String, serde_json::Value> =
        names.iter().enumerate().map(|(i, name)| (name.to_string(), i.into())).collect();
    serde_json::json!({ "fields": fields, "length": names.len() })
}

/// Every record of `name`'s render array, `{record: {fields, length}}`.
pub fn render_layout_json(name: &str) -> serde_json::Value {
    let records: serde_json::Map<String, serde_json::Value> = render_records(name)
        .iter()
        .map(|(record, fields)| (record.to_string(), record_json(fields)))
        .collect();
    serde_json::Value::Object(records)
}
