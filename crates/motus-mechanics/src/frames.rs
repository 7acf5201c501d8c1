//! Frames within frames (`[frames.NAME]` with `parent`): the composition of accelerations
//! through a chain of moving frames, each frame's fictitious terms kept or dropped by its own
//! choice.
//!
//! Frame `F_k` moves in its parent `F_(k-1)` (the root's parent is inertial) with angular
//! velocity `ω_k` (written on `F_k`'s own axes). A frame with a parent keeps the direction of
//! its `ω_k = w(t) u` (`u` constant, `w` a polynomial in `t`), so its axes turn about `u` by
//! the angle `|u| ∫_0^t w`: `R_k(t) = R0_k · Rot(u/|u|, |u| ∫_0^t w)`, `R0_k` its constant
//! orientation at `t = 0`. Its origin (the parent's at `t = 0`) moves at `origin_velocity`
//! plus `∫_0^t origin_acceleration`, both on the parent's axes and polynomials in `t`, so
//! that its position in the parent is known in closed form. The root's `origin_acceleration`
//! `a_O` is on its own axes (as the one `[frame]`'s) and its rate may be any function of `t`:
//! nothing is composed beyond the root, so its orientation is never needed.
//! A point at `x`, with velocity `v` and acceleration `a` relative to `F_k`, has relative to
//! the parent (the transport theorem, (5.102) `d/dt|_parent = d/dt|_k + ω_k ×`, applied once
//! per frame, exact)
//!
//! `x' = O_k + x`, `v' = O_k' + v + ω_k×x`,
//! `a' = a + [O_k'' or a_O] + [2ω_k×v] + [ω_k×(ω_k×x)] + [ω̇_k×x]`,
//!
//! and the bracketed terms are frame `k`'s (translation, Coriolis, centripetal, Euler), each
//! kept or dropped by `k`'s `fictitious` choice. Composed from the innermost frame outwards,
//! the cross terms come out of the outer frame's terms applied to the inner frame's transport:
//! the Earth's Coriolis term `2Ω×(v + ω×x)` holds `2Ω×(ω×x)`, its Euler term and the rate of
//! the inner `ω` seen from outside, `d/dt|_earth ω = ω̇ + Ω×ω`, appear as
//! `2Ω×(ω×x) + ω̇×x` against `(Ω̇ + ω̇ + Ω×ω)×x + …` by the identity
//! `(Ω + ω)×((Ω + ω)×x) + (Ω̇ + ω̇ + Ω×ω)×x = Ω×(Ω×x) + ω×(ω×x) + 2Ω×(ω×x) + Ω̇×x + ω̇×x`
//! (Jacobi), which is why nothing else is needed. Every vector is carried on the innermost
//! frame's axes, those the coordinates are measured on. tests/frames_review.rs checks the
//! whole against a numeric oracle (orientations integrated from `R' = R[ω]×`).

use motus_expr::{Assumptions, Expr, Kind, Normalizer, Symbol, TimeDerivative};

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
    /// The origin's acceleration relative to the parent (the frame's translation term).
    pub origin_acceleration: Vector,
    /// The origin's velocity relative to the parent (zero for the root: nothing is composed
    /// beyond it).
    pub origin_velocity: Vector,
    /// The origin's position relative to the parent's origin (zero for the root).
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
        return about_axis(a, &(&w.0[a] * &t));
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

/// The rotation by `angle` about the axis `e_a`, by its columns.
fn about_axis(a: usize, angle: &Expr) -> [Vector; 3] {
    let (c, s) = (Expr::cos(angle.clone()), Expr::sin(angle.clone()));
    let (b, d) = ((a + 1) % 3, (a + 2) % 3);
    let mut columns = [Vector::zero(), Vector::zero(), Vector::zero()];
    columns[a] = Vector::unit(a);
    // e_b -> cos e_b + sin e_d, e_d -> -sin e_b + cos e_d (right-handed about e_a)
    columns[b].0[b] = c.clone();
    columns[b].0[d] = s.clone();
    columns[d].0[b] = -&s;
    columns[d].0[d] = c;
    columns
}

