//! The design file and the share encoding: round trips, every validation message with its
//! path, refusal of newer versions, and tampered links.

use linklab_kin::codec::{parse_robot, robot_to_json};
use linklab_kin::{presets, share};

#[test]
fn every_preset_round_trips_through_the_file_and_the_share_link() {
    for p in presets::PRESETS {
        let robot = p.robot();
        let json = robot_to_json(&robot);
        assert_eq!(
            parse_robot(&json).unwrap(),
            robot,
            "{}: file round trip",
            p.key
        );
        let q: Vec<f64> = robot
            .links
            .iter()
            .map(|l| 0.3 * l.qlim[0] + 0.7 * l.qlim[1])
            .collect();
        let frag = share::encode(&robot, Some(&q));
        let back = share::decode(&frag).unwrap();
        assert_eq!(back.robot, robot, "{}: share round trip", p.key);
        let back_q = back.q.unwrap();
        assert!(
            back_q
                .iter()
                .zip(&q)
                .all(|(a, b)| a.to_bits() == b.to_bits()),
            "{}: joint values bit for bit",
            p.key
        );
    }
}

#[test]
fn awkward_numbers_survive_bit_for_bit() {
    let mut robot = presets::robot("planar3").unwrap();
    robot.links[0].a = 0.1 + 0.2;
    robot.links[1].a = 1e-300;
    robot.links[2].alpha = -0.0;
    robot.links[2].a = std::f64::consts::PI / 3.0;
    let back = share::decode(&share::encode(&robot, None)).unwrap().robot;
    for (a, b) in robot.links.iter().zip(&back.links) {
        assert_eq!(a.a.to_bits(), b.a.to_bits());
        assert_eq!(a.alpha.to_bits(), b.alpha.to_bits());
    }
    assert_eq!(parse_robot(&robot_to_json(&robot)).unwrap(), robot);
}

#[test]
fn puma_share_link_is_short() {
    let robot = presets::robot("puma560").unwrap();
    let q = [0.1, -0.2, 0.3, -0.4, 0.5, -0.6];
    let frag = share::encode(&robot, Some(&q));
    // The app's URL is origin + "/#d=" + fragment: "http://127.0.0.1:8080/#d=" is 25 characters.
    let url_len = "http://127.0.0.1:8080/#d=".len() + frag.len();
    println!("Puma 560 share URL with joint values: {url_len} characters");
    assert!(url_len < 600, "URL is {url_len} characters");
}

#[test]
fn validation_reports_every_problem_with_its_path() {
    let text = r#"{"format":"linklab.robot","version":1,"name":"bad","links":[
        {"name":"a","a":1e9,"alpha":"x","qlim":[1,-1]},
        {"name":"b","mass":-2,"inertia":[[1,2,0],[0,1,0],[0,0,1]],"color":"red","alhpa":1},
        {"name":"c","joint":"spherical","home":5}
    ]}"#;
    let err = parse_robot(text).unwrap_err();
    let msgs: Vec<String> = err.issues.iter().map(|i| i.to_string()).collect();
    let has = |needle: &str| {
        assert!(
            msgs.iter().any(|m| m.contains(needle)),
            "missing {needle:?} in {msgs:#?}"
        )
    };
    has("links[0].alpha: expected a number");
    has("links[1].alhpa: unknown field");
    has("links[2].joint: expected \"revolute\" or \"prismatic\"");
    // Value problems are reported alongside the type problems.
    has("links[0].a: 1000000000 is too large");
    has("links[1].mass: must not be negative");
    has("links[2].home: 5 is outside the limits");

    // With the type errors fixed, the semantic checks report every value problem at once.
    let text = r#"{"format":"linklab.robot","version":1,"links":[
        {"a":1e9,"qlim":[1,-1]},
        {"mass":-2,"inertia":[[1,2,0],[0,1,0],[0,0,1]],"color":"red"},
        {"home":5},
        {"inertia":[[1,0,0],[0,-1,0],[0,0,1]],"coulomb":[-1,1],"radius":0}
    ]}"#;
    let msgs: Vec<String> = parse_robot(text)
        .unwrap_err()
        .issues
        .iter()
        .map(|i| i.to_string())
        .collect();
    let has = |needle: &str| {
        assert!(
            msgs.iter().any(|m| m.contains(needle)),
            "missing {needle:?} in {msgs:#?}"
        )
    };
    has("links[0].a: 1000000000 is too large");
    has("links[0].qlim: lower limit 1 is above upper limit -1");
    has("links[1].mass: must not be negative");
    has("links[1].inertia: not symmetric");
    has("links[1].color: \"red\" is not a colour");
    has("links[2].home: 5 is outside the limits");
    has("links[3].inertia: not positive semi-definite");
    has("links[3].coulomb[0]: Tc+ must not be negative");
    has("links[3].coulomb[1]: Tc− must not be positive");
    has("links[3].radius: must be positive");
}

