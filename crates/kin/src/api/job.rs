//! The protocol of the app's compute worker: the page posts one [`Job`] and gets one
//! [`JobReply`] back, each serialised once as JSON (`serde_json`); the large numeric arrays of
//! a reply (a plan's samples, a simulation, a workspace cloud, meshes) are left out of its JSON
//! ([`JobReply::take_arrays`]) and travel beside it as transferable typed arrays
//! ([`JobReply::put_arrays`]). A job whose arguments do not read is answered with
//! [`JobReply::Issues`], never run with defaults.

use serde::{Deserialize, Serialize};
use serde_json::Value;

use super::reply::{ExportReply, Stopped};
use super::request::{
    ConvertRequest, PlanRequest, ProgramRequest, UrdfImportRequest, WorkspaceRequest,
};
use crate::sim::SimRequest;
use crate::validate::{Issue, ValidationError};

/// What the page asks of the worker, written `{"plan": {"design": …, "request": …}}` (the
/// operation's name holding its arguments, so that an error's path names the field: serde
/// reads this form without buffering). `design` is a design file's text.
// One job is made per click and moved once: its size does not matter.
#[allow(clippy::large_enum_variant)]
#[derive(Clone, Debug, Serialize, Deserialize)]
#[serde(rename_all = "snake_case", deny_unknown_fields)]
pub enum Job {
    /// Any operation of `api::Op` by name, answered as `linklab` and the JavaScript module
    /// answer it ([`JobReply::Answer`]).
    Call {
        design: String,
        name: String,
        request: Value,
    },
    Plan {
        design: String,
        request: PlanRequest,
    },
    Program {
        design: String,
        request: ProgramRequest,
    },
    Simulate {
        design: String,
        request: SimRequest,
    },
    Workspace {
        design: String,
        request: WorkspaceRequest,
    },
    /// The share-link fragment of the design at joint values `q`.
    Share {
        design: String,
        q: Option<Vec<f64>>,
    },
    Export {
        design: String,
        format: ExportFormat,
    },
    Convert {
        design: String,
        request: ConvertRequest,
    },
    UrdfImport {
        request: UrdfImportRequest,
    },
    /// "Import URDF" of a folder or a `.zip`: the files' bytes travel beside the JSON, in the
    /// order of `names`; `tip` ends the chain.
    UrdfPackage {
        names: Vec<String>,
        tip: Option<String>,
    },
}

/// What "Export …" writes.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum ExportFormat {
    /// `linklab urdf export`.
    Urdf,
    /// `linklab export rtb`: a Robotics Toolbox for Python script.
    Python,
}