/// The turning of a frame's axes in its parent's from `t = 0` at the angular velocity `w` (on
/// its own axes), by its columns: `w` constant, or `w(t) u` with `u` constant and `w` a
/// polynomial in `t` (turned by `|u| ∫_0^t w` about `u`); `None` otherwise (a direction that
/// moves: the orientation has no closed form).
pub fn turning_of(w: &Vector, time: Symbol) -> Option<[Vector; 3]> {
    if !w.0.iter().any(|c| c.contains(time)) {
        return Some(turning(w, time));
    }
    let a = (0..3).find(|a| !w.0[*a].is_zero())?;
    if (0..3).all(|b| b == a || w.0[b].is_zero()) {
        return Some(about_axis(a, &antiderivative(&w.0[a], time)?));
    }
    let (rate, u) = rate_and_axis(w, time).or_else(|| {
        // `w / w_a`, constant: divides by a component, so only when the common factor is not
        // written out as such
        let real = Assumptions::real();
        let mut normalizer = Normalizer::new(&real);
        let u = Vector::new(
            normalizer.normal_expr(&(&w.0[0] / &w.0[a])),
            normalizer.normal_expr(&(&w.0[1] / &w.0[a])),
            normalizer.normal_expr(&(&w.0[2] / &w.0[a])),
        );
        (!u.0.iter().any(|c| c.contains(time))).then(|| (w.0[a].clone(), u))
    })?;
    let angle = antiderivative(&rate, time)?;
    Some(rotation(&u, &(&angle * &u.norm())))
}

/// `w = rate(t) u` read off the components: each nonzero one the same factor in `t` times
/// one free of `t` (as `alpha*t*(i + 2*j)` is), without dividing by any.
fn rate_and_axis(w: &Vector, time: Symbol) -> Option<(Expr, Vector)> {
    let split = |c: &Expr| -> (Expr, Expr) {
        match c.kind() {
            Kind::Mul(factors) => {
                let (with, without): (Vec<Expr>, Vec<Expr>) =
                    factors.iter().cloned().partition(|f| f.contains(time));
                (Expr::mul(with), Expr::mul(without))
            }
            _ if c.contains(time) => (c.clone(), Expr::one()),
            _ => (Expr::one(), c.clone()),
        }
    };
    let mut rate: Option<Expr> = None;
    let mut u = Vector::zero();
    for b in 0..3 {
        if w.0[b].is_zero() {
            continue;
        }
        let (in_t, free) = split(&w.0[b]);
        match &rate {
            Some(r) if *r != in_t => return None,
            _ => rate = Some(in_t),
        }
        u.0[b] = free;
    }
    rate.map(|r| (r, u))
}

/// `∫_0^t e` for `e` a polynomial in `t` (its coefficients free of `t`); `None` otherwise.
pub fn antiderivative(e: &Expr, time: Symbol) -> Option<Expr> {
    polynomial_antiderivative(e, time).or_else(|| {
        let expanded = Normalizer::new(&Assumptions::real()).normal_expr(e);
        polynomial_antiderivative(&expanded, time)
    })
}

fn polynomial_antiderivative(e: &Expr, time: Symbol) -> Option<Expr> {
    let t = Expr::sym(time);
    if !e.contains(time) {
        return Some(e * &t);
    }
    // the power of `t` that `f` is, if it is one
    let power = |f: &Expr| -> Option<i64> {
        match f.kind() {
            Kind::Sym(s) if *s == time => Some(1),
            Kind::Pow(b, x) if b.as_sym() == Some(time) => (0..=32).find(|n| *x == Expr::int(*n)),
            _ => None,
        }
    };
    let rise = |n: i64| Expr::powi(t.clone(), n + 1) / Expr::int(n + 1);
    match e.kind() {
        Kind::Add(terms) => terms
            .iter()
            .map(|x| polynomial_antiderivative(x, time))
            .collect::<Option<Vec<_>>>()
            .map(Expr::add),
        Kind::Mul(factors) => {
            let (with, without): (Vec<Expr>, Vec<Expr>) =
                factors.iter().cloned().partition(|f| f.contains(time));
            let [f] = &with[..] else { return None };
            Some(Expr::mul(without) * rise(power(f)?))
        }
        _ => Some(rise(power(e)?)),
    }
}

