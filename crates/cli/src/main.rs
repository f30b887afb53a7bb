//! `linklab`: batch kinematics and dynamics, one JSON object per line in and out, plus the
//! share-link codec and an in-process benchmark. See `linklab --help`.

mod bench;
mod failure;
mod ops;
mod plan;
mod program;
mod simulate;

use std::io::{self, BufRead, Read, Write};
use std::process::ExitCode;

use linklab_kin::{codec, presets, share, Model};

use failure::Failure;

const USAGE: &str = "\
usage:
  linklab OP --robot FILE|preset:NAME     JSON lines on stdin → JSON lines on stdout
      OP: fk | jacobian | ik | rne | inertia | gravload | coriolis | fdyn | jtraj | ctraj
  linklab share encode < design.json      print the share-link fragment
  linklab share decode < fragment         print the design JSON
  linklab plan --robot FILE [--csv]        the design's trajectory: a JSON line per sample
                                          {t,q,qd,qdd,tau}, then per way-point
                                          {waypoint,status,err_pos,err_rot}; --csv: the samples CSV
  linklab program --robot FILE|preset:NAME [PROGRAM] [--q0 JSON] [--csv]
                                          the robot program in the file PROGRAM (else the
                                          design's \"program\"), with its objects, from the
                                          design's home (or --q0 '[…]'), planned as the app
                                          plans it, written as by `linklab plan` (way-point lines
                                          add the program's \"line\"); an error in the program is
                                          printed as `line N, column C: …` and writes nothing
  linklab simulate --robot FILE|preset:NAME < request.json
                                          one JSON object {q0,qd0,duration,dt,integrator:
                                          \"rk4\"|\"adaptive\",rtol,atol,controller:{kind:\"none\"|
                                          \"pd\"|\"computed_torque\",kp,kd,gravity_compensation},
                                          payload:{mass,com,inertia,model_error},
                                          coulomb_smoothing}, all optional; tracks the design's
                                          trajectory (or holds q0); a JSON line per sample
                                          {t,q,qd,tau,saturated}
  linklab export rtb --robot FILE|preset:NAME
                                          a Robotics Toolbox for Python script defining the
                                          design as a `DHRobot` named `robot` (same kinematics,
                                          limits, gravity and dynamics)
  linklab urdf export --robot FILE|preset:NAME
                                          the design as a URDF (world → base → link1 … linkN →
                                          tool; joint limits, inertials; a payload merged)
  linklab urdf import FILE [--tip LINK]   the serial chain of the URDF FILE from its root to
                                          LINK (default: the end of the longest chain) as a
                                          design file in the general link form, on stdout;
                                          what it leaves out on stderr
  linklab convert dh|general --robot FILE|preset:NAME
                                          the same arm as a design in standard DH form (from
                                          the general link form; says which joints cannot be)
                                          or in the general link form (origin, axis)
  linklab bench --robot FILE|preset:NAME [--json]
  linklab presets                         list the built-in robots";

fn main() -> ExitCode {
    let args: Vec<String> = std::env::args().skip(1).collect();
    match run(&args) {
        Ok(()) => ExitCode::SUCCESS,
        Err(Failure::Message(msg)) => {
            eprintln!("linklab: {msg}");
            ExitCode::FAILURE
        }
        Err(Failure::Bare(msg)) => {
            eprintln!("{msg}");
            ExitCode::FAILURE
        }
    }
}

fn run(args: &[String]) -> Result<(), Failure> {
    let Some(cmd) = args.first() else {
        return Err(USAGE.into());
    };
    match cmd.as_str() {
        "-h" | "--help" | "help" => {
            println!("{USAGE}");
            Ok(())
        }
        "presets" => {
            for p in presets::PRESETS {
                println!("preset:{:<12} {}", p.key, p.label);
            }
            Ok(())
        }
        "share" => Ok(share_cmd(args.get(1).map(String::as_str))?),
        "plan" => {
            let model = load_model(&robot_arg(&args[1..])?)?;
            Ok(plan::run(&model, args.iter().any(|a| a == "--csv"))?)
        }
        "program" => {
            let model = load_model(&robot_arg(&args[1..])?)?;
            let path = positional(&args[1..], &["--robot", "--q0"]);
            let q0 = option_value(&args[1..], "--q0")
                .map(|text| {
                    serde_json::from_str::<Vec<f64>>(&text)
                        .map_err(|e| format!("--q0 is not a JSON array of numbers: {e}"))
                })
                .transpose()?;
            program::run(
                &model,
                path.as_deref(),
                q0,
                args.iter().any(|a| a == "--csv"),
            )
        }
        "simulate" => Ok(simulate::run(
            &load_model(&robot_arg(&args[1..])?)?.robot().clone(),
        )?),
        "export" => match args.get(1).map(String::as_str) {
            Some("rtb") => {
                let model = load_model(&robot_arg(&args[2..])?)?;
                Ok(write_export(linklab_kin::toolbox::script(&model))?)
            }
            _ => Err("usage: linklab export rtb --robot FILE|preset:NAME".into()),
        },
        "urdf" => match args.get(1).map(String::as_str) {
            Some("export") => {
                let model = load_model(&robot_arg(&args[2..])?)?;
                Ok(write_export(linklab_kin::urdf::export(&model))?)
            }
            Some("import") => Ok(urdf_import(&args[2..])?),
            _ => Err(
                "usage: linklab urdf export --robot FILE|preset:NAME | linklab urdf import FILE [--tip LINK]"
                    .into(),
            ),
        },
        "convert" => {
            let usage = "usage: linklab convert dh|general --robot FILE|preset:NAME";
            let to = args.get(1).map(String::as_str);
            let model = load_model(&robot_arg(&args[2..])?)?;
            let robot = match to {
                Some("dh") => linklab_kin::general::to_dh(model.robot())?,
                Some("general") => linklab_kin::general::from_dh(model.robot()),
                _ => return Err(usage.to_string().into()),
            };
            Ok(plan::write_stdout(&(codec::robot_to_json(&robot) + "\n"))?)
        }
        "bench" => {
            let model = load_model(&robot_arg(&args[1..])?)?;
            bench::run(&model, args.iter().any(|a| a == "--json"));
            Ok(())
        }
        op if ops::OPS.contains(&op) => {
            let model = load_model(&robot_arg(&args[1..])?)?;
            Ok(batch(op, &model)?)
        }
        other => Err(format!("unknown command {other:?}\n{USAGE}").into()),
    }
}

/// The value after the option `name`, if given.
fn option_value(args: &[String], name: &str) -> Option<String> {
    let i = args.iter().position(|a| a == name)?;
    args.get(i + 1).cloned()
}

/// The first argument that is neither an option nor the value of one of `with_value`.
fn positional(args: &[String], with_value: &[&str]) -> Option<String> {
    let mut k = 0;
    while k < args.len() {
        if with_value.contains(&args[k].as_str()) {
            k += 2;
        } else if args[k].starts_with("--") {
            k += 1;
        } else {
            return Some(args[k].clone());
        }
    }
    None
}

/// An exported file on stdout, and each thing its format leaves out on stderr.
fn write_export(exported: linklab_kin::exported::Exported) -> Result<(), String> {
    for o in &exported.omitted {
        eprintln!("linklab: not carried: {o}");
    }
    plan::write_stdout(&exported.text)
}

/// `linklab urdf import FILE [--tip LINK]`.
fn urdf_import(args: &[String]) -> Result<(), String> {
    let usage = "usage: linklab urdf import FILE [--tip LINK]";
    let (mut file, mut tip) = (None, None);
    let mut rest = args.iter();
    while let Some(a) = rest.next() {
        match a.as_str() {
            "--tip" => tip = Some(rest.next().ok_or(usage)?.as_str()),
            _ if file.is_none() && !a.starts_with("--") => file = Some(a.as_str()),
            _ => return Err(usage.into()),
        }
    }
    let file = file.ok_or(usage)?;
    let text = std::fs::read_to_string(file).map_err(|e| format!("cannot read {file}: {e}"))?;
    let imported = linklab_kin::urdf::import(&text, tip).map_err(|e| format!("{file}: {e}"))?;
    Model::new(imported.robot.clone())
        .map_err(|e| format!("{file}: the chain makes no valid design:\n{e}"))?;
    eprintln!(
        "linklab: {file}: the chain {} ({} joints)",
        imported.chain.join(" → "),
        imported.robot.links.len()
    );
    for w in &imported.warnings {
        eprintln!("linklab: {file}: {w}");
    }
    plan::write_stdout(&(codec::robot_to_json(&imported.robot) + "\n"))
}

fn robot_arg(args: &[String]) -> Result<String, String> {
    if !args.iter().any(|a| a == "--robot") {
        return Err("missing --robot FILE|preset:NAME".into());
    }
    option_value(args, "--robot").ok_or_else(|| "--robot needs FILE or preset:NAME".into())
}

/// Loads `preset:NAME` or a design file; a bad file lists every validation message.
fn load_model(spec: &str) -> Result<Model, String> {
    let robot = if let Some(key) = spec.strip_prefix("preset:") {
        presets::robot(key)
            .ok_or_else(|| format!("unknown preset {key:?} (presets: {})", presets::keys()))?
    } else {
        let text = std::fs::read_to_string(spec).map_err(|e| format!("cannot read {spec}: {e}"))?;
        codec::parse_robot(&text).map_err(|e| format!("{spec} is not a valid design:\n{e}"))?
    };
    Model::new(robot).map_err(|e| format!("{spec} is not a valid design:\n{e}"))
}

/// Runs `op` on every stdin line; a bad line gets `{"error": …}` and the rest continue.
fn batch(op: &str, model: &Model) -> Result<(), String> {
    let mut solver = ops::Ops::new(model);
    let stdin = io::stdin();
    let mut out = io::BufWriter::new(io::stdout().lock());
    for line in stdin.lock().lines() {
        let line = line.map_err(|e| format!("reading stdin: {e}"))?;
        if line.trim().is_empty() {
            continue;
        }
        let reply = match serde_json::from_str(&line) {
            Ok(input) => solver
                .run(op, &input)
                .unwrap_or_else(|e| serde_json::json!({ "error": e })),
            Err(e) => serde_json::json!({ "error": format!("not valid JSON: {e}") }),
        };
        writeln!(out, "{reply}").map_err(|e| format!("writing stdout: {e}"))?;
    }
    out.flush().map_err(|e| format!("writing stdout: {e}"))
}

fn share_cmd(sub: Option<&str>) -> Result<(), String> {
    let mut input = String::new();
    io::stdin()
        .read_to_string(&mut input)
        .map_err(|e| format!("reading stdin: {e}"))?;
    match sub {
        Some("encode") => {
            let robot =
                codec::parse_robot(&input).map_err(|e| format!("not a valid design:\n{e}"))?;
            println!("{}", share::encode(&robot, None));
            Ok(())
        }
        Some("decode") => {
            let fragment = input.trim();
            let fragment = fragment
                .rsplit_once("#d=")
                .map(|(_, f)| f)
                .unwrap_or(fragment);
            let shared = share::decode(fragment).map_err(|e| e.to_string())?;
            println!("{}", codec::robot_to_json(&shared.robot));
            Ok(())
        }
        _ => Err("usage: linklab share encode|decode".into()),
    }
}
