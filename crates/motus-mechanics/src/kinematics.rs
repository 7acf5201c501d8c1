//! Kinematics: the velocity and acceleration of a particle whose coordinates are free or fixed
//! to expressions, in a frame that may turn and whose origin may accelerate.
//!
//! With `x` the position relative to the frame, `v_rel` and `a_rel` its rates seen in the frame,
//! `ω` the frame's angular velocity and `a_O` its origin's acceleration (both on the frame's
//! `i, j, k`), the absolute acceleration is (cf. (5.102))
//!
//! `a = a_rel + 2ω×v_rel + ω×(ω×x) + ω̇×x + a_O`,
//!
//! and the model may keep only some of the fictitious terms (the Earth equations
//! (6.109)–(6.111) keep Coriolis only, gravity being the apparent weight).

use motus_expr::{DiffError, Expr, Normalizer, Symbol, TimeDerivative};

use crate::system::{Geometry, SystemKind, geometry};
use crate::{MechanicsError, Vector};

/// A coordinate: free (an unknown function of time) or fixed to an expression of `t`, the
/// parameters and the free coordinates (a constraint).
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum Coordinate {
    Free,
    Fixed(Expr),
}

/// Where a particle is: its coordinate system and each coordinate free or fixed.
#[derive(Clone, Debug)]
pub struct Placement {
    pub system: SystemKind,
    /// One entry per coordinate of the system, in its order.
    pub coordinates: Vec<(Symbol, Coordinate)>,
    /// Intrinsic: the path `r(s)` on `i, j, k`, `s` the arc length.
    pub path: Option<Vector>,
    /// Intrinsic without a path: the curvature `kappa(s, t)`.
    pub curvature: Option<Expr>,
}

impl Placement {
    /// Every coordinate of `system` free.
    pub fn free(system: SystemKind) -> Placement {
        Placement {
            system,
            coordinates: system
                .coordinate_names()
                .iter()
                .map(|n| (Symbol::new(n), Coordinate::Free))
                .collect(),
            path: None,
            curvature: None,
        }
    }

    /// Fix coordinate `name` to `value`.
    pub fn fix(mut self, name: &str, value: Expr) -> Placement {
        for (s, c) in &mut self.coordinates {
            if s.name() == name {
                *c = Coordinate::Fixed(value.clone());
            }
        }
        self
    }

    /// The free coordinates, in the system's order.
    pub fn free_coordinates(&self) -> Vec<Symbol> {
        self.coordinates.iter().filter(|(_, c)| *c == Coordinate::Free).map(|(s, _)| *s).collect()
    }

    /// The value of each coordinate: its symbol when free, its expression when fixed.
    fn values(&self) -> Vec<Expr> {
        self.coordinates
            .iter()
            .map(|(s, c)| match c {
                Coordinate::Free => Expr::sym(*s),
                Coordinate::Fixed(e) => e.clone(),
            })
            .collect()
    }
}

/// Which fictitious terms of a moving frame are kept.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Fictitious {
    /// `2ω×v_rel`
    pub coriolis: bool,
    /// `ω×(ω×x)`
    pub centripetal: bool,
    /// `ω̇×x`
    pub euler: bool,
    /// `a_O`
    pub translation: bool,
}

impl Fictitious {
    pub const ALL: Fictitious =
        Fictitious { coriolis: true, centripetal: true, euler: true, translation: true };
}

impl Default for Fictitious {
    fn default() -> Fictitious {
        Fictitious::ALL
    }
}

/// The frame the coordinates are measured in.
#[derive(Clone, Debug)]
pub struct Frame {
    /// `ω(t)` on the frame's own `i, j, k`.
    pub angular_velocity: Vector,
    /// `a_O(t)`.
    pub origin_acceleration: Vector,
    pub keep: Fictitious,
}

impl Default for Frame {
    /// An inertial frame.
    fn default() -> Frame {
        Frame { angular_velocity: Vector::zero(), origin_acceleration: Vector::zero(), keep: Fictitious::ALL }
    }
}