/// `∫_0^t` of each component of `v`, for [`frame_levels`].
fn integrated(v: &Vector, time: Symbol, what: &str) -> Result<Vector, MechanicsError> {
    let one = |e: &Expr| {
        antiderivative(e, time).ok_or_else(|| {
            MechanicsError::Frame(format!(
                "{what} is not a polynomial in t: its integral has no closed form here"
            ))
        })
    };
    Ok(Vector::new(one(&v.0[0])?, one(&v.0[1])?, one(&v.0[2])?))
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
/// `frame`'s axes. A frame with a parent must keep the direction of its angular velocity, and
/// its rate and its origin's velocity and acceleration must be polynomials in `t` (the
/// orientation and the origin's position in the parent are their integrals); the root's
/// `origin_velocity` is constant.
pub fn frame_levels(frame: &Frame, time: Symbol) -> Result<Vec<FrameLevel>, MechanicsError> {
    let td = TimeDerivative { time, coordinates: &[] };
    let dt = |e: &Expr| e.time_derivative(&td).map_err(|e| MechanicsError::Differentiation(e.to_string()));
    let mut levels = Vec::new();
    // the current frame's own axes on the innermost axes
    let mut to_leaf = [Vector::unit(0), Vector::unit(1), Vector::unit(2)];
    let mut at = Some(frame);
    while let Some(f) = at {
        let name = f.name.clone().unwrap_or_else(|| "frame".into());
        let w = &f.angular_velocity;
        let w_dot = w.try_map(dt)?;
        let mut level = FrameLevel {
            name: name.clone(),
            keep: f.keep,
            angular_velocity: apply(&to_leaf, w),
            angular_acceleration: apply(&to_leaf, &w_dot),
            origin_acceleration: Vector::zero(),
            origin_velocity: Vector::zero(),
            origin_position: Vector::zero(),
            axes: to_leaf.clone(),
        };
        if f.parent.is_none() {
            if f.origin_velocity.0.iter().any(|c| c.contains(time)) {
                return Err(MechanicsError::Frame(format!(
                    "the `origin_velocity` of frame `{name}` must be constant (give its `origin_acceleration`)"
                )));
            }
            level.origin_acceleration = apply(&to_leaf, &f.origin_acceleration);
            levels.push(level);
            break;
        }
        let turn = turning_of(w, time).ok_or_else(|| {
            MechanicsError::Frame(format!(
                "frame `{name}` is within another: its angular velocity must keep one direction and its rate be a polynomial in t"
            ))
        })?;
        // the parent's axes on the innermost axes: R_k = R0 · turning; the parent's axis j on
        // the frame's own axes is row j of R_k
        let r = match &f.orientation {
            Some(r0) => [apply(r0, &turn[0]), apply(r0, &turn[1]), apply(r0, &turn[2])],
            None => turn,
        };
        let parent_axes: [Vector; 3] = std::array::from_fn(|j| {
            apply(&to_leaf, &Vector::new(r[0].0[j].clone(), r[1].0[j].clone(), r[2].0[j].clone()))
        });
        let on_parent = |u: &Vector| apply(&parent_axes, u);
        // the origin's motion in the parent, on the parent's axes
        let what = format!("the origin's motion of frame `{name}`");
        let velocity = f.origin_velocity.add(&integrated(&f.origin_acceleration, time, &what)?);
        let position = integrated(&velocity, time, &what)?;
        let acceleration = f.origin_velocity.try_map(dt)?.add(&f.origin_acceleration);
        level.origin_acceleration = on_parent(&acceleration);
        level.origin_velocity = on_parent(&velocity);
        level.origin_position = on_parent(&position);
        levels.push(level);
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
