//! The operations' names and the fields each one's request reads.

/// Every operation a design answers.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Op {
    Fk,
    Jacobian,
    Ik,
    Rne,
    Inertia,
    Gravload,
    Coriolis,
    Fdyn,
    Jtraj,
    Ctraj,
    Plan,
    Program,
    Simulate,
    Convert,
    UrdfExport,
    ExportRtb,
    IkAll,
}

impl Op {
    pub const ALL: [Op; 17] = [
        Op::Fk,
        Op::Jacobian,
        Op::Ik,
        Op::Rne,
        Op::Inertia,
        Op::Gravload,
        Op::Coriolis,
        Op::Fdyn,
        Op::Jtraj,
        Op::Ctraj,
        Op::Plan,
        Op::Program,
        Op::Simulate,
        Op::Convert,
        Op::UrdfExport,
        Op::ExportRtb,
        Op::IkAll,
    ];

    /// The operation's name in requests (`"fk"`, `"urdf_export"`): the CLI's subcommand with `_`
    /// for the space, the JS module's `robot.request(name, …)`, the worker's `op`.
    pub fn name(self) -> &'static str {
        match self {
            Op::Fk => "fk",
            Op::Jacobian => "jacobian",
            Op::Ik => "ik",
            Op::Rne => "rne",
            Op::Inertia => "inertia",
            Op::Gravload => "gravload",
            Op::Coriolis => "coriolis",
            Op::Fdyn => "fdyn",
            Op::Jtraj => "jtraj",
            Op::Ctraj => "ctraj",
            Op::Plan => "plan",
            Op::Program => "program",
            Op::Simulate => "simulate",
            Op::Convert => "convert",
            Op::UrdfExport => "urdf_export",
            Op::ExportRtb => "export_rtb",
            Op::IkAll => "ik_all",
        }
    }

    /// The operation named `name`.
    pub fn parse(name: &str) -> Option<Op> {
        Op::ALL.into_iter().find(|op| op.name() == name)
    }

    /// The fields its request takes (docs/cli.md lists them; a test checks both lists against
    /// the types).
    pub fn fields(self) -> &'static [&'static str] {
        match self {
            Op::Fk | Op::Jacobian | Op::Inertia | Op::Gravload => &["q"],
            Op::Ik => &["T", "q0", "mask"],
            Op::IkAll => &["T", "q0", "starts"],
            Op::Rne => &["q", "qd", "qdd", "gravity"],
            Op::Coriolis => &["q", "qd"],
            Op::Fdyn => &["q", "qd", "tau"],
            Op::Jtraj => &["q0", "qf", "t"],
            Op::Ctraj => &["T0", "Tf", "t", "q0"],
            Op::Plan => &["q0"],
            Op::Program => &["program", "q0"],
            Op::Simulate => &[
                "q0",
                "qd0",
                "duration",
                "dt",
                "integrator",
                "rtol",
                "atol",
                "controller",
                "payload",
                "coulomb_smoothing",
            ],
            Op::Convert => &["to"],
            Op::UrdfExport | Op::ExportRtb => &[],
        }
    }
}
