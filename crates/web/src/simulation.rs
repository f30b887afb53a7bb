//! The simulation panel's settings as typed, turned field by field into a job for the compute
//! worker (a design file and a `linklab simulate` request), and the worker's result arranged
//! for the plots. Plain Rust.

use linklab_kin::sim::control::default_gains;
use linklab_kin::sim::request::{ControllerRequest, PayloadRequest};
use linklab_kin::sim::{ControllerKind, Integrator, SimRequest};
use linklab_kin::trajectory::plan::PlannedTrajectory;
use linklab_kin::validate::Issue;
use linklab_kin::{codec, Model, Robot, ValidationError};

use crate::plot::escape;

/// The settings as the inputs hold them (text where the user types).
#[derive(Clone, Debug, PartialEq)]
pub struct SimInputs {
    pub kind: ControllerKind,
    pub gravity_compensation: bool,
    /// Per joint, as typed.
    pub kp: Vec<String>,
    pub kd: Vec<String>,
    /// Step (ms), duration (s) and the model's payload error (%).
    pub step_ms: String,
    pub duration_s: String,
    pub model_error_pct: String,
    pub integrator: Integrator,
}

/// A typed field of the panel.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum SimField {
    Step,
    Duration,
    ModelError,
    /// Joint j's gains.
    Kp(usize),
    Kd(usize),
}

/// Default duration when there is no trajectory to track (s).
pub const HOLD_DURATION_S: f64 = 2.0;

impl SimInputs {
    /// Defaults for `model` at `q`: PD with gravity compensation and gains from the inertia.
    pub fn new(model: &Model, q: &[f64]) -> Self {
        let mut inputs = SimInputs {
            kind: ControllerKind::Pd,
            gravity_compensation: true,
            kp: Vec::new(),
            kd: Vec::new(),
            step_ms: "1".into(),
            duration_s: String::new(),
            model_error_pct: "0".into(),
            integrator: Integrator::Rk4,
        };
        inputs.reset_gains(model, q);
        inputs
    }

    /// The default gains of the chosen controller at `q`.
    pub fn reset_gains(&mut self, model: &Model, q: &[f64]) {
        let (kp, kd) = default_gains(model, q, self.kind);
        let text = |v: Vec<f64>| v.into_iter().map(|x| x.to_string()).collect();
        self.kp = text(kp);
        self.kd = text(kd);
    }

    /// Sets a typed field.
    pub fn set(&mut self, field: SimField, text: String) {
        let slot = match field {
            SimField::Step => &mut self.step_ms,
            SimField::Duration => &mut self.duration_s,
            SimField::ModelError => &mut self.model_error_pct,
            SimField::Kp(j) => match self.kp.get_mut(j) {
                Some(g) => g,
                None => return,
            },
            SimField::Kd(j) => match self.kd.get_mut(j) {
                Some(g) => g,
                None => return,
            },
        };
        *slot = text;
    }

    /// The job for the compute worker: the design file (without its trajectory when the
    /// simulation holds `q0` rather than tracking the computed `plan`) and a `linklab simulate`
    /// request, from `q0` at rest. Every field that is not a number is reported with its path
    /// (`simulation.kp[2]`); the rest is checked where it runs ([`panel_issues`] names those).
    pub fn request(
        &self,
        robot: &Robot,
        q0: &[f64],
        plan: Option<&PlannedTrajectory>,
    ) -> Result<(String, SimRequest), ValidationError> {
        let mut issues = Vec::new();
        let mut number = |path: String, text: &str| -> f64 {
            match text.trim().parse::<f64>() {
                Ok(v) if v.is_finite() => v,
                _ => {
                    issues.push(Issue {
                        path,
                        message: format!(
                            "{} is not a number",
                            linklab_kin::human::quoted(text.trim())
                        ),
                    });
                    f64::NAN
                }
            }
        };
        let n = robot.links.len();
        let mut gains = |name: &str, texts: &[String]| -> Vec<f64> {
            (0..n)
                .map(|j| {
                    number(
                        format!("simulation.{name}[{j}]"),
                        texts.get(j).map_or("", String::as_str),
                    )
                })
                .collect()
        };
        let kp = gains("kp", &self.kp);
        let kd = gains("kd", &self.kd);
        let step_ms = number("simulation.step".into(), &self.step_ms);
        let error_pct = number("simulation.model_error".into(), &self.model_error_pct);
        let tracking = plan.and_then(|p| p.samples.t.last().copied());
        let duration_s = if self.duration_s.trim().is_empty() {
            tracking.unwrap_or(HOLD_DURATION_S)
        } else {
            number("simulation.duration".into(), &self.duration_s)
        };
        if !issues.is_empty() {
            return Err(ValidationError { issues });
        }
        let mut design = robot.clone();
        if tracking.is_none() {
            design.trajectory = None;
        }
        let request = SimRequest {
            duration: Some(duration_s),
            dt: Some(step_ms / 1000.0),
            integrator: Some(self.integrator),
            controller: Some(ControllerRequest {
                kind: self.kind,
                kp: Some(kp),
                kd: Some(kd),
                gravity_compensation: self.gravity_compensation,
            }),
            q0: tracking.is_none().then(|| q0.to_vec()),
            payload: robot.payload.as_ref().map(|p| PayloadRequest {
                mass: p.mass,
                com: p.com,
                inertia: p.inertia,
                model_error: error_pct / 100.0,
            }),
            ..SimRequest::default()
        };
        Ok((codec::robot_to_json(&design), request))
    }
}

