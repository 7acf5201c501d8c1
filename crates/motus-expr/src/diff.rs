//! Differentiation: partial derivatives by a symbol, and the total time derivative with the
//! chain rule through the coordinates (`d/dt sin(phi) = cos(phi)*phi'`).

use crate::{Expr, Func, Kind, Symbol};

/// Why an expression cannot be differentiated here.
#[derive(Clone, Debug, PartialEq, Eq, thiserror::Error)]
pub enum DiffError {
    #[error("`{0}` has no derivative here: vector functions are differentiated by the mechanics layer")]
    VectorFunction(Func),
}

/// What the total time derivative needs to know: which symbols are coordinates (functions of
/// time) and which symbol is time itself. Every derivative `x'`, `x''` of a symbol counts as a
/// coordinate.
#[derive(Clone, Debug)]
pub struct TimeDerivative<'a> {
    pub time: Symbol,
    pub coordinates: &'a [Symbol],
}

impl Expr {
    /// `∂self/∂s`, treating every other symbol as independent of `s`.
    pub fn diff(&self, s: Symbol) -> Result<Expr, DiffError> {
        // (`contains` skips the subtrees whose symbol mask rules `s` out)
        self.derive(&|x| if x == s { Expr::one() } else { Expr::zero() }, &|e| e.contains(s))
    }

    /// `d self/dt` with the chain rule: `d/dt x^(k) = x^(k+1)` for coordinates (and for every
    /// symbol that is already a derivative), `dt/dt = 1`, other symbols constant.
    pub fn time_derivative(&self, td: &TimeDerivative<'_>) -> Result<Expr, DiffError> {
        let is_coordinate = |x: Symbol| x.order() > 0 || td.coordinates.contains(&x.base());
        self.derive(
            &|x| {
                if x == td.time {
                    Expr::one()
                } else if is_coordinate(x) {
                    Expr::sym(x.derivative())
                } else {
                    Expr::zero()
                }
            },
            &|e| e.any_symbol(&|x| x == td.time || is_coordinate(x)),
        )
    }

