//! One design, validated, with its work space: the JavaScript API's operations on plain numbers
//! (checked inputs; matrices flattened row-major), so that they are tested natively. `lib.rs`
//! only converts to and from JavaScript values.

use linklab_kin::dynamics::{self, rne, RneTerms};
use linklab_kin::ik::{IkOptions, IkResult, IkSolver, IkTarget, LevenbergMarquardt};
use linklab_kin::pose::{has_affine_last_row, has_rotation_block, pose_from_rows, pose_to_rows};
use linklab_kin::trajectory::plan::{plan, PlannedTrajectory};
use linklab_kin::{codec, fk, jacobian, Data, Model, ValidationError};
use nalgebra::DMatrix;

/// A design's model and the buffers its algorithms write.
pub struct Session {
    model: Model,
    data: Data,
    /// Joint-space inertia matrix (n × n), kept between calls.
    m: DMatrix<f64>,
}

/// Every message of a validation error, one per problem, each naming its field.
fn messages(e: ValidationError) -> Vec<String> {
    e.issues.iter().map(ToString::to_string).collect()
}

impl Session {
    /// The design in `text` (a LinkLab design file, JSON), or every problem found in it.
    pub fn from_json(text: &str) -> Result<Session, Vec<String>> {
        let robot = codec::parse_robot(text).map_err(messages)?;
        let model = Model::new(robot).map_err(messages)?;
        let data = Data::new(&model);
        let n = model.dof();
        Ok(Session {
            model,
            data,
            m: DMatrix::zeros(n, n),
        })
    }

    /// Number of joints.
    pub fn dof(&self) -> usize {
        self.model.dof()
    }

    /// Checks that `values`, the argument `name`, holds one finite number per joint.
    fn joints(&self, name: &str, values: &[f64]) -> Result<(), String> {
        let n = self.dof();
        if values.len() != n {
            return Err(format!(
                "{name} has {} values; the robot has {n} joints",
                values.len()
            ));
        }
        match values.iter().position(|x| !x.is_finite()) {
            Some(i) => Err(format!("{name}[{i}] is not a finite number")),
            None => Ok(()),
        }
    }

    /// The tool pose in the world frame at `q_rad` (rad or m per joint): 16 numbers, row-major.
    pub fn fk(&mut self, q_rad: &[f64]) -> Result<Vec<f64>, String> {
        self.joints("q", q_rad)?;
        let t_world_tool = fk::link_frames(&self.model, &mut self.data, q_rad);
        Ok(pose_to_rows(&t_world_tool).concat())
    }

    /// The world-frame Jacobian at `q_rad` (rows vx vy vz wx wy wz): 6 × n, row-major.
    pub fn jacobian(&mut self, q_rad: &[f64]) -> Result<Vec<f64>, String> {
        self.joints("q", q_rad)?;
        jacobian::jacob0(&self.model, &mut self.data, q_rad);
        let j = &self.data.jacob0;
        Ok((0..6)
            .flat_map(|r| (0..j.ncols()).map(move |c| j[(r, c)]))
            .collect())
    }

    /// Joint values reaching the tool pose `t_world_tool` (16 numbers, row-major), starting from
    /// `q0` (the middle of the joint ranges when `None`); the solver's status says whether they do.
    pub fn ik(&mut self, t_world_tool: &[f64], q0: Option<&[f64]>) -> Result<IkResult, String> {
        if t_world_tool.len() != 16 {
            return Err(format!(
                "T has {} values; a pose is 16 (a 4 × 4 matrix, row-major)",
                t_world_tool.len()
            ));
        }
        if let Some(i) = t_world_tool.iter().position(|x| !x.is_finite()) {
            return Err(format!(
                "T[{i}] (row {}, column {}) is not a finite number",
                i / 4,
                i % 4
            ));
        }
        let mut rows = [[0.0; 4]; 4];
        for (i, x) in t_world_tool.iter().enumerate() {
            rows[i / 4][i % 4] = *x;
        }
        if !has_rotation_block(&rows) || !has_affine_last_row(&rows) {
            return Err(
                "T is not a rigid transform (a proper rotation block, last row 0 0 0 1)".into(),
            );
        }
        let seed = match q0 {
            Some(q0) => {
                self.joints("q0", q0)?;
                q0.to_vec()
            }
            None => self.model.q_mid(),
        };
        let mut solver = LevenbergMarquardt::new(&self.model);
        Ok(solver.solve(
            &IkTarget::pose(pose_from_rows(&rows)),
            &seed,
            &IkOptions::default(),
        ))
    }

