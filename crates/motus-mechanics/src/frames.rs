//! Frames within frames (`[frames.NAME]` with `parent`): the composition of accelerations
//! through a chain of moving frames, each frame's fictitious terms kept or dropped by its own
//! choice.
//!
//! Frame `F_k` moves in its parent `F_(k-1)` (the root's parent is inertial) with angular
//! velocity `ω_k` (written on `F_k`'s own axes; constant for a frame with a parent, whose axes
//! then turn with it: `R_k(t) = R0_k · Rot(ω_k/|ω_k|, |ω_k| t)`, `R0_k` its constant
//! orientation at `t = 0`) and its origin moving at the constant velocity `V_k` of the parent's
//! axes (origin at the parent's at `t = 0`), or, for the root only, accelerating at `a_O`.
//! A point at `x`, with velocity `v` and acceleration `a` relative to `F_k`, has relative to
//! the parent (the transport theorem, (5.102), applied once per frame, exact)
//!
//! `x' = O_k + x`, `v' = V_k + v + ω_k×x`,
//! `a' = a + [a_O] + [2ω_k×v] + [ω_k×(ω_k×x)] + [ω̇_k×x]`,
//!
//! and the bracketed terms are frame `k`'s (translation, Coriolis, centripetal, Euler), each
//! kept or dropped by `k`'s `fictitious` choice. Composed from the innermost frame outwards,
//! the cross terms come out of the outer frame's terms applied to the inner frame's transport:
//! the Earth's Coriolis term `2Ω×(v + ω×x)` holds `2Ω×(ω×x)`, and the identity
//! `(Ω + ω)×((Ω + ω)×x) + (Ω̇ + ω̇ + Ω×ω)×x = Ω×(Ω×x) + ω×(ω×x) + 2Ω×(ω×x) + Ω̇×x + ω̇×x`
//! (Jacobi) is why nothing else is needed. Every vector is carried on the innermost frame's
//! axes, those the coordinates are measured on.

use motus_expr::{Expr, Symbol, TimeDerivative};

use crate::kinematics::{Fictitious, Frame};
use crate::{MechanicsError, Vector};

/// One frame of a chain, its vectors on the innermost frame's axes at time `t`.
#[derive(Clone, Debug)]
pub struct FrameLevel {
    /// The frame's name (`frame` for the one `[frame]`).
    pub name: String,
    pub keep: Fictitious,
    /// `ω_k`, relative to the parent.
    pub angular_velocity: Vector,
    /// `ω̇_k`, its rate (the same seen from the frame and from its parent).
    pub angular_acceleration: Vector,
    /// `a_O` (the root frame only).
    pub origin_acceleration: Vector,
    /// The origin's velocity relative to the parent.
    pub origin_velocity: Vector,
    /// The origin's position relative to the parent's origin.
    pub origin_position: Vector,
    /// The frame's own `i, j, k`.
    pub axes: [Vector; 3],
}

