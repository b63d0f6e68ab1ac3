//! The page's side of the robot link (`robotDecide`, examples/arduino/link/README.md): a real
//! robot's reading gets the state the simulated robot would be in and the lab's greedy action
//! (first best on ties) for it, in the light snake and the maze; a reading out of range is a
//! typed error naming its field, never a panic.

use serde_json::{Value, json};
use snakelab::env::light_snake::{LIGHT_BINS, TAIL_ANGLES_DEG};
use snakelab::grid::Heading;
use snakelab::lab::light_snake::LightSnakeLabConfig;
use snakelab::lab::page::{Arg, Args, LightSnakePage, MazePage, Pace, PageLab, PageTask};

fn decide(page: &mut dyn PageLab, reading: Value) -> snakelab::error::Result<(i64, i64)> {
    let answer: Value = serde_json::from_str(
        &page.command("robotDecide", &Args(vec![("reading", Arg::Object(reading))]))?,
    )
    .unwrap();
    Ok((answer["state"].as_i64().unwrap(), answer["action"].as_i64().unwrap()))
}

/// The first best action of `state`'s row of a row-major table.
fn first_best(values: &[f64], actions: usize, state: usize) -> usize {
    let row = &values[state * actions..(state + 1) * actions];
    (0..actions).fold(0, |best, a| if row[a] > row[best] { a } else { best })
}

#[test]
fn a_light_snake_reading_gets_the_simulated_robots_state_and_the_greedy_action() {
    let mut page = LightSnakePage::new(LightSnakeLabConfig::default()).unwrap();
    let mut checked = 0;
    // The simulated snake's own readings, decision by decision while it learns: the state the
    // robot's reading gets is the environment's, and the action the table's first best.
    for _ in 0..400 {
        page.advance(1, Pace::TrainFast).unwrap();
        let lab = page.lab();
        let (reading, tail) = (lab.env().reading(), TAIL_ANGLES_DEG[lab.env().tail_bin()]);
        let Some(x) = reading.x else { continue };
        let x_milli = (x * 1000.0).round() as i32;
        // A reading within the thousandth's rounding of a bin edge may bin either way.
        if LIGHT_BINS.iter().any(|b| (x - b).abs() < 6e-4) {
            continue;
        }
        let expected = lab.env().state().unwrap();
        let action = lab.table().argmax(expected);
        let got = decide(&mut page, json!({"xMilli": x_milli, "tailDeg": tail as i32})).unwrap();
        assert_eq!(got, (expected as i64, action as i64), "x {x}, tail {tail}");
        checked += 1;
    }
    assert!(checked > 100, "only {checked} readings in view");
}

#[test]
fn a_light_snake_reading_bins_as_tables_i_and_ii() {
    let mut page = PageTask::LightSnake.build(json!({})).unwrap();
    // Table I: x = 1.19 is light state 0, a thousandth above is 1 (tail 0 degrees: body state 2).
    assert_eq!(decide(page.as_mut(), json!({"xMilli": 1190, "tailDeg": 0})).unwrap().0, 2);
    assert_eq!(decide(page.as_mut(), json!({"xMilli": 1191, "tailDeg": 0})).unwrap().0, 7);
    assert_eq!(decide(page.as_mut(), json!({"xMilli": 5000, "tailDeg": 50})).unwrap().0, 34);
    // Table II: the nearest tail angle (-12 is nearer 0, -13 nearer -25).
    assert_eq!(decide(page.as_mut(), json!({"xMilli": 0, "tailDeg": -12})).unwrap().0, 2);
    assert_eq!(decide(page.as_mut(), json!({"xMilli": 0, "tailDeg": -13})).unwrap().0, 1);
    // Out of view: no state, the tail held.
    assert_eq!(decide(page.as_mut(), json!({"xMilli": -1, "tailDeg": 25})).unwrap(), (-1, -1));
}

#[test]
fn a_bad_light_snake_reading_is_a_typed_error_naming_its_field() {
    let mut page = PageTask::LightSnake.build(json!({})).unwrap();
    let field = |reading: Value, page: &mut dyn PageLab| match decide(page, reading) {
        Err(e) => e.field().map(str::to_string).unwrap_or_else(|| format!("no field: {e}")),
        Ok(v) => format!("accepted: {v:?}"),
    };
    assert_eq!(field(json!({"xMilli": 5001, "tailDeg": 0}), page.as_mut()), "reading.xMilli");
    assert_eq!(field(json!({"xMilli": -2, "tailDeg": 0}), page.as_mut()), "reading.xMilli");
    assert_eq!(field(json!({"xMilli": 10, "tailDeg": 91}), page.as_mut()), "reading.tailDeg");
    assert_eq!(field(json!({"xMilli": 1.5, "tailDeg": 0}), page.as_mut()), "reading.xMilli");
    assert_eq!(field(json!({"tailDeg": 0}), page.as_mut()), "reading.xMilli");
    assert_eq!(
        field(json!({"xMilli": 10, "tailDeg": 0, "extra": 1}), page.as_mut()),
        "reading.extra"
    );
    assert_eq!(field(json!([10, 0]), page.as_mut()), "reading");
}

#[test]
fn a_maze_reading_gets_the_grids_sensor_state_and_the_greedy_action() {
    let mut page = MazePage::new(serde_json::from_value(json!({"seed": 4})).unwrap()).unwrap();
    page.advance(3000, Pace::Train).unwrap();
    let maze = page.lab().env().maze().clone();
    let values = page.lab().table().values.clone();
    let mut states = std::collections::BTreeSet::new();
    // Every open cell and heading: three obstacle readings as the grid sees them.
    for row in 0..maze.rows() {
        for col in 0..maze.cols() {
            if maze.is_wall((row, col)) {
                continue;
            }
            for heading in Heading::ALL {
                let blocked = |h: Heading| maze.open_neighbour((row, col), h).is_none() as u8;
                let reading = json!({"left": blocked(heading.turned_left()),
                    "right": blocked(heading.turned_right()), "ahead": blocked(heading)});
                let state = maze.sensor_state((row, col), heading);
                let got = decide(&mut page, reading).unwrap();
                assert_eq!(got, (state as i64, first_best(&values, 3, state) as i64));
                states.insert(state);
            }
        }
    }
    assert!(states.len() >= 6, "the maze shows only states {states:?}");
}

#[test]
fn a_bad_maze_reading_or_a_lab_without_the_robots_states_is_a_typed_error() {
    let mut page = PageTask::Maze.build(json!({})).unwrap();
    let err = decide(page.as_mut(), json!({"left": 2, "right": 0, "ahead": 0})).unwrap_err();
    assert_eq!(err.field(), Some("reading.left"));
    assert!(decide(page.as_mut(), json!({"left": 1, "right": 0})).is_err());
    let mut position = PageTask::Maze.build(json!({"env": {"encoding": "position"}})).unwrap();
    let err = decide(position.as_mut(), json!({"left": 1, "right": 0, "ahead": 0})).unwrap_err();
    assert_eq!(err.field(), Some("env"), "{err}");
}
