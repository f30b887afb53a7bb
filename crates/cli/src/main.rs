//! `linklab`: batch kinematics and dynamics, one JSON object per line in and out, plus the
//! share-link codec and an in-process benchmark. See `linklab --help`.

mod args;
mod bench;
mod failure;
mod plan;
mod program;
mod simulate;

use std::io::{self, BufRead, Read, Write};
use std::process::ExitCode;

use linklab_kin::api::{self, Api, ConvertRequest, ConvertTo, Op, UrdfImportRequest};
use linklab_kin::{codec, presets, share, Model, ValidationError};

use args::{Args, Spec};
use failure::Failure;

const USAGE: &str = "\
usage:
  linklab OP --robot FILE|preset:NAME     JSON lines on stdin → JSON lines on stdout; a bad
                                          line's reply is {\"issues\":[{\"path\",\"message\"}]}
      OP: fk | jacobian | ik | rne | inertia | gravload | coriolis | fdyn | jtraj | ctraj
  linklab ik --all --robot FILE|preset:NAME
                                          every IK solution of each line's {T,q0,starts} within
                                          the joint limits: {solutions:[{q,err_pos,err_rot}]}
  linklab share encode < design.json      print the share-link fragment
  linklab share decode < fragment         print the design JSON
  linklab plan --robot FILE [--csv]        the design's trajectory: a JSON line per sample
                                          {t,q,qd,qdd,tau}, then per way-point
                                          {waypoint,status,message,err_pos,err_rot}; --csv:
                                          the samples CSV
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
  linklab presets                         list the built-in robots
  linklab schema                          the design file's JSON Schema (draft 2020-12)
  linklab --version                       the version of linklab and of the JSON it writes
                                          (`linklab 0.1.0 (output format 3)`)

An unknown option, an option without its value or an argument too many is an error that
names it, with the subcommand's usage (exit status 2).";

/// The operations that read JSON lines on stdin and answer each with a line: those from `fk`
/// to `ctraj`, the first ten of [`Op::ALL`] (the rest are subcommands of their own).
const BATCH: &[Op] = Op::ALL.split_at(10).0;

/// `--robot FILE|preset:NAME`, the one option most subcommands take.
const ROBOT: &[&str] = &["--robot"];

const OP: Spec = Spec {
    command: "OP",
    flags: &[],
    options: ROBOT,
    max_positionals: 0,
    usage: "usage: linklab OP --robot FILE|preset:NAME   (OP: fk | jacobian | ik | rne | inertia | gravload | coriolis | fdyn | jtraj | ctraj)",
};
const PLAN: Spec = Spec {
    command: "plan",
    flags: &["--csv"],
    options: ROBOT,
    max_positionals: 0,
    usage: "usage: linklab plan --robot FILE [--csv]",
};
const PROGRAM: Spec = Spec {
    command: "program",
    flags: &["--csv"],
    options: &["--robot", "--q0"],
    max_positionals: 1,
    usage: "usage: linklab program --robot FILE|preset:NAME [PROGRAM] [--q0 JSON] [--csv]",
};
const SIMULATE: Spec = Spec {
    command: "simulate",
    flags: &[],
    options: ROBOT,
    max_positionals: 0,
    usage: "usage: linklab simulate --robot FILE|preset:NAME < request.json",
};
const EXPORT_RTB: Spec = Spec {
    command: "export rtb",
    flags: &[],
    options: ROBOT,
    max_positionals: 0,
    usage: "usage: linklab export rtb --robot FILE|preset:NAME",
};
const URDF_USAGE: &str =
    "usage: linklab urdf export --robot FILE|preset:NAME | linklab urdf import FILE [--tip LINK]";
const URDF_EXPORT: Spec = Spec {
    command: "urdf export",
    flags: &[],
    options: ROBOT,
    max_positionals: 0,
    usage: URDF_USAGE,
};
const URDF_IMPORT: Spec = Spec {
    command: "urdf import",
    flags: &[],
    options: &["--tip"],
    max_positionals: 1,
    usage: URDF_USAGE,
};
const CONVERT: Spec = Spec {
    command: "convert",
    flags: &[],
    options: ROBOT,
    max_positionals: 1,
    usage: "usage: linklab convert dh|general --robot FILE|preset:NAME",
};
const BENCH: Spec = Spec {
    command: "bench",
    flags: &["--json"],
    options: ROBOT,
    max_positionals: 0,
    usage: "usage: linklab bench --robot FILE|preset:NAME [--json]",
};
const SHARE: Spec = Spec {
    command: "share",
    flags: &[],
    options: &[],
    max_positionals: 1,
    usage: "usage: linklab share encode|decode",
};
const BARE: Spec = Spec {
    command: "presets",
    flags: &[],
    options: &[],
    max_positionals: 0,
    usage: "usage: linklab presets | linklab --help | linklab --version",
};
const SCHEMA: Spec = Spec {
    command: "schema",
    flags: &[],
    options: &[],
    max_positionals: 0,
    usage: "usage: linklab schema",
};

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
        Err(Failure::Usage { message, usage }) => {
            eprintln!("linklab: {message}\n{usage}");
            ExitCode::from(2)
        }
    }
}

