//! The leaderboard plays every entrant on the same seeds and scores them with their spread; on
//! an 8×8 board over 1000 games our Hamiltonian and greedy-BFS (flood-fill) planners reach at
//! least chuyangliu/snake's public records for those solvers (63.93 and 60.15 mean length).

use snakelab::Error;
use snakelab::env::snake::SnakeConfig;
use snakelab::env::snake::{Game, MapConfig, MapEnv};
use snakelab::lab::snake_game::leaderboard::{Leaderboard, LeaderboardConfig, Spread};
use snakelab::lab::snake_game::rollout::play;
use snakelab::planner::snake::{PlannerKind, SnakePolicy};

fn board(games: usize, kinds: &[PlannerKind]) -> Leaderboard {
    let config = LeaderboardConfig { games, ..LeaderboardConfig::default() };
    let mut board = Leaderboard::new(config).unwrap();
    for &kind in kinds {
        board.add(kind.name(), "", kind.build(&SnakeConfig::square(8), 0).unwrap());
    }
    board
}

#[test]
fn records_on_8x8_over_1000_games_are_met() {
    let mut board = board(1000, &[PlannerKind::Hamiltonian, PlannerKind::FloodFill]);
    board.play_all().unwrap();
    let rows = board.standings();
    let get = |name: &str| rows.iter().find(|r| r.name == name).unwrap();
    let (ham, greedy) = (get("hamiltonian"), get("flood-fill"));
    assert_eq!(ham.games, 1000);
    assert!(ham.length.mean >= 63.93, "hamiltonian mean length {}", ham.length.mean);
    assert!(greedy.length.mean >= 60.15, "flood-fill mean length {}", greedy.length.mean);
    assert!(ham.length.max <= 64.0 && greedy.length.max <= 64.0);
}

#[test]
fn every_entrant_plays_the_same_seeds_and_resumes_where_it_stopped() {
    let mut sliced = board(30, &[PlannerKind::Bfs, PlannerKind::AStar, PlannerKind::Random]);
    while !sliced.done() {
        sliced.play(7).unwrap();
    }
    let mut whole = board(30, &[PlannerKind::Bfs, PlannerKind::AStar, PlannerKind::Random]);
    whole.play_all().unwrap();
    for (a, b) in sliced.entrants().iter().zip(whole.entrants()) {
        assert_eq!(a.results, b.results, "{}: slices must give the same games", a.name);
        assert_eq!(a.results.len(), 30);
    }
    // Game i is seeded seed + i: the same first move-free state for every entrant.
    let mut map_env = MapEnv::new(&MapConfig::Board(SnakeConfig::square(8)), 0).unwrap();
    let mut replay = PlannerKind::Bfs.build(&SnakeConfig::square(8), 0).unwrap();
    let third = play(&mut map_env, replay.as_mut(), 2).unwrap();
    assert_eq!(third, whole.entrants()[0].results[2]);
    let md = whole.markdown();
    assert!(
        md.contains("| bfs |") && md.contains("| random |") && md.contains("8x8 board"),
        "{md}"
    );
    assert!(md.find("| bfs |").unwrap() < md.find("| random |").unwrap(), "sorted best first");
}

#[test]
fn spread_is_mean_std_min_max() {
    let s = Spread::of([2.0, 4.0, 4.0, 4.0, 5.0, 5.0, 7.0, 9.0].into_iter());
    assert_eq!((s.mean, s.std, s.min, s.max), (5.0, 2.0, 2.0, 9.0));
    let empty = Spread::of(std::iter::empty());
    assert_eq!((empty.mean, empty.min, empty.max), (0.0, 0.0, 0.0));
    let err =
        LeaderboardConfig { games: 0, ..LeaderboardConfig::default() }.validate().unwrap_err();
    assert!(matches!(&err, Error::InvalidConfig { field, .. } if field == "games"), "{err}");
}

/// A planner whose moves are written down, as a person's keys would be.
struct Recorded(Box<dyn SnakePolicy>, Vec<usize>);

impl SnakePolicy for Recorded {
    fn act(&mut self, game: &Game) -> snakelab::Result<usize> {
        let action = self.0.act(game)?;
        self.1.push(action);
        Ok(action)
    }
}

#[test]
fn a_game_played_by_hand_is_replayed_on_game_one_and_ranked_beside_the_entrants() {
    let mut board = board(5, &[PlannerKind::Bfs, PlannerKind::Random]);
    // BFS's moves on game 0 (seed 0), played through the same rollout: the hand's moves.
    let mut map_env = MapEnv::new(&MapConfig::Board(SnakeConfig::square(8)), 0).unwrap();
    let mut hand = Recorded(PlannerKind::Bfs.build(&SnakeConfig::square(8), 0).unwrap(), vec![]);
    let bfs_first = play(&mut map_env, &mut hand, 0).unwrap();
    let moves = hand.1;
    assert!(bfs_first.length > 3, "BFS eats on game 0: {bfs_first:?}");

    // One move short leaves the game running; one move more goes past its end.
    for wrong in [&moves[..moves.len() - 1], &[moves.as_slice(), &[0]].concat()[..]] {
        match board.add_played("you", wrong) {
            Err(Error::InvalidConfig { field, .. }) => assert_eq!(field, "moves"),
            other => panic!("{} moves: {other:?}", wrong.len()),
        }
    }
    assert_eq!(board.standings().len(), 2, "a refused game adds no row");

    assert_eq!(board.add_played("you", &moves).unwrap(), bfs_first);
    board.add_played("you", &moves).unwrap();
    board.play_all().unwrap();
    let rows = board.standings();
    assert_eq!(rows.len(), 3, "playing again replaces the row");
    let you = rows.iter().find(|r| r.name == "you").unwrap();
    let bfs = &board.entrants()[0].results[0];
    assert_eq!(
        (you.games, you.length.mean, you.steps.mean),
        (1, bfs.length as f64, bfs.steps as f64)
    );
    assert!(you.note.contains("seed 0"), "{}", you.note);
    assert!(board.markdown().contains("| you |"), "the table names the player");
    assert!(board.done(), "a player's one game does not hold the entrants back");
}