/// What the worker answers, written as [`Job`] is (`{"planned": […]}`), each variant's items
/// in the order its doc names them. Items marked "beside" are not in the JSON: they travel as
/// typed arrays ([`JobReply::take_arrays`]). (Tuple variants: the page's wasm decodes them
/// with a third of the code that named fields take, which counts against its size budget.)
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum JobReply {
    /// A [`Job::Call`]'s reply, as `linklab` writes it.
    Answer(Value),
    /// The design or the request is refused: every problem, with its field's path.
    Issues(Vec<Issue>),
    /// A plan: each segment's problems, and (beside)
    /// [`crate::trajectory::plan::PlannedTrajectory::pack`]'s numbers.
    Planned(Vec<Vec<String>>, #[serde(skip)] Vec<f64>),
    /// A program run: its plan's problems per segment, what went wrong by line, and (beside) the
    /// packed plan, each way-point's program line (0 for the start) and its grips
    /// ([`crate::program::pack_carries`]).
    ProgramRun(
        Vec<Vec<String>>,
        Vec<String>,
        #[serde(skip)] Vec<f64>,
        #[serde(skip)] Vec<f64>,
        #[serde(skip)] Vec<f64>,
    ),
    /// A program that cannot run: where (1-based line, column) and why.
    ProgramError(usize, usize, String),
    /// A simulation: its samples' CSV, why it ended early, and (beside) [`crate::sim::pack`]'s
    /// numbers.
    Simulated(String, Option<Stopped>, #[serde(skip)] Vec<f64>),
    /// A workspace cloud: the legend (HTML), the samples, the vertices before thinning, and
    /// (beside) the renderer's line vertices of the whole cloud and of its section.
    Workspace(
        String,
        usize,
        usize,
        #[serde(skip)] Vec<f32>,
        #[serde(skip)] Vec<f32>,
    ),
    /// A share-link fragment.
    Shared(String),
    Exported(ExportReply),
    /// A converted design (a design file's text).
    Converted(String),
    /// An imported chain: the design (a design file's text), its links from the root, and what
    /// the import left out or changed.
    Imported(String, Vec<String>, Vec<String>),
    /// An imported package: [`JobReply::Imported`]'s three, the URDF's path in it, the meshes
    /// it names but lacks, the meshes' names, and (beside) their bounds (lo then hi), each one's
    /// count of floats and all their vertices.
    Package(
        String,
        Vec<String>,
        Vec<String>,
        String,
        Vec<String>,
        Vec<String>,
        #[serde(skip)] Vec<f32>,
        #[serde(skip)] Vec<f64>,
        #[serde(skip)] Vec<f32>,
    ),
}

/// The arrays a reply carries beside its JSON, in its fields' order.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Arrays {
    pub f64s: Vec<Vec<f64>>,
    pub f32s: Vec<Vec<f32>>,
}

impl From<ValidationError> for JobReply {
    fn from(e: ValidationError) -> Self {
        JobReply::Issues(e.issues)
    }
}

impl Job {
    /// The job in its one serialised form.
    pub fn to_json(&self) -> String {
        serde_json::to_string(self).expect("a job holds only numbers, strings and JSON")
    }

    /// A job from the page; an error names the field that does not read.
    pub fn parse(text: &str) -> Result<Job, ValidationError> {
        let value: Value = serde_json::from_str(text)
            .map_err(|e| ValidationError::single("", format!("not valid JSON: {e}")))?;
        super::request::parse(value)
    }
}

impl JobReply {
    /// The reply without its arrays, and the arrays.
    pub fn take_arrays(&mut self) -> Arrays {
        let mut out = Arrays::default();
        let take = std::mem::take::<Vec<f64>>;
        let take32 = std::mem::take::<Vec<f32>>;
        match self {
            JobReply::Planned(_, packed) | JobReply::Simulated(_, _, packed) => {
                out.f64s.push(take(packed))
            }
            JobReply::ProgramRun(_, _, packed, lines, carries) => {
                out.f64s.extend([take(packed), take(lines), take(carries)])
            }
            JobReply::Workspace(_, _, _, whole, section) => {
                out.f32s.extend([take32(whole), take32(section)])
            }
            JobReply::Package(.., bounds, floats, vertices) => {
                out.f64s.push(take(floats));
                out.f32s.extend([take32(bounds), take32(vertices)]);
            }
            _ => {}
        }
        out
    }

    /// Puts back the arrays [`JobReply::take_arrays`] took; `None` when they do not fit.
    pub fn put_arrays(mut self, arrays: Arrays) -> Option<JobReply> {
        let (mut f64s, mut f32s) = (arrays.f64s.into_iter(), arrays.f32s.into_iter());
        match &mut self {
            JobReply::Planned(_, packed) | JobReply::Simulated(_, _, packed) => {
                *packed = f64s.next()?
            }
            JobReply::ProgramRun(_, _, packed, lines, carries) => {
                *packed = f64s.next()?;
                *lines = f64s.next()?;
                *carries = f64s.next()?;
            }
            JobReply::Workspace(_, _, _, whole, section) => {
                *whole = f32s.next()?;
                *section = f32s.next()?;
            }
            JobReply::Package(.., bounds, floats, vertices) => {
                *floats = f64s.next()?;
                *bounds = f32s.next()?;
                *vertices = f32s.next()?;
            }
            _ => {}
        }
        (f64s.next().is_none() && f32s.next().is_none()).then_some(self)
    }

    /// The reply in its one serialised form (without its arrays).
    pub fn to_json(&self) -> String {
        serde_json::to_string(self).expect("a reply holds only numbers, strings and JSON")
    }

    /// A reply from the worker, with the arrays that came beside it. (Read through a JSON tree:
    /// the page's wasm has that parser already, and decoding a tree takes less code.)
    pub fn parse(text: &str, arrays: Arrays) -> Result<JobReply, String> {
        let reply: JobReply = serde_json::from_str::<Value>(text)
            .and_then(serde_json::from_value)
            .map_err(|e| format!("the worker's reply: {e}"))?;
        reply
            .put_arrays(arrays)
            .ok_or_else(|| "the worker's reply came without its arrays".to_string())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_job_reads_back_as_it_was_written_and_a_stray_field_is_refused() {
        let job = Job::Plan {
            design: "{}".into(),
            request: PlanRequest {
                q0: Some(vec![0.5, -1.0]),
            },
        };
        let text = job.to_json();
        assert_eq!(
            text,
            r#"{"plan":{"design":"{}","request":{"q0":[0.5,-1.0]}}}"#
        );
        assert!(
            matches!(Job::parse(&text), Ok(Job::Plan { request, .. }) if request.q0 == Some(vec![0.5, -1.0]))
        );
        // The worker's old name for the start was "seed": now an error that names it.
        let e = Job::parse(r#"{"plan":{"design":"{}","request":{"seed":[0]}}}"#).unwrap_err();
        assert_eq!(e.issues[0].path, "plan.request.seed");
        let e = Job::parse(r#"{"fly":{"design":"{}"}}"#).unwrap_err();
        assert!(e.issues[0].message.contains("unknown variant `fly`"), "{e}");
    }

    #[test]
    fn a_reply_travels_as_json_and_arrays_and_comes_back_whole() {
        let reply = JobReply::ProgramRun(
            vec![vec!["a jump".into()]],
            vec!["line 2: …".into()],
            vec![1.0, 2.0],
            vec![0.0, 2.0],
            vec![],
        );
        let mut sent = reply.clone();
        let arrays = sent.take_arrays();
        assert_eq!(arrays.f64s.len(), 3);
        let text = sent.to_json();
        assert_eq!(text, r#"{"program_run":[[["a jump"]],["line 2: …"]]}"#);
        assert_eq!(JobReply::parse(&text, arrays.clone()), Ok(reply));
        // Arrays that do not fit are refused, not guessed.
        let mut short = arrays;
        short.f64s.pop();
        assert!(JobReply::parse(&text, short).is_err());
        let issues = JobReply::from(ValidationError::single("request.q0", "has 2 values"));
        assert_eq!(
            issues.to_json(),
            r#"{"issues":[{"path":"request.q0","message":"has 2 values"}]}"#
        );
    }
}
