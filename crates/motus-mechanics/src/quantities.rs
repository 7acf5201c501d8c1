//! Built-in quantities of a problem, as functions of the state (`t`, the parameters, the free
//! coordinates and their rates), for `[outputs]`:
//!
//! - `kinetic_energy`: `T = sum m v.v/2`, `v` the velocity relative to the model's frame.
//! - `potential_energy`: `V` with `F = -grad V` for every force that does work, derived from
//!   the forces (not declared): a uniform force (a weight, `V = -F.x`), or a force whose
//!   generalized forces `Q_j = F.dx/dq_j` are polynomials in the coordinates (a linear spring
//!   `-k*(x - a)*i`, `-k*(r - L)*e_r`), by the line integral `V(q) = -int_0^1 Q(s q).q ds`
//!   from `q = 0`. Each candidate is checked: `-dV/dq_j = Q_j` exactly (normal form) for every
//!   free coordinate. A force that does no work (`F.v = 0`: a rod's tension, a normal force) has
//!   none to give. A force of the rates or of `t`, or one these rules do not integrate, is an
//!   error naming it.
//! - `angular_momentum_x|y|z`: `h_O = sum x × m v` about the frame's origin `O` (6.78).
//! - `angular_momentum_rate_x|y|z`: `dh_O/dt = M_O = sum x × F` (6.79), the moment of the
//!   forces about `O`, a fixed point of an inertial frame; a reaction with a moment about `O`
//!   (its magnitude is not a function of the state) is an error naming it.

use motus_expr::{Expr, Normalizer, Symbol, TimeDerivative};

use crate::dynamics::particle_loads;
use crate::kinematics::{Kinematics, Placement, kinematics_of_particles};
use crate::{Problem, Vector};

pub const KINETIC_ENERGY: &str = "kinetic_energy";
pub const POTENTIAL_ENERGY: &str = "potential_energy";
pub const ANGULAR_MOMENTUM: [&str; 3] = ["angular_momentum_x", "angular_momentum_y", "angular_momentum_z"];
pub const ANGULAR_MOMENTUM_RATE: [&str; 3] =
    ["angular_momentum_rate_x", "angular_momentum_rate_y", "angular_momentum_rate_z"];

/// Every built-in quantity's name.
pub fn names() -> Vec<&'static str> {
    let mut out = vec![KINETIC_ENERGY, POTENTIAL_ENERGY];
    out.extend(ANGULAR_MOMENTUM);
    out.extend(ANGULAR_MOMENTUM_RATE);
    out
}

/// Whether `name` is a built-in quantity's.
pub fn is_builtin(name: &str) -> bool {
    names().contains(&name)
}

/// The degree up to which the line integral's integrand is expanded in `s`.
const MAX_DEGREE: usize = 8;

/// Why a built-in quantity cannot be given.
#[derive(Clone, Debug, PartialEq, Eq, thiserror::Error)]
pub enum QuantityError {
    #[error("`{quantity}` needs the position of particle `{particle}` on i, j, k")]
    NoPosition { quantity: &'static str, particle: String },
    #[error("force `{force}` on `{particle}` has no potential: {why}")]
    NoPotential { particle: String, force: String, why: &'static str },
    #[error(
        "`{quantity}`: the reaction `{reaction}` has a moment about the origin, and its magnitude is not a function of the state"
    )]
    ReactionMoment { quantity: &'static str, reaction: String },
    #[error("`{quantity}` needs {what}")]
    Needs { quantity: &'static str, what: &'static str },
    #[error("{0}")]
    Derive(String),
}

/// The built-in quantity `name` of `problem`, as an expression of the state (in normal form);
/// `None` when `name` is not one.
pub fn builtin(problem: &Problem, name: &str) -> Option<Result<Expr, QuantityError>> {
    let quantity = names().into_iter().find(|n| *n == name)?;
    Some(Quantities::new(problem).and_then(|q| q.get(quantity)))
}

/// A particle's name, kinematics, mass and named forces (fixed coordinates in).
type Loaded<'a> = (&'a str, &'a Kinematics, Expr, Vec<(String, Vector)>);

/// The particles' kinematics and loads, shared by the quantities.
struct Quantities<'p> {
    problem: &'p Problem,
    all: Vec<(String, Kinematics)>,
    free: Vec<Symbol>,
}