#[test]
fn empty_arm_newer_version_and_garbage_are_refused_clearly() {
    let e = parse_robot(r#"{"format":"linklab.robot","version":1,"links":[]}"#).unwrap_err();
    assert_eq!(e.to_string(), "links: a robot needs at least one link");
    let e = parse_robot(r#"{"format":"linklab.robot","version":7,"links":[]}"#).unwrap_err();
    assert!(e.to_string().contains("newer LinkLab (version 7)"), "{e}");
    let e = parse_robot(r#"{"format":"something.else","version":1}"#).unwrap_err();
    assert!(
        e.to_string()
            .starts_with("format: expected \"linklab.robot\""),
        "{e}"
    );
    let e = parse_robot("{\"format\": ").unwrap_err();
    assert!(e.to_string().contains("not valid JSON (line 1"), "{e}");
    let e = parse_robot(r#"{"format":"linklab.robot","version":1,"links":[{"a":1}],"base":[[1,0,0,0],[0,1,0,0],[0,0,2,0],[0,0,0,1]]}"#).unwrap_err();
    assert!(
        e.to_string()
            .contains("base: the rotation block is not a proper rotation"),
        "{e}"
    );
}

#[test]
fn tampered_truncated_and_foreign_links_say_so() {
    let frag = share::encode(&presets::robot("ur5").unwrap(), None);
    let truncated = &frag[..frag.len() / 2];
    let e = share::decode(truncated).unwrap_err().to_string();
    assert!(e.contains("damaged") || e.contains("truncated"), "{e}");
    let mut tampered: Vec<char> = frag.chars().collect();
    let mid = tampered.len() / 2;
    tampered[mid] = if tampered[mid] == 'A' { 'B' } else { 'A' };
    let tampered: String = tampered.into_iter().collect();
    assert!(share::decode(&tampered).is_err());
    assert!(share::decode("hello")
        .unwrap_err()
        .to_string()
        .contains("not a LinkLab design link"));
    assert!(share::decode("9.abcd")
        .unwrap_err()
        .to_string()
        .contains("newer LinkLab"));
    assert!(share::decode("1.!!!")
        .unwrap_err()
        .to_string()
        .contains("not base64url"));
    let huge = format!("1.{}", "A".repeat(share::MAX_FRAGMENT_CHARS));
    assert!(share::decode(&huge)
        .unwrap_err()
        .to_string()
        .contains("limit"));
}

#[test]
fn a_deflate_bomb_is_refused() {
    use base64::Engine;
    let zeros = vec![b' '; 8 << 20];
    let packed = miniz_oxide::deflate::compress_to_vec(&zeros, 10);
    let frag = format!(
        "1.{}",
        base64::engine::general_purpose::URL_SAFE_NO_PAD.encode(packed)
    );
    assert!(frag.len() < share::MAX_FRAGMENT_CHARS);
    assert!(share::decode(&frag)
        .unwrap_err()
        .to_string()
        .contains("damaged or truncated"));
}
