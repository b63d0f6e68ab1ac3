//! Every environment's render array is exactly what its layout (`env::registry::render`) describes,
//! and the maze's scene holds its cells: the JS `renderLayout()` and the Python pictures read
//! nothing else.

use serde_json::Value as Json;
use snakelab::env::registry::{self as envs, ENV_NAMES, render};

/// Numbers in one `record` of `name`'s layout.
fn length(layout: &Json, record: &str) -> usize {
    layout[record]["length"].as_u64().unwrap_or_else(|| panic!("no record {record}")) as usize
}

/// Field `field` of the record that starts at `start`.
fn field(data: &[f32], layout: &Json, record: &str, field: &str, start: usize) -> usize {
    data[start + layout[record]["fields"][field].as_u64().expect("a field") as usize] as usize
}

#[test]
fn every_render_array_is_laid_out_as_its_records_say() {
    for name in ENV_NAMES {
        let mut env = envs::make(name, Json::Null, 0).expect("make");
        env.reset(Some(2));
        let data = env.render();
        let layout = render::render_layout_json(name);
        let expected = match name {
            "light-snake" => {
                let header = length(&layout, "header");
                let links = field(&data, &layout, "header", "links", 0);
                let pegs = field(&data, &layout, "header", "pegs", 0);
                assert!(links > 1, "{name}: {links} links");
                header + links * length(&layout, "link") + pegs * length(&layout, "peg")
            }
            "snake" => {
                let cells = field(&data, &layout, "board", "rows", 0)
                    * field(&data, &layout, "board", "cols", 0);
                length(&layout, "board") + cells
            }
            "crawler" | "serpent" => {
                // One record per body, at least two bodies.
                let (record, _) = render::render_records(name)[0];
                let per_body = length(&layout, record);
                assert!(data.len() >= 2 * per_body, "{name}: fewer than two bodies");
                data.len().div_ceil(per_body) * per_body
            }
            _ => {
                let (record, _) = render::render_records(name)[0];
                length(&layout, record)
            }
        };
        assert_eq!(data.len(), expected, "{name}: render array of {} numbers", data.len());
    }
}

#[test]
fn the_maze_scene_holds_its_walls_and_goal_and_the_others_have_none() {
    let env = envs::make("maze", Json::Null, 0).expect("make");
    let scene = env.scene();
    let (rows, cols) = (scene[0] as usize, scene[1] as usize);
    assert_eq!(scene.len(), 2 + rows * cols);
    let cells = &scene[2..];
    assert_eq!(cells.iter().filter(|&&c| c == 2.0).count(), 1, "one goal");
    assert!(cells.iter().filter(|&&c| c == 1.0).count() > rows, "walls");
    for name in ENV_NAMES.iter().filter(|n| **n != "maze") {
        assert!(envs::make(name, Json::Null, 0).expect("make").scene().is_empty(), "{name}");
    }
}
