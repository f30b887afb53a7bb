//! The batch operations: one JSON request in, one JSON reply out.

use linklab_kin::dynamics::{self, rne, RneTerms};
use linklab_kin::ik::{IkOptions, IkSolver, IkTarget, LevenbergMarquardt};
use linklab_kin::pose::{
    has_affine_last_row, has_rotation_block, matrix_rows, pose_from_rows, pose_to_rows,
};
use linklab_kin::{fk, jacobian, trajectory, Data, Model};
use nalgebra::{DMatrix, Vector3};
use serde_json::{json, Value};

pub const OPS: &[&str] = &[
    "fk", "jacobian", "ik", "rne", "inertia", "gravload", "coriolis", "fdyn", "jtraj", "ctraj",
];

/// A model with the scratch every operation needs, reused across lines.
pub struct Ops<'m> {
    model: &'m Model,
    data: Data,
    ik: LevenbergMarquardt<'m>,
}

fn vector(input: &Value, key: &str, n: Option<usize>) -> Result<Vec<f64>, String> {
    let v = input.get(key).ok_or_else(|| format!("missing \"{key}\""))?;
    let items = v
        .as_array()
        .ok_or_else(|| format!("\"{key}\" must be an array of numbers"))?;
    let out: Vec<f64> = items
        .iter()
        .enumerate()
        .map(|(i, x)| {
            x.as_f64()
                .filter(|x| x.is_finite())
                .ok_or_else(|| format!("\"{key}\"[{i}] is not a finite number"))
        })
        .collect::<Result<_, _>>()?;
    match n {
        Some(n) if out.len() != n => Err(format!(
            "\"{key}\" has {} values; the robot has {n} joints",
            out.len()
        )),
        _ => Ok(out),
    }
}

fn matrix4(input: &Value, key: &str) -> Result<linklab_kin::Pose, String> {
    let v = input.get(key).ok_or_else(|| format!("missing \"{key}\""))?;
    let rows = v
        .as_array()
        .filter(|r| r.len() == 4)
        .ok_or_else(|| format!("\"{key}\" must be a 4×4 matrix (4 rows)"))?;
    let mut m = [[0.0; 4]; 4];
    for (r, row) in rows.iter().enumerate() {
        let row = row
            .as_array()
            .filter(|c| c.len() == 4)
            .ok_or_else(|| format!("\"{key}\"[{r}] must have 4 numbers"))?;
        for (c, x) in row.iter().enumerate() {
            m[r][c] = x
                .as_f64()
                .filter(|x| x.is_finite())
                .ok_or_else(|| format!("\"{key}\"[{r}][{c}] is not a finite number"))?;
        }
    }
    if !has_rotation_block(&m) || !has_affine_last_row(&m) {
        return Err(format!(
            "\"{key}\" is not a rigid transform (a proper rotation block, last row 0 0 0 1)"
        ));
    }
    Ok(pose_from_rows(&m))
}

fn times(input: &Value) -> Result<Vec<f64>, String> {
    let t = vector(input, "t", None)?;
    if t.is_empty() || t.len() > 1_000_000 {
        return Err("\"t\" must hold 1 to 1,000,000 sample times".into());
    }
    if t.windows(2).any(|w| w[1] < w[0]) || t[0] < 0.0 {
        return Err("\"t\" must be non-negative and non-decreasing (seconds)".into());
    }
    Ok(t)
}

fn traj_json(t: &trajectory::JointTrajectory) -> Value {
    json!({ "t": t.t, "q": t.q, "qd": t.qd, "qdd": t.qdd })
}

impl<'m> Ops<'m> {
    pub fn new(model: &'m Model) -> Self {
        Ops {
            model,
            data: Data::new(model),
            ik: LevenbergMarquardt::new(model),
        }
    }

