//! The passive body of seed 000: the two wires hold the SUM of the joint angles at r·ψ/b while
//! pushes reshape the body (a pushed link bends its joints and the others compensate), and with
//! the tail at 0 and nothing touching, the rubbers pull the body straight again.

use snakelab::env::light_snake::LightSnakeConfig;
use snakelab::physics::chain::{Chain, Placement};
use snakelab::physics::ground::{GroundConfig, LinkGround};
use snakelab::physics::wires::TailPulley;
use snakelab::physics::{Vec2, World};

/// The light snake's body, wheels stopped so pushes alone shape it.
struct Body {
    world: World,
    chain: Chain,
    ground: GroundConfig,
    pulley: TailPulley,
}

impl Body {
    fn new(tail_deg: f32) -> Body {
        let config = LightSnakeConfig::default();
        let mut world = World::new(&config.world).unwrap();
        let chain =
            Chain::build(&mut world, &config.body, Placement { x: 0.0, y: 0.0, heading: 0.3 })
                .unwrap();
        let ground = GroundConfig {
            links: config
                .ground
                .links
                .iter()
                .map(|l| LinkGround { wheel_speed: 0.0, ..l.clone() })
                .collect(),
            ..config.ground
        };
        let mut pulley = TailPulley::new(config.wires).unwrap();
        pulley.check_stable(world.dt(), &chain).unwrap();
        pulley.reset(tail_deg.to_radians());
        Body { world, chain, ground, pulley }
    }

    /// Steps for `seconds`, pushing link `push.0` with force `push.1` (N) when given; with
    /// `wires` false the wires are left slack.
    fn run(&mut self, seconds: f64, push: Option<(usize, Vec2)>, wires: bool) {
        let until = self.world.time() + seconds;
        while self.world.time() < until {
            self.world.clear_forces();
            self.ground.apply(&mut self.world, &self.chain);
            if wires {
                self.pulley.apply(&mut self.world, &self.chain);
            }
            if let Some((link, force)) = push {
                self.chain.push_link(&mut self.world, link, force);
            }
            self.world.step();
        }
    }

    fn joints_deg(&self) -> Vec<f32> {
        self.chain.joint_angles(&self.world).iter().map(|a| a.to_degrees()).collect()
    }

    fn sum_error_deg(&self) -> f32 {
        (self.chain.bend(&self.world).0 - self.pulley.sum_setting()).to_degrees()
    }

    /// A sideways push (to the body's left) on link `link`.
    fn sideways(&self, link: usize, newtons: f32) -> (usize, Vec2) {
        let a = self.chain.link(&self.world, link).angle;
        (link, Vec2::new(-libm::sinf(a), libm::cosf(a)) * newtons)
    }
}

/// Stated tolerance: the wires hold the joint-angle sum within 1° of r·ψ/b under a 0.3 N push.
const SUM_TOLERANCE_DEG: f32 = 1.0;

#[test]
fn pushed_link_bends_its_joints_and_the_others_compensate_so_the_sum_holds() {
    for tail in [0.0, 25.0] {
        let mut body = Body::new(tail);
        body.run(3.0, None, true);
        let before = body.joints_deg();
        let push = body.sideways(2, 0.3);
        body.run(3.0, Some(push), true);
        let after = body.joints_deg();
        let change: Vec<f32> = after.iter().zip(&before).map(|(a, b)| a - b).collect();
        println!(
            "tail {tail}°: joint change under the push {change:?} deg, sum error {:.3}° (tensions {:?})",
            body.sum_error_deg(),
            body.pulley.tensions()
        );
        let biggest = change.iter().fold(0.0f32, |m, c| m.max(c.abs()));
        assert!(biggest > 5.0, "the push bent no joint noticeably: {change:?}");
        assert!(
            change.iter().any(|c| *c > 1.0) && change.iter().any(|c| *c < -1.0),
            "no joint compensated: {change:?}"
        );
        assert!(
            body.sum_error_deg().abs() < SUM_TOLERANCE_DEG,
            "sum drifted {:.3}° from the wires' setting",
            body.sum_error_deg()
        );
    }
}

#[test]
fn without_the_wires_the_same_push_changes_the_sum() {
    let mut body = Body::new(0.0);
    let push = body.sideways(2, 0.3);
    body.run(3.0, Some(push), false);
    println!("no wires: joints {:?}, sum {:.2}°", body.joints_deg(), body.sum_error_deg());
    assert!(
        body.sum_error_deg().abs() > 3.0 * SUM_TOLERANCE_DEG,
        "the sum held without wires: {:.3}°",
        body.sum_error_deg()
    );
}

#[test]
fn tail_at_zero_and_nothing_touching_the_rubbers_straighten_the_body() {
    let mut body = Body::new(0.0);
    // Bend it into an S first (the sum stays 0), and separately with the tail at 25°.
    let push = body.sideways(1, 0.2);
    body.run(2.0, Some(push), true);
    let bent = body.joints_deg();
    assert!(bent.iter().any(|a| a.abs() > 5.0), "the push did not bend the body: {bent:?}");
    body.run(8.0, None, true);
    let rest = body.joints_deg();
    println!("S-bent {bent:?} -> after 8 s {rest:?}");
    assert!(rest.iter().all(|a| a.abs() < 0.5), "not straight after 8 s: {rest:?}");

    let mut turned = Body::new(25.0);
    turned.run(3.0, None, true);
    let curved = turned.joints_deg();
    turned.pulley.set_target(0.0);
    turned.run(8.0, None, true);
    let rest = turned.joints_deg();
    println!("curved {curved:?} -> tail back to 0, after 8 s {rest:?}");
    assert!(curved.iter().sum::<f32>() > 50.0);
    assert!(rest.iter().all(|a| a.abs() < 0.5), "not straight after 8 s: {rest:?}");
}

#[test]
fn wire_tensions_never_push_and_tilt_toward_the_turn() {
    let mut body = Body::new(0.0);
    body.pulley.set_target(25f32.to_radians());
    body.run(0.1, None, true);
    let [left, right] = body.pulley.tensions();
    assert!(left >= 0.0 && right >= 0.0);
    // Turning the tail left pulls the left wire first.
    assert!(left > right, "tensions {left} {right}");
}