impl<'p> Quantities<'p> {
    fn new(problem: &'p Problem) -> Result<Quantities<'p>, QuantityError> {
        let mut nz = Normalizer::new(&problem.assumptions);
        let placements: Vec<(&str, &Placement)> =
            problem.particles.iter().map(|p| (p.name.as_str(), &p.placement)).collect();
        let all: Vec<(String, Kinematics)> =
            kinematics_of_particles(&placements, &problem.frame, problem.time, &mut nz)
                .map_err(|e| QuantityError::Derive(e.to_string()))?
                .into_iter()
                .zip(&problem.particles)
                .map(|(k, p)| (p.name.clone(), k))
                .collect();
        let free = all.iter().flat_map(|(_, k)| k.free.iter().copied()).collect();
        Ok(Quantities { problem, all, free })
    }

    fn get(&self, quantity: &'static str) -> Result<Expr, QuantityError> {
        let mut nz = Normalizer::new(&self.problem.assumptions);
        let e = if quantity == KINETIC_ENERGY {
            self.kinetic_energy()?
        } else if quantity == POTENTIAL_ENERGY {
            self.potential_energy(&mut nz)?
        } else if let Some(axis) = ANGULAR_MOMENTUM.iter().position(|n| *n == quantity) {
            self.angular_momentum(quantity)?.0[axis].clone()
        } else {
            let axis = ANGULAR_MOMENTUM_RATE.iter().position(|n| *n == quantity).expect("a built-in");
            self.moment(quantity, &mut nz)?.0[axis].clone()
        };
        Ok(nz.normal_expr(&e))
    }

    /// Each particle's mass and loads (fixed coordinates in), with its kinematics.
    fn loads(&self) -> Result<Vec<Loaded<'_>>, QuantityError> {
        let td = TimeDerivative { time: self.problem.time, coordinates: &self.free };
        self.problem
            .particles
            .iter()
            .zip(&self.all)
            .enumerate()
            .map(|(index, (p, (_, k)))| {
                let (mass, loads) = particle_loads((index, p), k, &self.all, &td, &self.problem.assumptions)
                    .map_err(|e| QuantityError::Derive(e.to_string()))?;
                Ok((p.name.as_str(), k, mass, loads))
            })
            .collect()
    }

    /// `T = sum m v.v/2` (on the system's orthonormal basis when there is no position).
    fn kinetic_energy(&self) -> Result<Expr, QuantityError> {
        let half = Expr::rational(1, 2);
        let terms = self.loads()?.into_iter().map(|(_, k, mass, _)| {
            let v2 = Expr::add(k.velocity_components.iter().map(|c| Expr::powi(c.clone(), 2)).collect());
            Expr::mul(vec![half.clone(), mass, v2])
        });
        Ok(Expr::add(terms.collect()))
    }