    /// Derivative given the derivative of each symbol; `varies` says whether an expression
    /// has a symbol that varies (to skip constant subtrees).
    fn derive(
        &self,
        d_sym: &dyn Fn(Symbol) -> Expr,
        varies: &dyn Fn(&Expr) -> bool,
    ) -> Result<Expr, DiffError> {
        // the derivative of an undefined value is undefined, not the 0 of a constant
        if self.contains_undefined() {
            return Ok(Expr::undefined());
        }
        if !varies(self) {
            return Ok(Expr::zero());
        }
        let d = |e: &Expr| e.derive(d_sym, varies);
        Ok(match self.kind() {
            Kind::Num(_) | Kind::Pi => Expr::zero(),
            Kind::Undefined => Expr::undefined(),
            Kind::Sym(s) => d_sym(*s),
            Kind::Add(ts) => Expr::add(ts.iter().map(d).collect::<Result<_, _>>()?),
            Kind::Mul(fs) => {
                // product rule: sum over i of f_i' * prod_{j != i} f_j
                let mut terms = Vec::with_capacity(fs.len());
                for i in 0..fs.len() {
                    let di = d(&fs[i])?;
                    if di.is_zero() {
                        continue;
                    }
                    let mut factors: Vec<Expr> = Vec::with_capacity(fs.len());
                    factors.push(di);
                    factors.extend(fs.iter().enumerate().filter(|(j, _)| *j != i).map(|(_, f)| f.clone()));
                    terms.push(Expr::mul(factors));
                }
                Expr::add(terms)
            }
            Kind::Pow(b, x) => {
                let db = d(b)?;
                if varies(x) {
                    // d(b^x) = b^x * (x' * log(b) + x * b'/b)
                    let dx = d(x)?;
                    let log_b = Expr::call1(Func::Log, b.clone());
                    self.clone() * (dx * log_b + x.clone() * db / b.clone())
                } else {
                    // d(b^n) = n * b^(n-1) * b'
                    let n_minus_1 = Expr::sub(x.clone(), Expr::one());
                    Expr::mul(vec![x.clone(), Expr::pow(b.clone(), n_minus_1), db])
                }
            }
            // Switching functions: the derivative away from the switch. The switch itself (a
            // jump of `step(u)` at `u = 0`, of a branch of `if`) is an event for the solver,
            // never a Dirac term: a force with a jump has a derivative with a jump.
            Kind::Call(Func::Step, _) => Expr::zero(),
            Kind::Call(Func::If, args) => {
                Expr::call(Func::If, vec![args[0].clone(), d(&args[1])?, d(&args[2])?])
            }
            Kind::Call(func @ (Func::Min | Func::Max), args) => {
                // min(a, b) = if(a <= b, a, b), max(a, b) = if(b <= a, a, b)
                let (a, b) = (&args[0], &args[1]);
                let first = if *func == Func::Min { [a, b] } else { [b, a] };
                let cond = Expr::call(Func::LessEq, vec![first[0].clone(), first[1].clone()]);
                Expr::call(Func::If, vec![cond, d(a)?, d(b)?])
            }
            // a condition is constant away from its switch (reached only by itself: `if`
            // keeps its condition)
            Kind::Call(func, _) if func.is_condition() => Expr::zero(),
            Kind::Call(func, args) => {
                let u = &args[0];
                let du = d(u)?;

                let one = Expr::one;
                let outer = match func {
                    Func::Sin => Expr::cos(u.clone()),
                    Func::Cos => -Expr::sin(u.clone()),
                    Func::Tan => one() + Expr::powi(Expr::call1(Func::Tan, u.clone()), 2),
                    Func::Asin => Expr::powi(Expr::sqrt(one() - Expr::powi(u.clone(), 2)), -1),
                    Func::Acos => -Expr::powi(Expr::sqrt(one() - Expr::powi(u.clone(), 2)), -1),
                    Func::Atan => Expr::powi(one() + Expr::powi(u.clone(), 2), -1),
                    Func::Atan2 => {
                        // d atan2(y, x) = (x*y' - y*x')/(x^2 + y^2)
                        let (y, x) = (u.clone(), args[1].clone());
                        let dx = d(&x)?;
                        let den = Expr::powi(x.clone(), 2) + Expr::powi(y.clone(), 2);
                        return Ok((x * du - y * dx) / den);
                    }
                    Func::Sinh => Expr::call1(Func::Cosh, u.clone()),
                    Func::Cosh => Expr::call1(Func::Sinh, u.clone()),
                    Func::Tanh => one() - Expr::powi(Expr::call1(Func::Tanh, u.clone()), 2),
                    Func::Exp => self.clone(),
                    Func::Log => Expr::powi(u.clone(), -1),
                    Func::Abs => Expr::call1(Func::Sign, u.clone()),
                    // zero wherever sign is differentiable (everywhere but at u = 0)
                    Func::Sign => Expr::zero(),
                    Func::Dot | Func::Cross | Func::Norm | Func::Unit => {
                        return Err(DiffError::VectorFunction(*func));
                    }
                    _ => unreachable!("switching functions and conditions are taken above"),
                };
                outer * du
            }
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::Assumptions;

    #[test]
    fn chain_rule_through_coordinates() {
        let phi = Symbol::new("phi");
        let t = Symbol::new("t");
        let td = TimeDerivative { time: t, coordinates: &[phi] };
        let e = Expr::sin(Expr::sym(phi));
        let d = e.time_derivative(&td).unwrap();
        let want = Expr::cos(Expr::sym(phi)) * Expr::sym(phi.derivative());
        assert!(d.equivalent(&want, &Assumptions::real()), "{d}");
        // a parameter is constant, t is time
        let e = Expr::var("l") * Expr::sym(t);
        assert_eq!(e.time_derivative(&td).unwrap(), Expr::var("l"));
    }
}
