//! The 3D view's pointer gestures as a plain state machine, with no browser or GPU in it: what a
//! press starts (a drag of the tool handle, of an object, an orbit or a pan, a pinch with two
//! touches), what each move asks the view to do, and what a release ends in (an Undo step, a
//! placed object, a pick). The viewport finds what lies under the pointer and carries out the
//! answers; [`crate::handle`] and [`crate::grab`] do the geometry.

use linklab_kin::Pose;

/// A pointer position on the canvas (css px).
pub type CssPoint = (f64, f64);

/// Pointer travel (px) below which a press-release is a click (picking), not a drag.
pub const CLICK_SLOP_PX: f64 = 4.0;

/// An object taken hold of by a press.
#[derive(Clone, Debug, PartialEq)]
pub struct HeldObject {
    /// Its index in the design's objects.
    pub object: usize,
    /// The point grabbed on it (world, m).
    pub anchor: [f32; 3],
    /// Its pose when the press came (world).
    pub start: Pose,
    /// The objects' poses before the drag (a program run's, or `None`: the design's).
    pub poses_before: Option<Vec<Pose>>,
    /// Its centre now (world, m), once the pointer has moved.
    pub center: Option<[f64; 3]>,
}

/// What lies under a press, as the viewport found it (the handle before objects before the
/// camera).
#[derive(Clone, Debug, PartialEq)]
pub enum Target {
    /// The tool handle: the tool pose (world) and the joint values at the press.
    Handle { t_world_tool: Pose, q: Vec<f64> },
    /// An object with nothing in front of it.
    Object(HeldObject),
    /// Nothing to take: the press moves the camera.
    Nothing,
}

/// A press as the browser reports it.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Press {
    pub at: CssPoint,
    /// The view under the pointer.
    pub view: usize,
    /// `0` the main button, `2` the secondary.
    pub button: i16,
    pub shift: bool,
}

/// What is going on between a press and its release.
#[derive(Clone, Debug, Default, PartialEq)]
pub enum Gesture {
    #[default]
    Idle,
    /// Dragging the tool handle.
    Handle {
        t_world_tool: Pose,
        q_before: Vec<f64>,
        press: CssPoint,
        view: usize,
    },
    /// Dragging an object.
    Object {
        held: HeldObject,
        press: CssPoint,
        view: usize,
    },
    /// Orbiting (or panning) a view.
    Camera {
        press: CssPoint,
        last: CssPoint,
        pan: bool,
        view: usize,
    },
}

/// What a pointer move asks of the view.
#[derive(Clone, Debug, PartialEq)]
pub enum Motion {
    /// Nothing (no gesture, or the other finger of a pinch is awaited).
    None,
    /// Solve IK for the tool dragged from `t_world_tool` (at `press`) to the pointer `at`, in
    /// `view`.
    Handle {
        t_world_tool: Pose,
        press: CssPoint,
        at: CssPoint,
        view: usize,
    },
    /// Move object `object` grabbed at `anchor` (starting at `start`) under the pointer `at`.
    Object {
        object: usize,
        anchor: [f32; 3],
        start: Pose,
        at: CssPoint,
        view: usize,
    },
    /// Orbit view `view` by the pointer's travel since the last move (px).
    Orbit { dx: f32, dy: f32, view: usize },
    /// Pan view `view` by the pointer's travel since the last move (px).
    Pan { dx: f32, dy: f32, view: usize },
    /// Zoom by `factor` (> 1: closer) towards `center` (css px): two fingers spread.
    Pinch { factor: f32, center: CssPoint },
}

/// What a release ends in.
#[derive(Clone, Debug, PartialEq)]
pub enum Release {
    Nothing,
    /// The handle let go: the joint values before the drag make its Undo step.
    Handle {
        q_before: Vec<f64>,
    },
    /// An object put down with its centre at `center` (world, m): one Undo step.
    Placed {
        object: usize,
        center: [f64; 3],
        start: Pose,
    },
    /// An object pressed and let go without a drag: its poses go back to `poses_before`.
    Unmoved {
        poses_before: Option<Vec<Pose>>,
    },
    /// A click (no drag) at `at` in `view`: pick what is there.
    Click {
        at: CssPoint,
        view: usize,
    },
}

/// The gesture and the touch pointers down (for a pinch).
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Gestures {
    pub now: Gesture,
    /// Touch pointers down: (id, x, y) css px.
    touches: Vec<(i32, f64, f64)>,
}

fn distance(a: CssPoint, b: CssPoint) -> f64 {
    ((a.0 - b.0).powi(2) + (a.1 - b.1).powi(2)).sqrt()
}