fn run(args: &[String]) -> Result<(), Failure> {
    let Some(cmd) = args.first() else {
        return Err(Failure::Usage {
            message: "no command given".into(),
            usage: USAGE,
        });
    };
    let rest = &args[1..];
    match cmd.as_str() {
        "-h" | "--help" | "help" => {
            Args::parse(rest, &BARE)?;
            println!("{USAGE}");
            Ok(())
        }
        "-V" | "--version" => {
            Args::parse(rest, &BARE)?;
            println!(
                "linklab {} (output format {})",
                env!("CARGO_PKG_VERSION"),
                linklab_kin::OUTPUT_FORMAT
            );
            Ok(())
        }
        "presets" => {
            Args::parse(rest, &BARE)?;
            for p in presets::PRESETS {
                println!("preset:{:<12} {}", p.key, p.label);
            }
            Ok(())
        }
        "schema" => {
            Args::parse(rest, &SCHEMA)?;
            let schema = linklab_kin::schema::design_schema();
            let text = serde_json::to_string_pretty(&schema).expect("a JSON tree always prints");
            Ok(plan::write_stdout(&(text + "\n"))?)
        }
        "share" => {
            let a = Args::parse(rest, &SHARE)?;
            match a.positional(0) {
                Some(sub @ ("encode" | "decode")) => Ok(share_cmd(sub)?),
                _ => Err(usage(&SHARE, "encode or decode?")),
            }
        }
        "plan" => {
            let a = Args::parse(rest, &PLAN)?;
            let mut api = Api::new(load_model(a.required("--robot", &PLAN)?)?);
            Ok(plan::run(&mut api, a.flag("--csv"))?)
        }
        "program" => {
            let a = Args::parse(rest, &PROGRAM)?;
            let api = Api::new(load_model(a.required("--robot", &PROGRAM)?)?);
            let q0 = a
                .value("--q0")
                .map(|text| {
                    serde_json::from_str::<Vec<f64>>(text)
                        .map_err(|e| format!("--q0 is not a JSON array of numbers: {e}"))
                })
                .transpose()?;
            program::run(&api, a.positional(0), q0, a.flag("--csv"))
        }
        "simulate" => {
            let a = Args::parse(rest, &SIMULATE)?;
            let mut api = Api::new(load_model(a.required("--robot", &SIMULATE)?)?);
            Ok(simulate::run(&mut api)?)
        }
        "export" => match rest.first().map(String::as_str) {
            Some("rtb") => {
                let a = Args::parse(&rest[1..], &EXPORT_RTB)?;
                let api = Api::new(load_model(a.required("--robot", &EXPORT_RTB)?)?);
                Ok(write_export(api.export_rtb())?)
            }
            _ => Err(usage(&EXPORT_RTB, "export what? (rtb)")),
        },
        "urdf" => match rest.first().map(String::as_str) {
            Some("export") => {
                let a = Args::parse(&rest[1..], &URDF_EXPORT)?;
                let api = Api::new(load_model(a.required("--robot", &URDF_EXPORT)?)?);
                Ok(write_export(api.urdf_export())?)
            }
            Some("import") => {
                let a = Args::parse(&rest[1..], &URDF_IMPORT)?;
                let file = a
                    .positional(0)
                    .ok_or_else(|| usage(&URDF_IMPORT, "which URDF file?"))?;
                Ok(urdf_import(file, a.value("--tip"))?)
            }
            _ => Err(usage(&URDF_EXPORT, "export or import?")),
        },
        "convert" => {
            let a = Args::parse(rest, &CONVERT)?;
            let to = a.positional(0);
            if !matches!(to, Some("dh" | "general")) {
                return Err(usage(&CONVERT, "convert to what? (dh or general)"));
            }
            let mut api = Api::new(load_model(a.required("--robot", &CONVERT)?)?);
            let to = if to == Some("dh") {
                ConvertTo::Dh
            } else {
                ConvertTo::General
            };
            let reply = api
                .convert(&ConvertRequest { to })
                .map_err(|e| e.to_string())?;
            Ok(write_design(&reply.design)?)
        }
        "bench" => {
            let a = Args::parse(rest, &BENCH)?;
            let model = load_model(a.required("--robot", &BENCH)?)?;
            bench::run(&model, a.flag("--json"));
            Ok(())
        }
        other => {
            let Some(op) = BATCH.iter().copied().find(|o| o.name() == other) else {
                return Err(Failure::Usage {
                    message: format!("unknown command {other:?}"),
                    usage: USAGE,
                });
            };
            let spec = Spec {
                command: op.name(),
                flags: if op == Op::Ik { &["--all"] } else { &[] },
                ..OP
            };
            let a = Args::parse(rest, &spec)?;
            let model = load_model(a.required("--robot", &spec)?)?;
            Ok(batch(if a.flag("--all") { Op::IkAll } else { op }, model)?)
        }
    }
}