/// The worker's issues (the request's paths: `controller.kp[2]`, `dt`) in the panel's names.
pub fn panel_issues(issues: Vec<Issue>) -> ValidationError {
    ValidationError {
        issues: issues
            .into_iter()
            .map(|i| Issue {
                path: format!("simulation.{}", panel_path(&i.path)),
                message: i.message,
            })
            .collect(),
    }
}

/// `controller.kp[2]` → `kp[2]`, `dt` → `step`, `payload.model_error` → `model_error`.
fn panel_path(core: &str) -> String {
    let p = core.strip_prefix("controller.").unwrap_or(core);
    let p = p.strip_prefix("payload.").unwrap_or(p);
    match p {
        "dt" => "step".into(),
        other => other.into(),
    }
}

/// The energy readout of a run: at the start and end, and its largest change (J).
pub fn energy_text(e0_j: f64, e1_j: f64, drift_j: f64) -> String {
    use linklab_kin::human::quantity;
    format!(
        "Energy (kinetic + potential): {} at the start, {} at the end; it changed by at most {} (no controller: with no friction it stays constant).",
        quantity(e0_j, "J"),
        quantity(e1_j, "J"),
        quantity(drift_j, "J")
    )
}

/// A number input of the panel: its label, what it edits (`data-field`, and `data-index` for a
/// joint or a payload field) and its value.
fn number_input(label: &str, field: &str, index: Option<usize>, value: &str) -> String {
    let index = index
        .map(|i| format!(r#" data-index="{i}""#))
        .unwrap_or_default();
    format!(
        r#"<input type="number" step="any" class="short" aria-label="{}" data-field="{field}"{index} value="{}">"#,
        escape(label),
        escape(value)
    )
}

/// The settings row: "Controller", gravity compensation, "Integrator", step and duration.
pub fn settings_html(inputs: &SimInputs) -> String {
    let options: String = ControllerKind::ALL
        .iter()
        .map(|k| {
            let selected = if *k == inputs.kind { " selected" } else { "" };
            format!(
                r#"<option value="{}"{selected}>{}</option>"#,
                k.key(),
                k.label()
            )
        })
        .collect();
    let checked = if inputs.gravity_compensation {
        " checked"
    } else {
        ""
    };
    format!(
        concat!(
            r#"<label>Controller <select aria-label="Controller" data-field="controller">{options}</select></label>"#,
            r#"<label><input type="checkbox" data-field="gravity"{checked}> gravity compensation (PD)</label>"#,
            r#"<label>Integrator <select aria-label="Integrator" data-field="integrator"><option value="rk4">RK4, fixed step</option><option value="adaptive">adaptive (Dormand–Prince 5(4))</option></select></label>"#,
            r#"<label>Step (ms) {step}</label><label>Duration (s) {duration}</label>"#,
        ),
        options = options,
        checked = checked,
        step = number_input("Step (ms)", "step", None, &inputs.step_ms),
        duration = number_input("Duration (s)", "duration", None, &inputs.duration_s),
    )
}

/// The gains table: per joint its name, "Kp" and "Kd" (labelled `Kp 2 (N·m/rad)`).
pub fn gains_html(inputs: &SimInputs, links: &[linklab_kin::Link]) -> String {
    let rows: String = links
        .iter()
        .enumerate()
        .map(|(j, l)| {
            let (up, ud) = inputs.kind.gain_units(l.is_revolute());
            let value = |v: &[String]| v.get(j).cloned().unwrap_or_default();
            format!(
                r#"<tr><th scope="row">{}</th><td>{}</td><td>{}</td></tr>"#,
                escape(&l.name),
                number_input(
                    &format!("Kp {} ({up})", j + 1),
                    "kp",
                    Some(j),
                    &value(&inputs.kp)
                ),
                number_input(
                    &format!("Kd {} ({ud})", j + 1),
                    "kd",
                    Some(j),
                    &value(&inputs.kd)
                ),
            )
        })
        .collect();
    format!(
        r#"<thead><tr><th scope="col">joint</th><th scope="col">Kp</th><th scope="col">Kd</th></tr></thead><tbody>{rows}</tbody>"#
    )
}

/// The "Payload" fields (in display units) and the controller model's error in it (%).
pub fn payload_html(
    payload: Option<&linklab_kin::robot::Payload>,
    inputs: &SimInputs,
    units: crate::units::Units,
) -> String {
    use crate::state::PayloadField;
    use crate::units::Quantity;
    let mut out = String::from("<legend>Payload</legend>");
    out += &PayloadField::ALL
        .iter()
        .enumerate()
        .map(|(k, f)| {
            let unit = if f.quantity() == Quantity::Plain {
                f.si_unit()
            } else {
                units.symbol(f.quantity())
            };
            let value = payload
                .map(|p| units.show(f.quantity(), f.get(p)))
                .unwrap_or_default();
            let label = format!("{} ({unit})", f.label());
            format!(
                r#"<label class="prop">{} {}</label>"#,
                escape(&label),
                number_input(&label, "payload", Some(k), &value)
            )
        })
        .collect::<String>();
    out.push_str(&format!(
        r#"<label class="prop">Model payload error (%) {}</label>"#,
        number_input(
            "Model payload error (%)",
            "model_error",
            None,
            &inputs.model_error_pct
        )
    ));
    out
}

/// A finished run arranged for the plots: per sample the joint values, the tracking error and
/// the applied torque, and the spans where some joint's torque limit was reached.
#[derive(Clone, Debug, PartialEq)]
pub struct SimCurves {
    pub t: Vec<f64>,
    pub q: Vec<Vec<f64>>,
    pub error: Vec<Vec<f64>>,
    pub tau: Vec<Vec<f64>>,
    /// Saturated time spans `[t0, t1]` (s).
    pub saturated: Vec<(f64, f64)>,
    /// Energy at the first and last sample, and its largest departure from the first (J).
    pub energy: (f64, f64, f64),
}

impl SimCurves {
    /// From the worker's packed samples (`linklab_kin::sim::pack`); `None` when malformed.
    pub fn from_packed(packed: &[f64]) -> Option<SimCurves> {
        let (&n, &count) = (packed.first()?, packed.get(1)?);
        let (n, count) = (n as usize, count as usize);
        let stride = linklab_kin::sim::packed_stride(n);
        let body = packed.get(2..)?;
        if body.len() != count * stride || count == 0 {
            return None;
        }
        let mut c = SimCurves {
            t: Vec::with_capacity(count),
            q: Vec::with_capacity(count),
            error: Vec::with_capacity(count),
            tau: Vec::with_capacity(count),
            saturated: Vec::new(),
            energy: (0.0, 0.0, 0.0),
        };
        let e0 = body[stride - 1];
        let mut drift: f64 = 0.0;
        for (k, s) in body.chunks_exact(stride).enumerate() {
            let part = |i: usize| &s[1 + i * n..1 + (i + 1) * n];
            let (t, q, q_ref) = (s[0], part(0), part(2));
            c.t.push(t);
            c.q.push(q.to_vec());
            c.error
                .push(q_ref.iter().zip(q).map(|(r, q)| r - q).collect());
            c.tau.push(part(3).to_vec());
            if part(4).iter().any(|&b| b != 0.0) {
                let t_prev = if k > 0 { c.t[k - 1] } else { t };
                match c.saturated.last_mut() {
                    Some(span) if span.1 == t_prev => span.1 = t,
                    _ => c.saturated.push((t, t)),
                }
            }
            drift = drift.max((s[stride - 1] - e0).abs());
            c.energy = (e0, s[stride - 1], drift);
        }
        Some(c)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use linklab_kin::presets;
    use linklab_kin::sim::{pack, simulate};

    /// Runs a job as the worker does.
    fn run(design: &str, request: &SimRequest) -> Result<SimCurves, ValidationError> {
        let design = codec::parse_robot(design)?;
        let (model, spec, reference) = request.resolve(&design)?;
        let run = simulate(&model, &spec, reference)?;
        Ok(SimCurves::from_packed(&pack(&run)).expect("a well-formed pack"))
    }

    #[test]
    fn typed_fields_that_are_not_numbers_are_named_the_rest_is_checked_by_the_worker() {
        let mut robot = presets::robot("puma560").unwrap();
        robot.links[1].tau_max = Some(25.0);
        let model = Model::new(robot.clone()).unwrap();
        let q = model.robot().q_home();
        let mut inputs = SimInputs::new(&model, &q);
        assert_eq!(inputs.kp.len(), 6);
        inputs.set(SimField::Kp(2), "stiff".into());
        inputs.set(SimField::Step, "".into());
        let e = inputs.request(&robot, &q, None).unwrap_err();
        let paths: Vec<&str> = e.issues.iter().map(|i| i.path.as_str()).collect();
        assert_eq!(paths, ["simulation.kp[2]", "simulation.step"], "{e}");
        let mut inputs = SimInputs::new(&model, &q);
        inputs.set(SimField::Kd(0), "-3".into());
        let (design, request) = inputs.request(&robot, &q, None).unwrap();
        let e = panel_issues(run(&design, &request).unwrap_err().issues);
        assert_eq!(e.issues[0].path, "simulation.kd[0]", "{e}");
        let mut inputs = SimInputs::new(&model, &q);
        inputs.set(SimField::Duration, "0.3".into());
        let (design, request) = inputs.request(&robot, &q, None).unwrap();
        let curves = run(&design, &request).unwrap();
        assert_eq!(curves.t.len(), 301);
        assert_eq!(curves.q[0], q, "it starts where the arm is");
        // Holding against gravity needs more than 25 N·m at joint 2: it saturates.
        assert!(!curves.saturated.is_empty());
        assert!(curves.tau.iter().all(|t| t[1].abs() <= 25.0));
        assert!(curves.error.iter().all(|e| e.iter().all(|v| v.is_finite())));
    }

    #[test]
    fn the_markup_escapes_names_and_labels_every_input() {
        let mut robot = presets::robot("puma560").unwrap();
        robot.links[0].name = "<img src=x onerror=alert(1)>\"&'".into();
        let model = Model::new(robot.clone()).unwrap();
        let inputs = SimInputs::new(&model, &robot.q_home());
        let rows = gains_html(&inputs, &robot.links);
        assert!(!rows.contains("<img"), "{rows}");
        assert!(rows.contains("&lt;img src=x onerror=alert(1)&gt;&quot;&amp;&#39;"));
        assert_eq!(rows.matches("<input").count(), 12);
        assert!(rows.contains(r#"aria-label="Kp 2 (N·m/rad)" data-field="kp" data-index="1""#));
        let settings = settings_html(&inputs);
        assert!(
            settings.contains(r#"<option value="pd" selected>PD</option>"#),
            "{settings}"
        );
        let payload = payload_html(None, &inputs, crate::units::Units::default());
        assert!(
            payload.contains(
                r#"aria-label="Payload mass (kg)" data-field="payload" data-index="0" value="""#
            ),
            "{payload}"
        );
    }

    #[test]
    fn a_malformed_pack_is_refused() {
        assert_eq!(SimCurves::from_packed(&[]), None);
        assert_eq!(SimCurves::from_packed(&[2.0, 1.0, 0.0]), None);
    }
}
