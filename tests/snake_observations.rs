//! The observations say what they document: the 11-bit state (danger straight/left/right,
//! heading one-hot, food left/right/up/down) on hand-made boards, its float copy, and the grid
//! planes (head, body ordered from the neck, food, heading), and each move's outlook one move
//! ahead (fatal, trapped, room) on boards whose answers are counted by hand.

use snakelab::env::Env;
use snakelab::env::snake::{
    Game, GameSpec, GridPlanes, MoveOutlook, Observe, STATE_COUNT, SafeMoves, SnakeConfig,
    SnakeEnv, StateBits, StateFeatures, outlooks, state_bits,
};
use snakelab::grid::Heading;

fn game(
    rows: usize,
    cols: usize,
    body: &[(usize, usize)],
    heading: Heading,
    food: (usize, usize),
    obstacles: &[(usize, usize)],
) -> Game {
    let spec = GameSpec {
        rows,
        cols,
        body: body.to_vec(),
        heading,
        food: Some(food),
        obstacles: obstacles.to_vec(),
    };
    Game::from_spec(&spec, 0).expect("valid board")
}

/// Builds the state from named parts, bit by bit as documented.
fn bits(danger: [bool; 3], heading: Heading, food: [bool; 4]) -> usize {
    let mut s = 0;
    for (i, d) in danger.into_iter().enumerate() {
        s |= (d as usize) << i;
    }
    s |= 1 << (3 + heading.index());
    for (i, f) in food.into_iter().enumerate() {
        s |= (f as usize) << (7 + i);
    }
    s
}

const NONE: [bool; 3] = [false; 3];

#[test]
fn open_board_has_no_danger_and_points_at_the_food() {
    // Head (3,3) facing right; food up-left of it at (1,0).
    let g = game(7, 7, &[(3, 3), (3, 2)], Heading::Right, (1, 0), &[]);
    // food: left yes, right no, up yes, down no.
    assert_eq!(state_bits(&g), bits(NONE, Heading::Right, [true, false, true, false]));
    // Food straight below: only the "down" food bit.
    let g = game(7, 7, &[(3, 3), (3, 2)], Heading::Right, (6, 3), &[]);
    assert_eq!(state_bits(&g), bits(NONE, Heading::Right, [false, false, false, true]));
}

#[test]
fn walls_are_danger_relative_to_the_heading() {
    // Top-left corner facing up: straight (up) and left (left) are walls, right is free.
    let g = game(5, 5, &[(0, 0), (1, 0)], Heading::Up, (4, 4), &[]);
    assert_eq!(state_bits(&g), bits([true, true, false], Heading::Up, [false, true, false, true]));
    // Same corner facing left: straight (left) and right (up) are walls; left of Left is Down,
    // (1,0), free.
    let g = game(5, 5, &[(0, 0), (0, 1)], Heading::Left, (4, 4), &[]);
    assert_eq!(
        state_bits(&g),
        bits([true, false, true], Heading::Left, [false, true, false, true])
    );
    // Bottom edge facing down.
    let g = game(5, 5, &[(4, 2), (3, 2)], Heading::Down, (0, 2), &[]);
    assert_eq!(
        state_bits(&g),
        bits([true, false, false], Heading::Down, [false, false, true, false])
    );
}

#[test]
fn body_and_obstacles_are_danger_too() {
    // Head (2,2) facing right; body curls below it: (3,2) is body, so right of Right (down) is
    // danger; an obstacle straight ahead at (2,3).
    let g =
        game(6, 6, &[(2, 2), (2, 1), (3, 1), (3, 2), (3, 3)], Heading::Right, (0, 5), &[(2, 3)]);
    assert_eq!(
        state_bits(&g),
        bits([true, false, true], Heading::Right, [false, true, true, false])
    );
    // The tail counts: it has not moved yet when the head would arrive.
    let g = game(4, 4, &[(1, 1), (2, 1), (2, 2), (1, 2)], Heading::Up, (3, 3), &[]);
    assert_eq!(state_bits(&g) & 0b111, 0b100, "right of up is (1,2), the tail");
}

#[test]
fn features_are_the_bits_as_floats_and_states_fit_the_space() {
    let mut env: SnakeEnv<StateFeatures> = SnakeEnv::new(SnakeConfig::square(6), 2).unwrap();
    let obs = env.reset(Some(2));
    let s = state_bits(env.game());
    assert_eq!(obs.len(), 11);
    for (i, v) in obs.iter().enumerate() {
        assert_eq!(*v, ((s >> i) & 1) as f32);
    }
    assert!(env.observation_space().contains_vec(&obs));
    let mut env: SnakeEnv<StateBits> = SnakeEnv::new(SnakeConfig::square(6), 2).unwrap();
    let mut s = env.reset(Some(3));
    for i in 0..500 {
        assert!(s < STATE_COUNT);
        assert_eq!((s >> 3) & 0b1111, 1 << env.game().heading().index(), "exactly one heading bit");
        let step = env.step(&(i % 3)).unwrap();
        s = if step.terminated || step.truncated { env.reset(None) } else { step.obs };
    }
}