impl Gestures {
    /// A press on `target`; `touch` is the pointer id when it is a touch.
    pub fn press(&mut self, p: Press, touch: Option<i32>, target: Target) {
        if let Some(id) = touch {
            self.touches.push((id, p.at.0, p.at.1));
        }
        self.now = match target {
            Target::Handle { t_world_tool, q } if p.button == 0 => Gesture::Handle {
                t_world_tool,
                q_before: q,
                press: p.at,
                view: p.view,
            },
            Target::Object(held) if p.button == 0 && !p.shift => Gesture::Object {
                held,
                press: p.at,
                view: p.view,
            },
            _ => Gesture::Camera {
                press: p.at,
                last: p.at,
                pan: p.button == 2 || p.shift,
                view: p.view,
            },
        };
    }

    /// Whether a press on the tool handle or an object is in progress (they take the pointer).
    pub fn takes_hold(&self) -> bool {
        matches!(self.now, Gesture::Handle { .. } | Gesture::Object { .. })
    }

    /// The pointer moved to `at`; `touch` is its id when it is a touch.
    pub fn moved(&mut self, at: CssPoint, touch: Option<i32>) -> Motion {
        match &mut self.now {
            Gesture::Handle {
                t_world_tool,
                press,
                view,
                ..
            } => {
                return Motion::Handle {
                    t_world_tool: *t_world_tool,
                    press: *press,
                    at,
                    view: *view,
                }
            }
            Gesture::Object { held, view, .. } => {
                return Motion::Object {
                    object: held.object,
                    anchor: held.anchor,
                    start: held.start,
                    at,
                    view: *view,
                }
            }
            _ => {}
        }
        if let (Some(id), 2) = (touch, self.touches.len()) {
            let spread = |t: &[(i32, f64, f64)]| distance((t[0].1, t[0].2), (t[1].1, t[1].2));
            let before = spread(&self.touches);
            if let Some(t) = self.touches.iter_mut().find(|t| t.0 == id) {
                *t = (id, at.0, at.1);
            }
            let after = spread(&self.touches);
            // A pinch replaces the one-finger orbit that its first touch began.
            self.now = Gesture::Idle;
            if before > 1.0 && after > 1.0 {
                let t = &self.touches;
                return Motion::Pinch {
                    factor: (after / before) as f32,
                    center: (0.5 * (t[0].1 + t[1].1), 0.5 * (t[0].2 + t[1].2)),
                };
            }
            return Motion::None;
        }
        match &mut self.now {
            Gesture::Camera {
                last, pan, view, ..
            } => {
                let (dx, dy) = ((at.0 - last.0) as f32, (at.1 - last.1) as f32);
                *last = at;
                if *pan {
                    Motion::Pan {
                        dx,
                        dy,
                        view: *view,
                    }
                } else {
                    Motion::Orbit {
                        dx,
                        dy,
                        view: *view,
                    }
                }
            }
            _ => Motion::None,
        }
    }

    /// The object being dragged has its centre at `center` now (world, m).
    pub fn object_at(&mut self, center: [f64; 3]) {
        if let Gesture::Object { held, .. } = &mut self.now {
            held.center = Some(center);
        }
    }

