//! Fuzzing the parsers that read untrusted text — the design file, the share link and robot
//! programs — with mutated valid inputs and random bytes: no panic, no hang, bounded allocation.
//! The default run does 20,000 cases per parser; `LINKLAB_FUZZ_CASES=1000000 cargo test
//! --release -p linklab-kin --test fuzz` is the long run (figures in the issue note).

mod common;

use linklab_kin::codec::{parse_robot, robot_to_json};
use linklab_kin::rng::SplitMix64;
use linklab_kin::robot::{Robot, SceneObject, Shape};
use linklab_kin::trajectory::plan::plan;
use linklab_kin::{presets, share, Model};

/// A pick-and-place program on the Puma 560 using every statement.
const PROGRAM: &str = "# pick\nSpeed 50%\nMoveJ 0 45deg -180deg 0 45deg 0\nMoveL 0.45 -0.15 0.1\nMoveL 450mm -150mm 50mm 0 180deg 0\nGrip\nWait 500ms\nMoveJ P2\nMoveL P1\nRelease\nHome\n";

/// Every preset; the Puma 560 with a trajectory (joint values, poses, a matrix); and with it
/// objects, a payload and a program.
fn seed_designs() -> Vec<Robot> {
    let mut robots: Vec<Robot> = presets::PRESETS.iter().map(|p| p.robot()).collect();
    robots.push(common::puma_with_trajectory());
    let mut scene = common::puma_with_trajectory();
    scene.objects = vec![
        SceneObject {
            name: "box".into(),
            shape: Shape::Box {
                size: [0.05, 0.06, 0.07],
            },
            xyz: [0.45, -0.15, 0.025],
            rpy: [0.0, 0.0, 0.3],
            color: Some("#aa5500".into()),
            mass: 1.0,
        },
        SceneObject {
            name: "can".into(),
            shape: Shape::Cylinder {
                radius: 0.03,
                height: 0.1,
            },
            xyz: [0.4, 0.2, 0.05],
            rpy: [0.0; 3],
            color: None,
            mass: 0.3,
        },
    ];
    scene.payload = Some(linklab_kin::robot::Payload::point(0.5, [0.0, 0.0, 0.05]));
    scene.program = Some(PROGRAM.into());
    robots.push(scene);
    robots
}

fn cases() -> usize {
    std::env::var("LINKLAB_FUZZ_CASES")
        .ok()
        .and_then(|v| v.parse().ok())
        .unwrap_or(20_000)
}

/// One random edit of `bytes`: flip, insert, delete, duplicate a span, or splice a token.
fn mutate(rng: &mut SplitMix64, bytes: &mut Vec<u8>) {
    const TOKENS: &[&[u8]] = &[
        b"NaN",
        b"1e309",
        b"-",
        b"null",
        b"[]",
        b"{}",
        b"\"",
        b",",
        b"1e-400",
        b"99999999999999999999",
        b"[[[[",
        b"\\u0000",
        b"\"links\":[]",
    ];
    let len = bytes.len().max(1);
    let at = (rng.next_u64() as usize) % len;
    match rng.next_u64() % 6 {
        0 if !bytes.is_empty() => bytes[at] ^= 1 << (rng.next_u64() % 8),
        1 => bytes.insert(at.min(bytes.len()), rng.next_u64() as u8),
        2 if !bytes.is_empty() => {
            bytes.remove(at);
        }
        3 if bytes.len() > 8 => {
            let end = (at + (rng.next_u64() as usize % 64)).min(bytes.len());
            let span = bytes[at..end].to_vec();
            bytes.splice(at..at, span);
        }
        4 => {
            let t = TOKENS[(rng.next_u64() as usize) % TOKENS.len()];
            let at = at.min(bytes.len());
            bytes.splice(at..at, t.iter().copied());
        }
        _ => bytes.truncate(at),
    }
}

#[test]
fn design_file_parser_never_panics() {
    let seeds: Vec<Vec<u8>> = seed_designs()
        .iter()
        .map(|r| robot_to_json(r).into_bytes())
        .collect();
    let mut rng = SplitMix64::new(1);
    let mut accepted = 0usize;
    for k in 0..cases() {
        let mut bytes = seeds[k % seeds.len()].clone();
        for _ in 0..1 + rng.next_u64() % 4 {
            mutate(&mut rng, &mut bytes);
        }
        let text = String::from_utf8_lossy(&bytes);
        if let Ok(robot) = parse_robot(&text) {
            // Whatever parses must also build a model and survive FK.
            let model = Model::new(robot).expect("a parsed design validates");
            let q = model.robot().q_home();
            assert!(linklab_kin::fk::end_effector(&model, &q)
                .translation
                .vector
                .iter()
                .all(|v| v.is_finite()));
            // And a parsed trajectory plans (a short one now and then: IK is the slow part).
            if let Some(spec) = model.robot().trajectory.as_ref() {
                let span = spec.waypoints.last().map_or(0.0, |w| w.t)
                    - spec.waypoints.first().map_or(0.0, |w| w.t);
                if accepted.is_multiple_of(16)
                    && span * spec.rate_hz <= 500.0
                    && spec.waypoints.len() <= 8
                {
                    let p = plan(&model, spec, &q);
                    assert!(p
                        .samples
                        .q
                        .iter()
                        .flatten()
                        .chain(p.tau.iter().flatten())
                        .all(|v| v.is_finite()));
                }
            }
            accepted += 1;
        }
    }
    assert!(
        accepted > 0,
        "the mutator never produced a valid file: it is too destructive to be useful"
    );
}

#[test]
fn share_decoder_never_panics() {
    let seeds: Vec<String> = seed_designs()
        .iter()
        .map(|r| share::encode(r, None))
        .collect();
    let mut rng = SplitMix64::new(2);
    for k in 0..cases() {
        let mut bytes = seeds[k % seeds.len()].clone().into_bytes();
        if k % 5 == 0 {
            bytes = (0..rng.next_u64() % 200)
                .map(|_| rng.next_u64() as u8)
                .collect();
        } else {
            mutate(&mut rng, &mut bytes);
        }
        let _ = share::decode(&String::from_utf8_lossy(&bytes));
    }
}

#[test]
fn program_parser_never_panics() {
    let model = Model::new(common::puma_with_trajectory()).unwrap();
    let q = model.robot().q_home();
    let mut rng = SplitMix64::new(3);
    let mut compiled = 0usize;
    for k in 0..cases() / 4 {
        let mut bytes = PROGRAM.as_bytes().to_vec();
        if k % 7 == 0 {
            bytes = (0..rng.next_u64() % 200)
                .map(|_| rng.next_u64() as u8)
                .collect();
        }
        for _ in 0..1 + rng.next_u64() % 4 {
            mutate(&mut rng, &mut bytes);
        }
        let text = String::from_utf8_lossy(&bytes);
        if let Ok(program) = linklab_kin::program::parse(&text, &model) {
            // Timing runs IK for the line targets: a few of them now and then.
            if compiled.is_multiple_of(64) {
                let _ = linklab_kin::program::compile(&model, &program, &q);
            }
            compiled += 1;
        }
    }
    assert!(compiled > 0, "the mutator never produced a valid program");
}
