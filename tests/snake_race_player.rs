//! A person in the Snake game's race (`src/lab/snake_game/player.rs`): their board `you` joins
//! first on the round's seed, the race waits for their moves (each one tick of every live
//! board), their game is the env's own (a `MapEnv` replay of the same moves on the same seed
//! ends the same), and the finished round's results and standings carry them beside the
//! agents; bad moves are typed errors; a snapshot leaves them out; the page's commands and frame
//! say the same.

use serde_json::{Value, json};
use snakelab::Error;
use snakelab::env::Env;
use snakelab::env::snake::{LAYOUT_HEADER, MapEnv};
use snakelab::lab::page::{Arg, Args, FrameValue, PageTask};
use snakelab::lab::snake_game::player::PLAYER;
use snakelab::lab::snake_game::{SnakeGameLab, SnakeGameLabConfig};

const STRAIGHT: usize = 0;

fn new_lab() -> SnakeGameLab {
    let config = json!({"seed": 5, "map": {"board": {"rows": 8, "cols": 8}}, "eval_every": 0,
        "racers": ["tabular-q", "a-star", "hamiltonian"]});
    SnakeGameLab::new(serde_json::from_value::<SnakeGameLabConfig>(config).unwrap()).unwrap()
}

/// Each board's layout (header then cells), in racer order.
fn boards(lab: &SnakeGameLab) -> Vec<Vec<u16>> {
    let layout = lab.boards_layout();
    let mut out = Vec::new();
    let mut rest = &layout[..];
    while !rest.is_empty() {
        let (board, tail) = rest.split_at(LAYOUT_HEADER + rest[0] as usize * rest[1] as usize);
        out.push(board.to_vec());
        rest = tail;
    }
    out
}

#[test]
fn a_person_races_on_the_rounds_seed_and_the_race_waits_for_their_moves() {
    let mut lab = new_lab();
    lab.race_step(7).unwrap();
    let seed = lab.race_seed();
    assert!(!lab.race_waits(), "no one plays yet");
    lab.race_join().unwrap();
    assert_eq!(lab.racer_names(), [PLAYER, "tabular-q", "a-star", "hamiltonian"]);
    // The round started over, everyone together: your board is the agents' boards' start.
    let start = boards(&lab);
    assert_eq!(start[0], start[1], "your board starts as the tabular agent's, on the same seed");
    assert_eq!(lab.race_seed(), seed);
    // The race's clock makes no tick while it waits for you.
    assert!(lab.race_waits());
    assert_eq!(lab.race_step(50).unwrap().ticks, 0);
    assert_eq!(boards(&lab), start, "nothing moved while the race waited");
    // Joining again changes nothing.
    lab.race_join().unwrap();
    assert_eq!(lab.racer_names().len(), 4);

    // Straight on into a wall, one tick per move; a replay of the same moves in the env on the
    // round's seed is the same game.
    let mut replay = MapEnv::new(&lab.config().map, seed).unwrap();
    replay.reset(Some(seed));
    let (mut moves, mut ended) = (0, false);
    while lab.race_waits() {
        let done = lab.race_move(STRAIGHT).unwrap();
        assert_eq!((done.ticks, done.rounds_finished), (1, 0), "a move is one tick of the race");
        let step = replay.step(&STRAIGHT).unwrap();
        moves += 1;
        ended = step.terminated || step.truncated;
        assert_eq!(boards(&lab)[0], replay_layout(&replay, ended, step.truncated));
    }
    assert!(ended, "straight on ends the game");
    assert!(moves <= 8, "a wall is at most 8 cells away ({moves} moves)");
    // Your game has ended: moves are refused, and the race runs on at its own clock.
    assert!(matches!(lab.race_move(STRAIGHT), Err(Error::EpisodeOver)));
    assert!(matches!(lab.race_move_to(0), Err(Error::EpisodeOver)));
    let mut rounds = 0;
    while rounds == 0 {
        rounds = lab.race_step(10_000).unwrap().rounds_finished;
    }
    let round = lab.last_round().expect("the round is scored").clone();
    assert_eq!(round.seed, seed);
    let you = round.results.iter().find(|r| r.name == PLAYER).expect("you in the round's results");
    assert_eq!((you.length, you.steps), (replay.length(), replay.steps()));
    assert_eq!(round.results.len(), 4, "you beside the three agents");
    let best = round.results.iter().map(|r| r.length).max().unwrap();
    assert_eq!(round.results[0].length, best, "best first");
    let standing = lab.race_standings().into_iter().find(|s| s.name == PLAYER).unwrap();
    assert_eq!((standing.games, standing.length.mean), (1, you.length as f64));
    // The next round waits for you again, on the next seed.
    assert_eq!(lab.race_seed(), seed + 1);
    assert!(lab.race_waits());
}

/// The person's board as the race writes it, from the replay.
fn replay_layout(replay: &MapEnv, ended: bool, truncated: bool) -> Vec<u16> {
    let mut out = Vec::new();
    replay.write_layout(if ended { replay.end(truncated) } else { None }, &mut out);
    out
}