#[test]
fn grid_planes_show_head_ordered_body_food_and_heading() {
    let g = game(3, 4, &[(1, 2), (1, 1), (1, 0), (0, 0)], Heading::Right, (2, 3), &[]);
    let obs = GridPlanes::observe(&g);
    let plane = 12;
    assert_eq!(obs.len(), 3 * plane + 4);
    let at = |p: usize, r: usize, c: usize| obs[p * plane + r * 4 + c];
    assert_eq!(at(0, 1, 2), 1.0);
    assert_eq!(obs[..plane].iter().sum::<f32>(), 1.0, "one head");
    // Body plane: 1 − i/len for i = 1, 2, 3 from the head (len 4).
    assert_eq!(at(1, 1, 1), 0.75);
    assert_eq!(at(1, 1, 0), 0.5);
    assert_eq!(at(1, 0, 0), 0.25);
    assert_eq!(at(1, 1, 2), 0.0, "the head is not in the body plane");
    assert_eq!(at(2, 2, 3), 1.0);
    assert_eq!(obs[plane * 2..plane * 3].iter().sum::<f32>(), 1.0);
    assert_eq!(&obs[3 * plane..], &[0.0, 1.0, 0.0, 0.0], "heading right");
    assert!(GridPlanes::space(3, 4).contains_vec(&obs));
}

/// A 5×5 board with a two-cell pocket right of the head (obstacles above and below it): head
/// (2,2) facing right, body (2,1), tail (2,0).
fn pocket_board(food: (usize, usize)) -> Game {
    let obstacles = [(1, 3), (1, 4), (3, 3), (3, 4)];
    game(5, 5, &[(2, 2), (2, 1), (2, 0)], Heading::Right, food, &obstacles)
}

#[test]
fn a_move_into_a_pocket_is_trapped_and_its_room_is_the_pocket() {
    let g = pocket_board((0, 0));
    let [straight, left, right] = outlooks(&g);
    // Straight enters the pocket: its one other cell is the room, the tail is out of reach.
    assert_eq!(straight, MoveOutlook { fatal: false, trapped: true, room: 1 });
    // Left (up) and right (down) keep the tail in reach: 25 cells less 4 obstacles, the 2 body
    // cells kept, the head and the 2 pocket cells no path reaches.
    assert_eq!(left, MoveOutlook { fatal: false, trapped: false, room: 16 });
    assert_eq!(right, left);
}

#[test]
fn eating_keeps_the_tail_where_it_is() {
    // The food at the pocket's mouth: the snake grows, so the tail stays on (2,0) and the three
    // old cells stay body; the pocket is still a trap.
    let g = pocket_board((2, 3));
    assert_eq!(outlooks(&g)[0], MoveOutlook { fatal: false, trapped: true, room: 1 });
    // Food above the head: going up eats, so the body keeps (2,0) and row 2 is a wall from side
    // to side; the head has only the top's 7 free cells, and (1,0) next to the tail keeps it
    // in reach. Without the food there, the freed (2,0) joins top and bottom (the 16 above).
    let g = pocket_board((1, 2));
    assert_eq!(outlooks(&g)[1], MoveOutlook { fatal: false, trapped: false, room: 7 });
}

#[test]
fn walls_and_body_are_fatal_and_fatal_moves_are_trapped_with_no_room() {
    // Top-left corner facing up: straight and left leave the board, right is open.
    let g = game(5, 5, &[(0, 0), (1, 0)], Heading::Up, (4, 4), &[]);
    let fatal = MoveOutlook { fatal: true, trapped: true, room: 0 };
    let [straight, left, right] = outlooks(&g);
    assert_eq!((straight, left), (fatal, fatal));
    // The tail's cell frees as the snake moves: 25 cells less the neck and the head.
    assert_eq!(right, MoveOutlook { fatal: false, trapped: false, room: 25 - 2 });
    // Straight into the body (a U-turned snake): fatal.
    let g = game(5, 5, &[(2, 2), (2, 3), (1, 3), (1, 2), (1, 1)], Heading::Left, (4, 4), &[]);
    assert!(outlooks(&g)[RIGHT_TURN_FROM_LEFT].fatal, "turning right from left is up, into (1,2)");
}

/// Turning right while heading left points the head up.
const RIGHT_TURN_FROM_LEFT: usize = 2;

#[test]
fn safe_moves_are_the_outlooks_then_heading_and_food_bits() {
    let g = pocket_board((0, 0));
    let obs = SafeMoves::observe(&g);
    assert_eq!(obs.len(), 17);
    assert_eq!(
        SafeMoves::space(5, 5),
        snakelab::Space::Box { low: vec![0.0; 17], high: vec![1.0; 17] }
    );
    let o = outlooks(&g);
    let expected_outlooks: Vec<f32> = o
        .iter()
        .flat_map(|m| [m.fatal as u8 as f32, m.trapped as u8 as f32, m.room as f32 / 25.0])
        .collect();
    assert_eq!(&obs[..9], &expected_outlooks[..]);
    // The heading and food part is the 11-bit state's bits 3–10 as floats.
    assert_eq!(&obs[9..], &StateFeatures::observe(&g)[3..]);
}