impl Frame {
    pub fn is_inertial(&self) -> bool {
        self.angular_velocity.is_zero() && self.origin_acceleration.is_zero()
    }
}

/// The kinematics of a particle.
#[derive(Clone, Debug)]
pub struct Kinematics {
    pub system: SystemKind,
    pub free: Vec<Symbol>,
    /// Position relative to the frame on `i, j, k` (absent for intrinsic coordinates without a
    /// path).
    pub position: Option<Vector>,
    /// Velocity relative to the frame on `i, j, k` (same).
    pub velocity: Option<Vector>,
    /// The unit basis on `i, j, k` (same).
    pub basis: Option<[Vector; 3]>,
    /// Velocity components on the system's basis.
    pub velocity_components: [Expr; 3],
    /// The acceleration that balances the force per unit mass, components on the system's
    /// basis: the relative acceleration plus the kept fictitious terms, in normal form.
    pub acceleration: [Expr; 3],
    /// The relative acceleration alone, components on the system's basis.
    pub relative_acceleration: [Expr; 3],
}

fn diff_err(e: DiffError) -> MechanicsError {
    MechanicsError::Differentiation(e.to_string())
}

/// The kinematics of a particle placed by `placement` in `frame`; `time` is the time symbol.
pub fn kinematics(
    placement: &Placement,
    frame: &Frame,
    time: Symbol,
    normalizer: &mut Normalizer<'_>,
) -> Result<Kinematics, MechanicsError> {
    let free = placement.free_coordinates();
    let td = TimeDerivative { time, coordinates: &free };
    let dt = |e: &Expr| e.time_derivative(&td).map_err(diff_err);
    let q = placement.values();
    let s = placement.coordinates[0].0;
    let mut norm = |e: &Expr| normalizer.normal_expr(e);
    match geometry(placement.system, &q, placement.path.as_ref(), placement.curvature.as_ref(), s) {
        Geometry::Curvature { kappa } => {
            if !frame.is_inertial() {
                return Err(MechanicsError::FrameNeedsCartesian);
            }
            // (6.3): a = s'' e_t + kappa s'^2 e_n
            let s_dot = dt(&q[0])?;
            let s_ddot = dt(&s_dot)?;
            let a = [norm(&s_ddot), norm(&(&kappa * &Expr::powi(s_dot.clone(), 2))), Expr::zero()];
            Ok(Kinematics {
                system: placement.system,
                free,
                position: None,
                velocity: None,
                basis: None,
                velocity_components: [norm(&s_dot), Expr::zero(), Expr::zero()],
                acceleration: a.clone(),
                relative_acceleration: a,
            })
        }
        Geometry::Frame { position, basis } => {
            let velocity = position.try_map(dt)?;
            let a_rel = velocity.try_map(dt)?;
            let w = &frame.angular_velocity;
            let mut a = a_rel.clone();
            if !w.is_zero() {
                if frame.keep.coriolis {
                    a = a.add(&w.cross(&velocity).scale(&Expr::int(2)));
                }
                if frame.keep.centripetal {
                    a = a.add(&w.cross(&w.cross(&position)));
                }
                if frame.keep.euler {
                    let w_dot = w.try_map(dt)?;
                    a = a.add(&w_dot.cross(&position));
                }
            }
            if frame.keep.translation {
                a = a.add(&frame.origin_acceleration);
            }
            let project = |v: &Vector, norm: &mut dyn FnMut(&Expr) -> Expr| {
                [norm(&v.dot(&basis[0])), norm(&v.dot(&basis[1])), norm(&v.dot(&basis[2]))]
            };
            let velocity_components = project(&velocity, &mut norm);
            let acceleration = project(&a, &mut norm);
            let relative_acceleration = project(&a_rel, &mut norm);
            Ok(Kinematics {
                system: placement.system,
                free,
                position: Some(position),
                velocity: Some(velocity),
                basis: Some(basis),
                velocity_components,
                acceleration,
                relative_acceleration,
            })
        }
    }
}
