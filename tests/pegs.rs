//! Pegs: a movable peg holds still under a push below its breakaway force μ·m·g and slides under
//! a larger one; fixed pegs never move; scattered pegs keep gaps of at least 1.5 body widths.

use snakelab::physics::obstacles::{Peg, PegPhysics, Pegs, ScatterConfig};
use snakelab::physics::{Vec2, World, WorldConfig};
use snakelab::rng::Rng;

fn pushed(peg: Peg, force: f32, seconds: f64) -> f32 {
    let mut world = World::new(&WorldConfig::default()).unwrap();
    let physics = PegPhysics::default();
    let pegs = Pegs::build(&mut world, &[peg], &physics).unwrap();
    while world.time() < seconds {
        world.clear_forces();
        if let Some(body) = world.rapier.bodies.get_mut(pegs.body(0)) {
            body.add_force(Vec2::new(force, 0.0), true);
        }
        world.step();
    }
    let now = pegs.current(&world)[0];
    (Vec2::new(now.x, now.y) - Vec2::new(peg.x, peg.y)).length()
}

#[test]
fn movable_peg_breaks_away_only_above_its_friction() {
    let breakaway = PegPhysics::default().breakaway_force();
    let peg = Peg { x: 0.3, y: -0.2, radius: 0.025, movable: true };
    let held = pushed(peg, 0.8 * breakaway, 1.0);
    let slid = pushed(peg, 1.5 * breakaway, 1.0);
    println!("breakaway {breakaway:.3} N: 0.8x moved {held:.2e} m, 1.5x moved {slid:.3} m");
    assert!(held < 1e-4, "held peg crept {held} m");
    assert!(slid > 0.5, "pushed peg slid only {slid} m");
    let fixed = pushed(Peg { movable: false, ..peg }, 10.0 * breakaway, 1.0);
    assert_eq!(fixed, 0.0);
}

#[test]
fn scattered_pegs_keep_their_gaps_and_avoid_keep_out_zones() {
    let config = ScatterConfig::default();
    let keep_out = [(Vec2::new(0.6, 0.0), 0.1)];
    let pegs = config.scatter(Vec2::ZERO, &keep_out, &mut Rng::seed(4)).unwrap();
    assert!(pegs.len() >= 20, "only {} pegs placed", pegs.len());
    assert!(pegs.iter().any(|p| p.movable) && pegs.iter().any(|p| !p.movable));
    for (i, a) in pegs.iter().enumerate() {
        let r = Vec2::new(a.x, a.y).length();
        assert!(r >= config.inner && r <= config.outer);
        assert!(
            (Vec2::new(a.x, a.y) - keep_out[0].0).length() >= keep_out[0].1 + a.radius + config.gap
        );
        for b in &pegs[i + 1..] {
            let gap = (Vec2::new(a.x, a.y) - Vec2::new(b.x, b.y)).length() - a.radius - b.radius;
            assert!(gap >= 1.5 * 0.06 - 1e-6, "gap {gap} m below 1.5 body widths");
        }
    }
    assert_eq!(
        pegs,
        config.scatter(Vec2::ZERO, &keep_out, &mut Rng::seed(4)).unwrap(),
        "same seed, same pegs"
    );
}