    pub fn run(&mut self, op: &str, input: &Value) -> Result<Value, String> {
        let model = self.model;
        let n = model.dof();
        if !input.is_object() {
            return Err("each line must be a JSON object".into());
        }
        match op {
            "fk" => {
                let q = vector(input, "q", Some(n))?;
                let t = fk::link_frames(model, &mut self.data, &q);
                // Each link's own frame (for an imported arm, the URDF's link frame).
                let frames: Vec<_> = (self.data.t_world_frames.iter().enumerate())
                    .map(|(k, t)| pose_to_rows(&model.t_world_link(k, t)))
                    .collect();
                Ok(json!({ "T": pose_to_rows(&t), "frames": frames }))
            }
            "jacobian" => {
                let q = vector(input, "q", Some(n))?;
                let t = jacobian::jacob0(model, &mut self.data, &q);
                let j0 = &self.data.jacob0;
                let mut je = j0.clone();
                jacobian::world_to_tool_axes(&t, &mut je);
                Ok(
                    json!({ "jacob0": matrix_rows(j0), "jacobe": matrix_rows(&je), "manipulability": jacobian::manipulability(j0, jacobian::Axes::All) }),
                )
            }
            "ik" => {
                let t = matrix4(input, "T")?;
                let q0 = if input.get("q0").is_some() {
                    vector(input, "q0", Some(n))?
                } else {
                    model.q_mid()
                };
                let mask = match input.get("mask") {
                    None => [true; 6],
                    Some(Value::Array(m)) if m.len() == 6 => {
                        let mut out = [true; 6];
                        for (i, v) in m.iter().enumerate() {
                            out[i] = match v {
                                Value::Bool(b) => *b,
                                Value::Number(x) => x.as_f64() != Some(0.0),
                                _ => {
                                    return Err(format!("\"mask\"[{i}] must be true/false or 1/0"))
                                }
                            };
                        }
                        out
                    }
                    Some(_) => return Err("\"mask\" must be 6 flags [x y z rx ry rz]".into()),
                };
                let r = self.ik.solve(
                    &IkTarget {
                        t_world_tool: t,
                        mask,
                    },
                    &q0,
                    &IkOptions::default(),
                );
                Ok(
                    json!({ "q": r.q, "status": r.status.as_str(), "message": r.status.message(), "iterations": r.iterations, "err_pos": r.pos_err_m, "err_rot": r.rot_err_rad }),
                )
            }
            "rne" => {
                let (q, qd, qdd) = (
                    vector(input, "q", Some(n))?,
                    vector(input, "qd", Some(n))?,
                    vector(input, "qdd", Some(n))?,
                );
                let mut terms = RneTerms::full(model);
                if input.get("gravity").is_some() {
                    let g = vector(input, "gravity", Some(3))?;
                    terms.gravity = Vector3::new(g[0], g[1], g[2]);
                }
                let mut tau = vec![0.0; n];
                rne(model, &mut self.data, &q, &qd, &qdd, terms, &mut tau);
                Ok(json!({ "tau": tau }))
            }
            "inertia" => {
                let q = vector(input, "q", Some(n))?;
                let mut m = DMatrix::zeros(n, n);
                dynamics::inertia_matrix(model, &mut self.data, &q, &mut m);
                Ok(json!({ "M": matrix_rows(&m) }))
            }
            "gravload" => {
                let q = vector(input, "q", Some(n))?;
                let mut tau = vec![0.0; n];
                dynamics::gravload(model, &mut self.data, &q, &mut tau);
                Ok(json!({ "tau": tau }))
            }
            "coriolis" => {
                let (q, qd) = (vector(input, "q", Some(n))?, vector(input, "qd", Some(n))?);
                let mut tau = vec![0.0; n];
                dynamics::coriolis(model, &mut self.data, &q, &qd, &mut tau);
                Ok(json!({ "tau": tau }))
            }
            "fdyn" => {
                let (q, qd, tau) = (
                    vector(input, "q", Some(n))?,
                    vector(input, "qd", Some(n))?,
                    vector(input, "tau", Some(n))?,
                );
                let mut qdd = vec![0.0; n];
                dynamics::forward_dynamics(model, &mut self.data, &q, &qd, &tau, &mut qdd)
                    .map_err(|e| e.to_string())?;
                Ok(json!({ "qdd": qdd }))
            }
            "jtraj" => {
                let (q0, qf, t) = (
                    vector(input, "q0", Some(n))?,
                    vector(input, "qf", Some(n))?,
                    times(input)?,
                );
                Ok(traj_json(&trajectory::jtraj(&q0, &qf, &t)))
            }
            "ctraj" => {
                let (t0, tf, t) = (matrix4(input, "T0")?, matrix4(input, "Tf")?, times(input)?);
                let q_seed = if input.get("q0").is_some() {
                    vector(input, "q0", Some(n))?
                } else {
                    model.q_mid()
                };
                let opts = IkOptions::default();
                let ik = &mut self.ik;
                let path = trajectory::cartesian_path(&t0, &tf, &t, &q_seed, |pose, seed| {
                    let r = ik.solve(&IkTarget::pose(*pose), seed, &opts);
                    if r.status.reached() {
                        Ok(r.q)
                    } else {
                        Err(format!(
                            "IK ended {} (position error {})",
                            r.status,
                            linklab_kin::human::quantity(r.pos_err_m, "m")
                        ))
                    }
                })
                .map_err(|e| e.to_string())?;
                Ok(traj_json(&path))
            }
            other => Err(format!("unknown operation {other:?}")),
        }
    }
}