    /// The pointer `touch` (when a touch) was released at `at`.
    pub fn release(&mut self, at: CssPoint, touch: Option<i32>) -> Release {
        if let Some(id) = touch {
            self.touches.retain(|t| t.0 != id);
        }
        match std::mem::take(&mut self.now) {
            Gesture::Idle => Release::Nothing,
            Gesture::Handle { q_before, .. } => Release::Handle { q_before },
            Gesture::Object { held, press, .. } => {
                match held.center.filter(|_| distance(at, press) >= CLICK_SLOP_PX) {
                    Some(center) => Release::Placed {
                        object: held.object,
                        center,
                        start: held.start,
                    },
                    None => Release::Unmoved {
                        poses_before: held.poses_before,
                    },
                }
            }
            Gesture::Camera { press, view, .. } if distance(at, press) < CLICK_SLOP_PX => {
                Release::Click { at, view }
            }
            Gesture::Camera { .. } => Release::Nothing,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn press(at: CssPoint) -> Press {
        Press {
            at,
            view: 0,
            button: 0,
            shift: false,
        }
    }

    fn held(object: usize) -> HeldObject {
        HeldObject {
            object,
            anchor: [0.1, 0.2, 0.3],
            start: Pose::translation(0.1, 0.2, 0.3),
            poses_before: None,
            center: None,
        }
    }

    #[test]
    fn a_drag_of_the_handle_asks_for_ik_each_move_and_its_release_is_one_undo_step() {
        let mut g = Gestures::default();
        let tool = Pose::translation(0.4, 0.0, 0.5);
        let target = Target::Handle {
            t_world_tool: tool,
            q: vec![0.1, 0.2],
        };
        g.press(press((10.0, 10.0)), None, target);
        assert!(g.takes_hold());
        for k in 1..4 {
            let at = (10.0 + k as f64, 12.0);
            assert_eq!(
                g.moved(at, None),
                Motion::Handle {
                    t_world_tool: tool,
                    press: (10.0, 10.0),
                    at,
                    view: 0
                }
            );
        }
        assert_eq!(
            g.release((13.0, 12.0), None),
            Release::Handle {
                q_before: vec![0.1, 0.2]
            }
        );
        assert_eq!(g.now, Gesture::Idle);
        assert_eq!(g.moved((20.0, 20.0), None), Motion::None);
        assert_eq!(g.release((20.0, 20.0), None), Release::Nothing);
    }

    #[test]
    fn the_secondary_button_on_the_handle_pans_instead() {
        let mut g = Gestures::default();
        let target = Target::Handle {
            t_world_tool: Pose::identity(),
            q: vec![],
        };
        g.press(
            Press {
                button: 2,
                ..press((0.0, 0.0))
            },
            None,
            target,
        );
        assert_eq!(
            g.moved((3.0, -2.0), None),
            Motion::Pan {
                dx: 3.0,
                dy: -2.0,
                view: 0
            }
        );
    }

    #[test]
    fn an_object_dragged_is_placed_and_one_only_pressed_goes_back() {
        let mut g = Gestures::default();
        g.press(press((50.0, 50.0)), None, Target::Object(held(3)));
        assert!(matches!(
            g.moved((60.0, 50.0), None),
            Motion::Object { object: 3, .. }
        ));
        g.object_at([0.5, 0.0, 0.1]);
        assert_eq!(
            g.release((60.0, 50.0), None),
            Release::Placed {
                object: 3,
                center: [0.5, 0.0, 0.1],
                start: Pose::translation(0.1, 0.2, 0.3)
            }
        );
        // Within the click slop: nothing placed, the poses as before.
        let mut before = held(1);
        before.poses_before = Some(vec![Pose::identity()]);
        g.press(press((50.0, 50.0)), None, Target::Object(before));
        g.moved((51.0, 50.0), None);
        g.object_at([0.5, 0.0, 0.1]);
        assert_eq!(
            g.release((51.0, 50.0), None),
            Release::Unmoved {
                poses_before: Some(vec![Pose::identity()])
            }
        );
        // Shift on an object moves the camera.
        g.press(
            Press {
                shift: true,
                ..press((0.0, 0.0))
            },
            None,
            Target::Object(held(0)),
        );
        assert!(matches!(g.moved((1.0, 0.0), None), Motion::Pan { .. }));
    }

    #[test]
    fn a_press_on_nothing_orbits_by_each_moves_travel_and_a_short_one_is_a_click() {
        let mut g = Gestures::default();
        g.press(press((100.0, 100.0)), None, Target::Nothing);
        assert!(!g.takes_hold());
        assert_eq!(
            g.moved((110.0, 95.0), None),
            Motion::Orbit {
                dx: 10.0,
                dy: -5.0,
                view: 0
            }
        );
        assert_eq!(
            g.moved((112.0, 95.0), None),
            Motion::Orbit {
                dx: 2.0,
                dy: 0.0,
                view: 0
            }
        );
        assert_eq!(g.release((112.0, 95.0), None), Release::Nothing);
        g.press(
            Press {
                view: 2,
                ..press((100.0, 100.0))
            },
            None,
            Target::Nothing,
        );
        assert_eq!(
            g.release((102.0, 101.0), None),
            Release::Click {
                at: (102.0, 101.0),
                view: 2
            }
        );
    }

    #[test]
    fn two_fingers_spreading_zoom_in_towards_the_point_between_them() {
        let mut g = Gestures::default();
        g.press(press((100.0, 100.0)), Some(1), Target::Nothing);
        g.press(press((200.0, 100.0)), Some(2), Target::Nothing);
        match g.moved((250.0, 100.0), Some(2)) {
            Motion::Pinch { factor, center } => {
                assert!((factor - 1.5).abs() < 1e-6, "{factor}");
                assert_eq!(center, (175.0, 100.0));
            }
            m => panic!("{m:?}"),
        }
        // One finger up: the other no longer pinches.
        g.release((250.0, 100.0), Some(2));
        assert_eq!(g.moved((120.0, 100.0), Some(1)), Motion::None);
    }
}
