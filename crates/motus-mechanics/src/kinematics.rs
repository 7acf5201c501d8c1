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
//!
//! A particle placed relative to another (`origin`, a double pendulum's second bob about the
//! first) has `x = x_origin + x_own`, so `v_rel` and `a_rel` add the origin's; the fictitious
//! terms are then those of the whole `x` and `v_rel` ([`kinematics_of_particles`]).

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
    /// The particle (by name) whose position the coordinates are measured from; `None`: the
    /// frame's origin.
    pub origin: Option<String>,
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
            origin: None,
        }
    }

    /// Measure the coordinates from particle `name`'s position.
    pub fn relative_to(mut self, name: &str) -> Placement {
        self.origin = Some(name.to_owned());
        self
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

/// The frame the coordinates are measured in, and the frames it moves in (`parent`,
/// [`crate::frames`]).
#[derive(Clone, Debug)]
pub struct Frame {
    /// `ω(t)` on the frame's own `i, j, k`, relative to the parent (inertial when none).
    pub angular_velocity: Vector,
    /// `a_O(t)` on the frame's own `i, j, k`; for a frame with a parent, on the parent's
    /// `i, j, k` and a polynomial in `t` (frames.rs).
    pub origin_acceleration: Vector,
    /// The frame's own terms kept.
    pub keep: Fictitious,
    /// The name of a `[frames.NAME]` frame; `None` for the one `[frame]`.
    pub name: Option<String>,
    /// The frame this one moves in; `None`: an inertial frame.
    pub parent: Option<Box<Frame>>,
    /// The origin's velocity relative to the parent, on the parent's `i, j, k` (the origin is
    /// the parent's at `t = 0`): constant for a root, a polynomial in `t` within another.
    pub origin_velocity: Vector,
    /// The frame's axes at `t = 0` on the parent's (the columns of a constant rotation);
    /// `None`: the parent's axes. The axes then turn with `angular_velocity`.
    pub orientation: Option<[Vector; 3]>,
}

impl Default for Frame {
    /// An inertial frame.
    fn default() -> Frame {
        Frame {
            angular_velocity: Vector::zero(),
            origin_acceleration: Vector::zero(),
            keep: Fictitious::ALL,
            name: None,
            parent: None,
            origin_velocity: Vector::zero(),
            orientation: None,
        }
    }
}

impl Frame {
    pub fn is_inertial(&self) -> bool {
        self.angular_velocity.is_zero()
            && self.origin_acceleration.is_zero()
            && self.parent.as_ref().is_none_or(|p| p.is_inertial())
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
    /// The relative acceleration on `i, j, k` (same absence as `position`), for the particles
    /// placed relative to this one.
    pub relative_acceleration_vector: Option<Vector>,
    /// Each frame's fictitious terms on `i, j, k` (`(frame, term, vector, kept)`), for a
    /// `[frames]` frame only (the trace); empty otherwise.
    pub frame_terms: Vec<(String, &'static str, Vector, bool)>,
    /// Each frame's own `i, j, k` on this frame's, by frame name (a frame within others
    /// only): the vectors `i_NAME`, `j_NAME`, `k_NAME` of the forces.
    pub frame_axes: Vec<(String, [Vector; 3])>,
}

fn diff_err(e: DiffError) -> MechanicsError {
    MechanicsError::Differentiation(e.to_string())
}

/// The kinematics of a particle placed by `placement` in `frame`; `time` is the time symbol.
/// A placement with an `origin` needs [`kinematics_of_particles`] (the origin's kinematics).
pub fn kinematics(
    placement: &Placement,
    frame: &Frame,
    time: Symbol,
    normalizer: &mut Normalizer<'_>,
) -> Result<Kinematics, MechanicsError> {
    if let Some(origin) = &placement.origin {
        return Err(MechanicsError::Origin(format!(
            "the origin `{origin}` is another particle: derive the particles together"
        )));
    }
    kinematics_from(placement, None, frame, time, normalizer)
}

/// The kinematics of every particle (name and placement, in order), each placed relative to
/// the frame's origin or to another particle's position (`Placement::origin`), in the order of
/// the particles; a particle's origin is worked out first, whatever the order (chains of any
/// length). An origin that is not a particle of the list, a cycle, or an origin without a
/// position on `i, j, k` (intrinsic coordinates with only the curvature) is an error.
pub fn kinematics_of_particles(
    particles: &[(&str, &Placement)],
    frame: &Frame,
    time: Symbol,
    normalizer: &mut Normalizer<'_>,
) -> Result<Vec<Kinematics>, MechanicsError> {
    let index = |name: &str| particles.iter().position(|(n, _)| *n == name);
    let mut origins = Vec::with_capacity(particles.len());
    for (name, p) in particles {
        origins.push(match &p.origin {
            None => None,
            Some(o) => Some(index(o).ok_or_else(|| {
                MechanicsError::Origin(format!("the origin `{o}` of particle `{name}` is not a particle"))
            })?),
        });
    }
    let mut done: Vec<Option<Kinematics>> = vec![None; particles.len()];
    // every round places at least one particle whose origin is placed; a round that places
    // none leaves a cycle
    let mut left = particles.len();
    while left > 0 {
        let before = left;
        for i in 0..particles.len() {
            if done[i].is_some() {
                continue;
            }
            let origin = match origins[i] {
                None => None,
                Some(o) => match &done[o] {
                    None => continue,
                    Some(k) => Some(k),
                },
            };
            let k =
                kinematics_from(particles[i].1, origin, frame, time, normalizer).map_err(|e| match e {
                    MechanicsError::Origin(why) => {
                        MechanicsError::Origin(format!("particle `{}`: {why}", particles[i].0))
                    }
                    e => e,
                })?;
            done[i] = Some(k);
            left -= 1;
        }
        if left == before {
            let mut at = done.iter().position(Option::is_none).expect("a particle left");
            let mut seen = Vec::new();
            while !seen.contains(&at) {
                seen.push(at);
                at = origins[at].expect("a particle left has an origin");
            }
            let start = seen.iter().position(|s| *s == at).expect("in the cycle");
            let mut cycle: Vec<&str> = seen[start..].iter().map(|i| particles[*i].0).collect();
            cycle.push(particles[at].0);
            return Err(MechanicsError::Origin(format!("the origins make a cycle: {}", cycle.join(" -> "))));
        }
    }
    Ok(done.into_iter().map(|k| k.expect("placed")).collect())
}

/// A particle's own velocity and acceleration on `i, j, k` in an inertial frame: what
/// [`kinematics_of_particles`] adds to its origin's velocity and relative acceleration (all of
/// them for a particle without an origin), without the projections on its basis and their
/// normal forms. `None` without a position on `i, j, k` (intrinsic coordinates with only the
/// curvature).
pub(crate) fn own_motion(
    placement: &Placement,
    time: Symbol,
) -> Result<Option<(Vector, Vector)>, MechanicsError> {
    let free = placement.free_coordinates();
    let td = TimeDerivative { time, coordinates: &free };
    let dt = |e: &Expr| e.time_derivative(&td).map_err(diff_err);
    let q = placement.values();
    let s = placement.coordinates[0].0;
    match geometry(placement.system, &q, placement.path.as_ref(), placement.curvature.as_ref(), s) {
        Geometry::Curvature { .. } => Ok(None),
        Geometry::Frame { position, .. } => {
            let velocity = position.try_map(dt)?;
            let acceleration = velocity.try_map(dt)?;
            Ok(Some((velocity, acceleration)))
        }
    }
}

/// The kinematics of one particle, relative to `origin`'s position when given.
fn kinematics_from(
    placement: &Placement,
    origin: Option<&Kinematics>,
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
    let geometry = geometry(placement.system, &q, placement.path.as_ref(), placement.curvature.as_ref(), s);
    // the origin's position, velocity and relative acceleration on i, j, k
    let from = match origin {
        None => None,
        Some(o) => match (&o.position, &o.velocity, &o.relative_acceleration_vector) {
            (Some(x), Some(v), Some(a)) if matches!(geometry, Geometry::Frame { .. }) => Some((x, v, a)),
            _ => {
                return Err(MechanicsError::Origin(
                    "a particle placed relative to another needs both positions on i, j, k (intrinsic coordinates with a path, or another system)".into(),
                ));
            }
        },
    };
    match geometry {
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
                relative_acceleration_vector: None,
                frame_terms: Vec::new(),
                frame_axes: Vec::new(),
            })
        }
        Geometry::Frame { position, basis } => {
            let own_velocity = position.try_map(dt)?;
            let own_acceleration = own_velocity.try_map(dt)?;
            let (position, velocity, a_rel) = match from {
                None => (position, own_velocity, own_acceleration),
                Some((x, v, a)) => (x.add(&position), v.add(&own_velocity), a.add(&own_acceleration)),
            };
            let w = &frame.angular_velocity;
            let mut a = a_rel.clone();
            let (mut chained, mut frame_axes) = (Vec::new(), Vec::new());
            let named = frame.parent.is_some() || frame.name.is_some();
            if named {
                // frames within frames (frames.rs); the one-frame case below is unchanged
                let levels = crate::frames::frame_levels(frame, time)?;
                let (composed, terms) = crate::frames::compose(&levels, &position, &velocity, &a_rel);
                a = composed;
                chained = terms;
                frame_axes = levels.into_iter().map(|l| (l.name, l.axes)).collect();
            } else if !w.is_zero() {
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
            if frame.keep.translation && !named {
                a = a.add(&frame.origin_acceleration);
            }
            let project = |v: &Vector, norm: &mut dyn FnMut(&Expr) -> Expr| {
                [norm(&v.dot(&basis[0])), norm(&v.dot(&basis[1])), norm(&v.dot(&basis[2]))]
            };
            let velocity_components = project(&velocity, &mut norm);
            let acceleration = project(&a, &mut norm);
            let relative_acceleration = project(&a_rel, &mut norm);
            // (on i, j, k, not normalised: only the trace projects them, dropped terms too)
            let frame_terms = chained
                .into_iter()
                .flat_map(|f| f.terms.into_iter().map(move |(n, t, kept)| (f.frame.clone(), n, t, kept)))
                .collect();
            Ok(Kinematics {
                system: placement.system,
                free,
                position: Some(position),
                velocity: Some(velocity),
                basis: Some(basis),
                velocity_components,
                acceleration,
                relative_acceleration,
                relative_acceleration_vector: Some(a_rel),
                frame_terms,
                frame_axes,
            })
        }
    }
}