#[test]
fn keys_turn_by_the_snakes_heading_and_bad_moves_are_typed_errors() {
    let mut lab = new_lab();
    let no_one = lab.race_move(STRAIGHT).unwrap_err();
    assert!(matches!(&no_one, Error::InvalidConfig { field, .. } if field == "race"), "{no_one}");
    lab.race_join().unwrap();
    assert!(matches!(lab.race_move(3), Err(Error::InvalidAction(_))));
    let heading = lab.race_move_to(4).unwrap_err();
    assert!(matches!(&heading, Error::InvalidConfig { field, .. } if field == "heading"));
    // The snake's heading (the header's field 3, `heading`) decides: the way back is no move;
    // the key of its heading is straight on, as the hand game's keys are.
    let facing = boards(&lab)[0][3] as usize;
    assert_eq!(lab.race_move_to((facing + 2) % 4).unwrap().ticks, 0, "the way back is no move");
    let mut straight = new_lab();
    straight.race_join().unwrap();
    straight.race_move(STRAIGHT).unwrap();
    assert_eq!(lab.race_move_to(facing).unwrap().ticks, 1);
    assert_eq!(boards(&lab), boards(&straight), "the key of the heading is straight on");
    let right = lab.race_move_to((facing + 1) % 4);
    assert_eq!(right.unwrap().ticks, 1);
    assert_eq!(boards(&lab)[0][3] as usize, (facing + 1) % 4, "the key to the right turns right");
}

#[test]
fn leaving_scores_a_round_only_you_held_up_and_a_snapshot_leaves_you_out() {
    let mut lab = new_lab();
    lab.race_join().unwrap();
    let saved = lab.snapshot().unwrap();
    let restored = SnakeGameLab::restore(&saved).unwrap();
    assert_eq!(restored.racer_names(), ["tabular-q", "a-star", "hamiltonian"]);
    // The agents play on only once you move; you leave: the race runs without you.
    assert!(lab.race_leave());
    assert!(!lab.race_leave(), "already out");
    assert_eq!(lab.racer_names(), ["tabular-q", "a-star", "hamiltonian"]);
    assert!(lab.race_step(3).unwrap().ticks == 3);
}

fn command(page: &mut dyn snakelab::lab::page::PageLab, name: &str, args: Args) -> Value {
    serde_json::from_str(&page.command(name, &args).unwrap()).unwrap()
}

fn json_field(frame: &snakelab::lab::page::Frame, name: &str) -> Value {
    match frame.get(name) {
        Some(FrameValue::Json(text)) => serde_json::from_str(text).unwrap(),
        other => panic!("{name} is not JSON: {other:?}"),
    }
}

#[test]
fn the_page_joins_moves_and_shows_you_in_the_rounds_results() {
    let config = json!({"seed": 5, "map": {"board": {"rows": 8, "cols": 8}}, "racers": ["a-star"]});
    let mut page = PageTask::SnakeGame.build(config).unwrap();
    assert_eq!(json_field(&page.frame(), "lastRound"), Value::Null);
    command(page.as_mut(), "raceJoin", Args::default());
    let info: Value = serde_json::from_str(&page.info().unwrap()).unwrap();
    assert_eq!(info["racers"], json!([PLAYER, "a-star"]));
    assert_eq!(json_field(&page.frame(), "raceWaits"), json!(true));
    let ticks = |v: &Value| v["ticks"].as_u64().unwrap();
    assert_eq!(ticks(&command(page.as_mut(), "raceStep", Args(vec![("ticks", Arg::Count(5))]))), 0);
    let mut steps = 0;
    while json_field(&page.frame(), "raceWaits") == json!(true) {
        let moved = command(page.as_mut(), "raceMove", Args(vec![("action", Arg::Count(0))]));
        assert_eq!(ticks(&moved), 1);
        steps += 1;
    }
    while json_field(&page.frame(), "lastRound") == Value::Null {
        command(page.as_mut(), "raceStep", Args(vec![("ticks", Arg::Count(1000))]));
    }
    let round = json_field(&page.frame(), "lastRound");
    assert_eq!(round["seed"], json!(5));
    let you = round["results"].as_array().unwrap().iter().find(|r| r["name"] == PLAYER).unwrap();
    assert_eq!(you["steps"], json!(steps));
    assert_eq!(you["end"], json!(2), "straight on hits the wall (end code 2)");
    let left = command(page.as_mut(), "raceLeave", Args::default());
    assert_eq!(left, json!(true));
    let bad = page.command("raceMoveTo", &Args(vec![("heading", Arg::Count(9))])).unwrap_err();
    assert!(matches!(&bad, Error::InvalidConfig { field, .. } if field == "heading"), "{bad}");
    let out = page.command("raceMove", &Args(vec![("action", Arg::Count(0))])).unwrap_err();
    assert!(matches!(&out, Error::InvalidConfig { field, .. } if field == "race"), "{out}");
}