/// Each fictitious term of one frame, for the trace.
#[derive(Clone, Debug)]
pub struct FrameTerms {
    pub frame: String,
    /// `(term name, vector on the innermost axes, kept)`, in the order translation, Coriolis,
    /// centripetal, Euler; only the nonzero ones.
    pub terms: Vec<(&'static str, Vector, bool)>,
}

/// `m` applied to `u`: `m` given by its columns.
fn apply(columns: &[Vector; 3], u: &Vector) -> Vector {
    columns[0].scale(&u.0[0]).add(&columns[1].scale(&u.0[1])).add(&columns[2].scale(&u.0[2]))
}

/// The rotation by `θ = |ω| t` about `ω` (a constant vector), by its columns (Rodrigues; an
/// axis-aligned `ω = c e_a` turns by `c t` about `e_a`, without a root).
fn turning(w: &Vector, time: Symbol) -> [Vector; 3] {
    let t = Expr::sym(time);
    let nonzero: Vec<usize> = (0..3).filter(|a| !w.0[*a].is_zero()).collect();
    if nonzero.is_empty() {
        return [Vector::unit(0), Vector::unit(1), Vector::unit(2)];
    }
    if let [a] = nonzero[..] {
        let angle = &w.0[a] * &t;
        let (c, s) = (Expr::cos(angle.clone()), Expr::sin(angle));
        let (b, d) = ((a + 1) % 3, (a + 2) % 3);
        let mut columns = [Vector::zero(), Vector::zero(), Vector::zero()];
        columns[a] = Vector::unit(a);
        // e_b -> cos e_b + sin e_d, e_d -> -sin e_b + cos e_d (right-handed about e_a)
        columns[b].0[b] = c.clone();
        columns[b].0[d] = s.clone();
        columns[d].0[b] = -&s;
        columns[d].0[d] = c;
        return columns;
    }
    let norm = w.norm();
    let angle = &norm * &t;
    let (c, s) = (Expr::cos(angle.clone()), Expr::sin(angle));
    let rotate = |u: Vector| {
        u.scale(&c)
            .add(&w.cross(&u).scale(&(&s / &norm)))
            .add(&w.scale(&(&w.dot(&u) * &((Expr::one() - &c) / Expr::powi(norm.clone(), 2)))))
    };
    [rotate(Vector::unit(0)), rotate(Vector::unit(1)), rotate(Vector::unit(2))]
}

/// The constant rotation by `angle` about `axis` (any nonzero vector), by its columns.
pub fn rotation(axis: &Vector, angle: &Expr) -> [Vector; 3] {
    let norm = axis.norm();
    let n = axis.scale(&Expr::powi(norm, -1));
    let (c, s) = (Expr::cos(angle.clone()), Expr::sin(angle.clone()));
    let rotate = |u: Vector| {
        u.scale(&c).add(&n.cross(&u).scale(&s)).add(&n.scale(&(&n.dot(&u) * &(Expr::one() - &c))))
    };
    [rotate(Vector::unit(0)), rotate(Vector::unit(1)), rotate(Vector::unit(2))]
}

/// The frames from `frame` (the innermost, level 0) out to the root, their vectors on
/// `frame`'s axes. A frame with a parent must turn at a constant rate and have no
/// `origin_acceleration` (its origin's position in the parent would be unknown); its origin
/// velocity must be constant.
pub fn frame_levels(frame: &Frame, time: Symbol) -> Result<Vec<FrameLevel>, MechanicsError> {
    let td = TimeDerivative { time, coordinates: &[] };
    let dt = |e: &Expr| e.time_derivative(&td).map_err(|e| MechanicsError::Differentiation(e.to_string()));
    let t = Expr::sym(time);
    let mut levels = Vec::new();
    // the current frame's own axes on the innermost axes
    let mut to_leaf = [Vector::unit(0), Vector::unit(1), Vector::unit(2)];
    let mut at = Some(frame);
    while let Some(f) = at {
        let name = f.name.clone().unwrap_or_else(|| "frame".into());
        let w = &f.angular_velocity;
        if f.parent.is_some() {
            if w.0.iter().any(|c| c.contains(time)) {
                return Err(MechanicsError::Frame(format!(
                    "frame `{name}` is within another: its angular velocity must be constant (its axes turn with it)"
                )));
            }
            if !f.origin_acceleration.is_zero() {
                return Err(MechanicsError::Frame(format!(
                    "frame `{name}` is within another: give its origin's `origin_velocity` (constant, on the parent's axes), not an `origin_acceleration`"
                )));
            }
        }
        if f.origin_velocity.0.iter().any(|c| c.contains(time)) {
            return Err(MechanicsError::Frame(format!(
                "the `origin_velocity` of frame `{name}` must be constant"
            )));
        }
        let w_dot = w.try_map(dt)?;
        // the parent's axes on the innermost axes: R_k = R0 · turning; the parent's axis j on
        // the frame's own axes is row j of R_k
        let r = match &f.orientation {
            Some(r0) => {
                let turn = turning(w, time);
                [apply(r0, &turn[0]), apply(r0, &turn[1]), apply(r0, &turn[2])]
            }
            None => turning(w, time),
        };
        let parent_axes: [Vector; 3] = std::array::from_fn(|j| {
            apply(&to_leaf, &Vector::new(r[0].0[j].clone(), r[1].0[j].clone(), r[2].0[j].clone()))
        });
        let on_parent = |u: &Vector| apply(&parent_axes, u);
        levels.push(FrameLevel {
            name,
            keep: f.keep,
            angular_velocity: apply(&to_leaf, w),
            angular_acceleration: apply(&to_leaf, &w_dot),
            origin_acceleration: apply(&to_leaf, &f.origin_acceleration),
            origin_velocity: on_parent(&f.origin_velocity),
            origin_position: on_parent(&f.origin_velocity.scale(&t)),
            axes: to_leaf.clone(),
        });
        to_leaf = parent_axes;
        at = f.parent.as_deref();
    }
    Ok(levels)
}

/// The absolute acceleration of a point at `x` with velocity `v` and acceleration `a_rel`
/// relative to the innermost of `levels` (all on its axes), with each frame's kept terms, and
/// each frame's terms for the trace.
pub fn compose(levels: &[FrameLevel], x: &Vector, v: &Vector, a_rel: &Vector) -> (Vector, Vec<FrameTerms>) {
    let (mut x, mut v, mut a) = (x.clone(), v.clone(), a_rel.clone());
    let mut all = Vec::with_capacity(levels.len());
    for level in levels {
        let w = &level.angular_velocity;
        let mut terms = Vec::new();
        let keep = level.keep;
        terms.push(("translation", level.origin_acceleration.clone(), keep.translation));
        if !w.is_zero() {
            terms.push(("coriolis", w.cross(&v).scale(&Expr::int(2)), keep.coriolis));
            terms.push(("centripetal", w.cross(&w.cross(&x)), keep.centripetal));
        }
        terms.push(("euler", level.angular_acceleration.cross(&x), keep.euler));
        terms.retain(|(_, t, _)| !t.is_zero());
        for (_, t, kept) in &terms {
            if *kept {
                a = a.add(t);
            }
        }
        v = level.origin_velocity.add(&v).add(&w.cross(&x));
        x = level.origin_position.add(&x);
        all.push(FrameTerms { frame: level.name.clone(), terms });
    }
    (a, all)
}