    /// Joint torques (N·m or N) for `q`, `qd`, `qdd` (SI, per joint): RNE with the design's
    /// gravity, friction and motor inertia.
    pub fn rne(&mut self, q: &[f64], qd: &[f64], qdd: &[f64]) -> Result<Vec<f64>, String> {
        self.joints("q", q)?;
        self.joints("qd", qd)?;
        self.joints("qdd", qdd)?;
        let mut tau = vec![0.0; self.dof()];
        let terms = RneTerms::full(&self.model);
        rne(&self.model, &mut self.data, q, qd, qdd, terms, &mut tau);
        Ok(tau)
    }

    /// The joint-space inertia matrix at `q_rad` (kg·m², kg): n × n, row-major.
    pub fn inertia(&mut self, q_rad: &[f64]) -> Result<Vec<f64>, String> {
        self.joints("q", q_rad)?;
        dynamics::inertia_matrix(&self.model, &mut self.data, q_rad, &mut self.m);
        let n = self.dof();
        Ok((0..n)
            .flat_map(|r| (0..n).map(move |c| (r, c)))
            .map(|(r, c)| self.m[(r, c)])
            .collect())
    }

    /// The design's trajectory planned as the app and `linklab plan` plan it (from the home
    /// configuration).
    pub fn plan(&self) -> Result<PlannedTrajectory, String> {
        let spec = self
            .model
            .robot()
            .trajectory
            .as_ref()
            .ok_or("the design has no \"trajectory\" to plan")?;
        Ok(plan(&self.model, spec, &self.model.robot().q_home()))
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use linklab_kin::ik::IkStatus;
    use linklab_kin::presets;

    fn ur5() -> Session {
        Session::from_json(&codec::robot_to_json(&presets::robot("ur5").unwrap())).unwrap()
    }

    #[test]
    fn every_validation_message_comes_back() {
        let mut robot = codec::robot_to_value(&presets::robot("ur5").unwrap());
        robot["links"][1]["a"] = serde_json::json!("wide");
        robot["links"][3]["qlim"] = serde_json::json!([2.0, 1.0]);
        let errors = Session::from_json(&robot.to_string()).err().unwrap();
        assert!(errors.len() >= 2, "{errors:?}");
        assert!(
            errors.iter().any(|e| e.contains("links[1].a")),
            "{errors:?}"
        );
        assert!(errors.iter().any(|e| e.contains("links[3]")), "{errors:?}");
        assert!(Session::from_json("{not json").is_err());
    }

    #[test]
    fn operations_agree_with_the_core_and_check_their_inputs() {
        let mut s = ur5();
        let model = Model::new(presets::robot("ur5").unwrap()).unwrap();
        let q = [0.1, -0.7, 1.1, 0.3, -0.4, 0.9];
        let t = s.fk(&q).unwrap();
        assert_eq!(t, pose_to_rows(&fk::end_effector(&model, &q)).concat());
        let j = s.jacobian(&q).unwrap();
        let mut data = Data::new(&model);
        jacobian::jacob0(&model, &mut data, &q);
        assert_eq!((j.len(), j[6 + 2]), (36, data.jacob0[(1, 2)]));
        // M from RNE: column k of M is τ(q, 0, e_k) − τ(q, 0, 0) without gravity or friction is
        // checked in the core; here the API's layout: symmetric, row-major, n × n.
        let m = s.inertia(&q).unwrap();
        assert_eq!(m.len(), 36);
        assert_eq!(m[1], m[6]);
        let tau = s.rne(&q, &[0.0; 6], &[0.0; 6]).unwrap();
        let mut g = vec![0.0; 6];
        dynamics::gravload(&model, &mut data, &q, &mut g);
        for (a, b) in tau.iter().zip(&g) {
            assert!((a - b).abs() < 1e-9, "{tau:?} vs {g:?}");
        }
        // FK(IK(T)) = T.
        let r = s.ik(&t, None).unwrap();
        assert_eq!(r.status, IkStatus::Converged);
        let back = s.fk(&r.q).unwrap();
        for (a, b) in back.iter().zip(&t) {
            assert!((a - b).abs() < 1e-6);
        }
        // Bad input is named.
        assert_eq!(
            s.fk(&q[..5]).unwrap_err(),
            "q has 5 values; the robot has 6 joints"
        );
        assert_eq!(
            s.rne(&q, &[0.0, f64::NAN, 0.0, 0.0, 0.0, 0.0], &[0.0; 6])
                .unwrap_err(),
            "qd[1] is not a finite number"
        );
        let mut skew = t.clone();
        skew[0] = 3.0;
        assert!(s
            .ik(&skew, None)
            .unwrap_err()
            .contains("not a rigid transform"));
        assert!(s.ik(&t[..12], None).unwrap_err().contains("16"));
        assert!(s.plan().unwrap_err().contains("no \"trajectory\""));
    }
}