    fn position<'k>(
        &self,
        quantity: &'static str,
        name: &str,
        k: &'k Kinematics,
    ) -> Result<(&'k Vector, &'k Vector), QuantityError> {
        match (&k.position, &k.velocity) {
            (Some(x), Some(v)) => Ok((x, v)),
            _ => Err(QuantityError::NoPosition { quantity, particle: name.to_owned() }),
        }
    }

    /// `h_O = sum x × m v`.
    fn angular_momentum(&self, quantity: &'static str) -> Result<Vector, QuantityError> {
        let mut h = Vector::zero();
        for (name, k, mass, _) in self.loads()? {
            let (x, v) = self.position(quantity, name, k)?;
            h = h.add(&x.cross(&v.scale(&mass)));
        }
        Ok(h)
    }

    /// `M_O = sum x × F`, which is `dh_O/dt` (6.79) in an inertial frame with a constant mass.
    fn moment(&self, quantity: &'static str, nz: &mut Normalizer<'_>) -> Result<Vector, QuantityError> {
        if !self.problem.frame.is_inertial() {
            return Err(QuantityError::Needs {
                quantity,
                what: "an inertial frame (6.79): the origin fixed, the frame not turning",
            });
        }
        if !self.problem.constraints.is_empty() {
            return Err(QuantityError::Needs {
                quantity,
                what: "a model without [constraints] (their multipliers' moments are not functions of the state)",
            });
        }
        let mut m = Vector::zero();
        for (name, k, mass, loads) in self.loads()? {
            if mass.any_symbol(&|s| s == self.problem.time || s.order() > 0 || self.free.contains(&s.base()))
            {
                return Err(QuantityError::Needs {
                    quantity,
                    what: "a constant mass (with a varying mass, (6.79) holds for d(x × m v)/dt, not for this moment)",
                });
            }
            let (x, _) = self.position(quantity, name, k)?;
            for (_, f) in &loads {
                m = m.add(&x.cross(f));
            }
        }
        let m = m.map(|e| nz.normal_expr(e));
        for c in &m.0 {
            if let Some(u) = self.problem.unknowns.iter().find(|u| c.contains(**u)) {
                return Err(QuantityError::ReactionMoment { quantity, reaction: u.to_string() });
            }
        }
        Ok(m)
    }

    /// `V` with `-dV/dq_j = Q_j` for the forces that do work.
    fn potential_energy(&self, nz: &mut Normalizer<'_>) -> Result<Expr, QuantityError> {
        let mut total = Vec::new();
        let time = self.problem.time;
        for (name, k, _, loads) in self.loads()? {
            let (x, v) = self.position(POTENTIAL_ENERGY, name, k)?;
            for (force, f) in &loads {
                let no =
                    |why| QuantityError::NoPotential { particle: name.to_owned(), force: force.clone(), why };
                if nz.normalize(&f.dot(v)).is_zero() {
                    continue; // no work: no potential to give
                }
                let f = f.map(|e| nz.normal_expr(e));
                let of = |pred: &dyn Fn(Symbol) -> bool| f.0.iter().any(|c| c.any_symbol(pred));
                if of(&|s| self.problem.unknowns.contains(&s)) {
                    return Err(no("it is a reaction that does work"));
                }
                if of(&|s| s.order() > 0) {
                    return Err(no("it depends on the velocity"));
                }
                if of(&|s| s == time) {
                    return Err(no("it depends on the time"));
                }
                // generalized forces Q_j = F.dx/dq_j over every free coordinate
                let mut q_forces = Vec::with_capacity(self.free.len());
                for q in &self.free {
                    let dx = x.try_map(|e| e.diff(*q)).map_err(|e| QuantityError::Derive(e.to_string()))?;
                    q_forces.push(nz.normal_expr(&f.dot(&dx)));
                }
                let candidate = if f.0.iter().all(|c| !c.any_symbol(&|s| self.free.contains(&s))) {
                    // uniform: V = -F.x
                    Expr::neg(f.dot(x))
                } else {
                    self.line_integral(&q_forces, nz).ok_or_else(|| {
                        no("it is not uniform and its generalized forces are not polynomials in the coordinates")
                    })?
                };
                let candidate = nz.normal_expr(&candidate);
                for (q, qf) in self.free.iter().zip(&q_forces) {
                    let dv = candidate.diff(*q).map_err(|e| QuantityError::Derive(e.to_string()))?;
                    if !nz.normalize(&(dv + qf.clone())).is_zero() {
                        return Err(no(
                            "it is not the gradient of a function of the coordinates (not conservative)",
                        ));
                    }
                }
                total.push(candidate);
            }
        }
        Ok(Expr::add(total))
    }

    /// `-int_0^1 sum_j Q_j(s q) q_j ds` when the integrand is a polynomial in `s` of degree at
    /// most [`MAX_DEGREE`]: its Taylor coefficients at `s = 0` integrate to `c_n/(n + 1)`.
    fn line_integral(&self, q_forces: &[Expr], nz: &mut Normalizer<'_>) -> Option<Expr> {
        let s = Symbol::new("__motus_line_integral_s");
        let scaled: Vec<(Symbol, Expr)> =
            self.free.iter().map(|q| (*q, Expr::mul(vec![Expr::sym(s), Expr::sym(*q)]))).collect();
        let integrand = Expr::add(
            q_forces
                .iter()
                .zip(&self.free)
                .map(|(qf, q)| {
                    let at = scaled.iter().fold(qf.clone(), |acc, (a, b)| acc.subs(*a, b));
                    Expr::mul(vec![at, Expr::sym(*q)])
                })
                .collect(),
        );
        let mut derivative = nz.normal_expr(&integrand);
        let mut factorial = 1i64;
        let mut terms = Vec::new();
        for n in 0..=MAX_DEGREE + 1 {
            if nz.normalize(&derivative).is_zero() {
                return Some(Expr::neg(Expr::add(terms)));
            }
            if n > MAX_DEGREE {
                return None;
            }
            if n > 0 {
                factorial *= n as i64;
            }
            let at_zero = nz.normal_expr(&derivative.subs(s, &Expr::zero()));
            terms.push(Expr::mul(vec![Expr::rational(1, factorial * (n as i64 + 1)), at_zero]));
            derivative = nz.normal_expr(&derivative.diff(s).ok()?);
        }
        None
    }
}