/// A usage error of `spec`'s subcommand.
fn usage(spec: &Spec, message: &str) -> Failure {
    Failure::Usage {
        message: format!("{}: {message}", spec.command),
        usage: spec.usage,
    }
}

/// An exported file on stdout, and each thing its format leaves out on stderr.
fn write_export(exported: api::ExportReply) -> Result<(), String> {
    for o in &exported.omitted {
        eprintln!("linklab: not carried: {o}");
    }
    plan::write_stdout(&exported.text)
}

/// A design file (its JSON tree) on stdout, pretty-printed as "Export JSON" writes it.
fn write_design(design: &serde_json::Value) -> Result<(), String> {
    let text = serde_json::to_string_pretty(design).expect("a JSON tree always prints");
    plan::write_stdout(&(text + "\n"))
}

/// `linklab urdf import FILE [--tip LINK]`.
fn urdf_import(file: &str, tip: Option<&str>) -> Result<(), String> {
    let urdf = std::fs::read_to_string(file).map_err(|e| format!("cannot read {file}: {e}"))?;
    let tip = tip.map(str::to_string);
    let imported = api::urdf_import(&UrdfImportRequest { urdf, tip }).map_err(|e| {
        let messages: Vec<&str> = e.issues.iter().map(|i| i.message.as_str()).collect();
        format!("{file}: {}", messages.join("\n"))
    })?;
    eprintln!(
        "linklab: {file}: the chain {} ({} joints)",
        imported.chain.join(" → "),
        imported.design["links"].as_array().map_or(0, Vec::len)
    );
    for w in &imported.warnings {
        eprintln!("linklab: {file}: {w}");
    }
    write_design(&imported.design)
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

/// Runs `op` on every stdin line; a bad line gets `{"issues":[{"path","message"}]}` and the
/// rest continue.
fn batch(op: Op, model: Model) -> Result<(), String> {
    let mut api = Api::new(model);
    let stdin = io::stdin();
    let mut out = io::BufWriter::new(io::stdout().lock());
    for line in stdin.lock().lines() {
        let line = line.map_err(|e| format!("reading stdin: {e}"))?;
        if line.trim().is_empty() {
            continue;
        }
        let reply = serde_json::from_str(&line)
            .map_err(|e| ValidationError::single("", format!("not valid JSON: {e}")))
            .and_then(|request| api.call(op, request));
        let text = match reply {
            Ok(reply) => reply.to_json(),
            Err(e) => api::issues_value(&e).to_string(),
        };
        writeln!(out, "{text}").map_err(|e| format!("writing stdout: {e}"))?;
    }
    out.flush().map_err(|e| format!("writing stdout: {e}"))
}

fn share_cmd(sub: &str) -> Result<(), String> {
    let mut input = String::new();
    io::stdin()
        .read_to_string(&mut input)
        .map_err(|e| format!("reading stdin: {e}"))?;
    match sub {
        "encode" => {
            let robot =
                codec::parse_robot(&input).map_err(|e| format!("not a valid design:\n{e}"))?;
            println!("{}", share::encode(&robot, None));
            Ok(())
        }
        _ => {
            let fragment = input.trim();
            let fragment = fragment
                .rsplit_once("#d=")
                .map(|(_, f)| f)
                .unwrap_or(fragment);
            let shared = share::decode(fragment).map_err(|e| e.to_string())?;
            println!("{}", codec::robot_to_json(&shared.robot));
            Ok(())
        }
    }
}
