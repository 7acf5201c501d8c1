//! Evaluation at a point, in f64 and in complex arithmetic.

use num_complex::Complex64;
use num_traits::ToPrimitive;

use crate::{Expr, Func, Kind, Symbol};

/// Why an expression has no value at a point.
#[derive(Clone, Debug, PartialEq, Eq, thiserror::Error)]
pub enum EvalError {
    #[error("no value for symbol `{0}`")]
    Unbound(Symbol),
    #[error("`{0}` is a vector function and has no scalar value")]
    VectorFunction(Func),
    #[error("the expression is undefined at this point")]
    Undefined,
}

impl Expr {
    /// The value in f64 with symbols given by `env`. Errors when a symbol is unbound or the
    /// value is not a finite real (division by zero, `sqrt` of a negative, `log(0)`, …).
    pub fn eval(&self, env: &dyn Fn(Symbol) -> Option<f64>) -> Result<f64, EvalError> {
        let v = self.eval_raw(env)?;
        if v.is_finite() { Ok(v) } else { Err(EvalError::Undefined) }
    }

    fn eval_raw(&self, env: &dyn Fn(Symbol) -> Option<f64>) -> Result<f64, EvalError> {
        let v = self.eval_node(env)?;
        // an infinity on the way (`tanh(x/0)`) is no value, even if the end result is finite
        if v.is_finite() { Ok(v) } else { Err(EvalError::Undefined) }
    }

    fn eval_node(&self, env: &dyn Fn(Symbol) -> Option<f64>) -> Result<f64, EvalError> {
        Ok(match self.kind() {
            Kind::Num(n) => n.to_f64().ok_or(EvalError::Undefined)?,
            Kind::Undefined => return Err(EvalError::Undefined),
            Kind::Pi => std::f64::consts::PI,
            Kind::Sym(s) => env(*s).ok_or(EvalError::Unbound(*s))?,
            Kind::Add(ts) => {
                let mut acc = 0.0;
                for t in ts.iter() {
                    acc += t.eval_raw(env)?;
                }
                acc
            }
            Kind::Mul(fs) => {
                let mut acc = 1.0;
                for f in fs.iter() {
                    acc *= f.eval_raw(env)?;
                }
                acc
            }
            Kind::Pow(b, x) => {
                let base = b.eval_raw(env)?;
                match x.as_num() {
                    Some(n) if n.is_integer() => match n.to_i32() {
                        Some(k) => base.powi(k),
                        None => base.powf(n.to_f64().ok_or(EvalError::Undefined)?),
                    },
                    Some(n) if *n == crate::print::text::half() => base.sqrt(),
                    Some(n) if n.denom() % 2u32 == 1u32.into() && base < 0.0 => {
                        // an odd root of a negative number is real: (-8)^(1/3) = -2
                        let p = n.to_f64().ok_or(EvalError::Undefined)?;
                        let odd_numer = n.numer() % 2u32 != 0u32.into();
                        let m = (-base).powf(p);
                        if odd_numer { -m } else { m }
                    }
                    _ => base.powf(x.eval_raw(env)?),
                }
            }
            Kind::Call(func, args) => {
                if func.is_vector() {
                    return Err(EvalError::VectorFunction(*func));
                }
                if *func == Func::If {
                    // only the chosen branch: `if(x > 0, 1/x, 0)` is 0 at `x = 0`
                    let chosen = if args[0].eval_raw(env)? != 0.0 { &args[1] } else { &args[2] };
                    return chosen.eval_raw(env);
                }
                let a = args[0].eval_raw(env)?;
                let truth = |b: bool| if b { 1.0 } else { 0.0 };
                match func {
                    Func::Sin => a.sin(),
                    Func::Cos => a.cos(),
                    Func::Tan => a.tan(),
                    Func::Asin => a.asin(),
                    Func::Acos => a.acos(),
                    Func::Atan => a.atan(),
                    Func::Atan2 => {
                        // the angle of the zero vector: undefined, as `atan2(0, 0)` is (IEEE's 0
                        // is a convention that compiled code keeps)
                        let x = args[1].eval_raw(env)?;
                        if a == 0.0 && x == 0.0 {
                            return Err(EvalError::Undefined);
                        }
                        a.atan2(x)
                    }
                    Func::Sinh => a.sinh(),
                    Func::Cosh => a.cosh(),
                    Func::Tanh => a.tanh(),
                    Func::Exp => a.exp(),
                    Func::Log => {
                        if a <= 0.0 {
                            return Err(EvalError::Undefined);
                        }
                        a.ln()
                    }
                    Func::Abs => a.abs(),
                    Func::Sign => {
                        if a > 0.0 {
                            1.0
                        } else if a < 0.0 {
                            -1.0
                        } else {
                            0.0
                        }
                    }
                    Func::Step => {
                        if a > 0.0 {
                            1.0
                        } else if a < 0.0 {
                            0.0
                        } else {
                            0.5
                        }
                    }
                    Func::Min => a.min(args[1].eval_raw(env)?),
                    Func::Max => a.max(args[1].eval_raw(env)?),
                    Func::Less => truth(a < args[1].eval_raw(env)?),
                    Func::LessEq => truth(a <= args[1].eval_raw(env)?),
                    // both sides evaluated: a condition with no value at a point has none there
                    Func::And => truth(a != 0.0 && args[1].eval_raw(env)? != 0.0),
                    Func::Or => {
                        let b = args[1].eval_raw(env)?;
                        truth(a != 0.0 || b != 0.0)
                    }
                    Func::If | Func::Dot | Func::Cross | Func::Norm | Func::Unit => unreachable!(),
                }
            }
        })
    }

    /// The value together with a bound on its rounding error (a running error analysis:
    /// each operation adds its own rounding and propagates its operands' errors to first
    /// order). Errors when the value is undefined, or when a divisor, a logarithm's argument
    /// or a root's base is not distinguishable from zero (its error bound exceeds it).
    pub fn eval_with_error(&self, env: &dyn Fn(Symbol) -> Option<f64>) -> Result<(f64, f64), EvalError> {
        const EPS: f64 = f64::EPSILON;
        let checked = |v: f64, e: f64| {
            if v.is_finite() && e.is_finite() { Ok((v, e)) } else { Err(EvalError::Undefined) }
        };
        match self.kind() {
            Kind::Num(_) | Kind::Pi | Kind::Undefined => {
                let v = self.eval(env)?;
                checked(v, EPS * v.abs())
            }
            Kind::Sym(s) => checked(env(*s).ok_or(EvalError::Unbound(*s))?, 0.0),
            Kind::Add(ts) => {
                let (mut v, mut e, mut mag) = (0.0f64, 0.0f64, 0.0f64);
                for t in ts.iter() {
                    let (tv, te) = t.eval_with_error(env)?;
                    v += tv;
                    e += te;
                    mag += tv.abs();
                }
                checked(v, e + EPS * mag)
            }
            Kind::Mul(fs) => {
                let (mut v, mut e) = (1.0f64, 0.0f64);
                for f in fs.iter() {
                    let (fv, fe) = f.eval_with_error(env)?;
                    e = e * fv.abs() + fe * v.abs() + e * fe;
                    let before = v;
                    v *= fv;
                    if v == 0.0 && before != 0.0 && fv != 0.0 {
                        return Err(EvalError::Undefined); // underflow: the value is lost
                    }
                }
                checked(v, e + EPS * v.abs())
            }
            Kind::Pow(b, x) => {
                let (bv, be) = b.eval_with_error(env)?;
                let (xv, xe) = x.eval_with_error(env)?;
                let v = self.eval(env)?;
                if v == 0.0 && bv != 0.0 {
                    return Err(EvalError::Undefined); // underflow: the value is lost
                }
                let integer = x.as_num().is_some_and(|n| n.is_integer());
                if (xv < 0.0 || !integer) && be >= bv.abs() {
                    return Err(EvalError::Undefined); // 1/0 or a root at its branch point
                }
                // d(b^x) = x*b^(x-1) db + b^x*log|b| dx: first order, which bounds nothing once
                // the relative change is large (`x^atan2(tan(pi), a)`: the exponent's error
                // spans the branch cut, -pi to pi, where the first order says ±0.2 of 0.03)
                let (rel_b, rel_x) =
                    if bv == 0.0 { (0.0, 0.0) } else { ((xv / bv).abs() * be, bv.abs().ln().abs() * xe) };
                if rel_b > 0.25 || rel_x > 0.25 {
                    return Err(EvalError::Undefined);
                }
                let db = v.abs() * rel_b;
                let dx = if xe == 0.0 { 0.0 } else { v.abs() * rel_x };
                checked(v, db + dx + 4.0 * EPS * v.abs())
            }
            Kind::Call(Func::If, args) => {
                // the condition is decided (error 0) or there is no bound
                let (c, _) = args[0].eval_with_error(env)?;
                if c != 0.0 { args[1].eval_with_error(env) } else { args[2].eval_with_error(env) }
            }
            Kind::Call(Func::Less | Func::LessEq, args) => {
                let (av, ae) = args[0].eval_with_error(env)?;
                let (bv, be) = args[1].eval_with_error(env)?;
                if (av - bv).abs() <= ae + be {
                    return Err(EvalError::Undefined); // the sides' order is not decided
                }
                Ok((self.eval(env)?, 0.0))
            }
            Kind::Call(Func::And | Func::Or, args) => {
                for a in args.iter() {
                    a.eval_with_error(env)?;
                }
                Ok((self.eval(env)?, 0.0))
            }
            Kind::Call(func, args) => {
                let v = self.eval(env)?;
                if v == 0.0 && matches!(func, Func::Exp | Func::Cosh) {
                    // never 0: underflow, the value (and its sign) is lost (`sign(exp(-1517))`)
                    return Err(EvalError::Undefined);
                }
                let mut e = 4.0 * EPS * v.abs();
                for (i, a) in args.iter().enumerate() {
                    let (av, ae) = a.eval_with_error(env)?;
                    if ae == 0.0 {
                        continue;
                    }
                    if matches!(func, Func::Log) && ae >= av.abs() {
                        return Err(EvalError::Undefined);
                    }
                    // the function's change over the argument's error interval
                    let at = |x: f64| {
                        let mut vals: Vec<Expr> = args.to_vec();
                        vals[i] =
                            Expr::num(num_rational::BigRational::from_float(x).ok_or(EvalError::Undefined)?);
                        Expr::call(*func, vals).eval(env)
                    };
                    let (lo, hi) = (at(av - ae), at(av + ae));
                    match (lo, hi) {
                        (Ok(lo), Ok(hi)) => e += (hi - v).abs().max((lo - v).abs()),
                        _ => return Err(EvalError::Undefined),
                    }
                }
                checked(v, e)
            }
        }
    }

    /// The value in complex arithmetic (principal branches), symbols given by `env`.
    /// `abs` and `sign` take the modulus and `z/|z|`; `atan2` needs real arguments.
    pub fn eval_complex(&self, env: &dyn Fn(Symbol) -> Option<Complex64>) -> Result<Complex64, EvalError> {
        let v = match self.kind() {
            Kind::Num(n) => Complex64::new(n.to_f64().ok_or(EvalError::Undefined)?, 0.0),
            Kind::Undefined => return Err(EvalError::Undefined),
            Kind::Pi => Complex64::new(std::f64::consts::PI, 0.0),
            Kind::Sym(s) => env(*s).ok_or(EvalError::Unbound(*s))?,
            Kind::Add(ts) => {
                let mut acc = Complex64::new(0.0, 0.0);
                for t in ts.iter() {
                    acc += t.eval_complex(env)?;
                }
                acc
            }
            Kind::Mul(fs) => {
                let mut acc = Complex64::new(1.0, 0.0);
                for f in fs.iter() {
                    acc *= f.eval_complex(env)?;
                }
                acc
            }
            Kind::Pow(b, x) => {
                let base = b.eval_complex(env)?;
                match x.as_num().and_then(|n| if n.is_integer() { n.to_i32() } else { None }) {
                    Some(k) => base.powi(k),
                    None => base.powc(x.eval_complex(env)?),
                }
            }
            Kind::Call(func, args) => {
                if func.is_vector() {
                    return Err(EvalError::VectorFunction(*func));
                }
                if matches!(func, Func::Step | Func::Min | Func::Max | Func::If) || func.is_condition() {
                    // defined for real values only: the real value where every symbol is real
                    let real = |s: Symbol| env(s).and_then(|z| (z.im == 0.0).then_some(z.re));
                    return self.eval(&real).map(|v| Complex64::new(v, 0.0));
                }
                let a = args[0].eval_complex(env)?;
                match func {
                    Func::Sin => a.sin(),
                    Func::Cos => a.cos(),
                    Func::Tan => a.tan(),
                    Func::Asin => a.asin(),
                    Func::Acos => a.acos(),
                    Func::Atan => a.atan(),
                    Func::Atan2 => {
                        let x = args[1].eval_complex(env)?;
                        if a.im != 0.0 || x.im != 0.0 || (a.re == 0.0 && x.re == 0.0) {
                            return Err(EvalError::Undefined);
                        }
                        Complex64::new(a.re.atan2(x.re), 0.0)
                    }
                    Func::Sinh => a.sinh(),
                    Func::Cosh => a.cosh(),
                    Func::Tanh => a.tanh(),
                    Func::Exp => a.exp(),
                    Func::Log => a.ln(),
                    Func::Abs => Complex64::new(a.norm(), 0.0),
                    Func::Sign => {
                        if a.norm() == 0.0 {
                            Complex64::new(0.0, 0.0)
                        } else {
                            a / a.norm()
                        }
                    }
                    _ => unreachable!("vector and switching functions are taken above"),
                }
            }
        };
        if v.re.is_finite() && v.im.is_finite() { Ok(v) } else { Err(EvalError::Undefined) }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn evaluates_at_a_point() {
        let x = Symbol::new("x");
        let env = |s: Symbol| (s == x).then_some(2.0);
        let e = Expr::sin(Expr::sym(x)) * Expr::sym(x) + Expr::sqrt(Expr::sym(x));
        assert!((e.eval(&env).unwrap() - (2.0f64.sin() * 2.0 + 2.0f64.sqrt())).abs() < 1e-15);
        let cube_root = Expr::pow(Expr::int(-8) * Expr::sym(x), Expr::rational(1, 3));
        assert!((cube_root.eval(&env).unwrap() + 16.0f64.cbrt()).abs() < 1e-12);
        assert_eq!(Expr::div(Expr::one(), Expr::sym(x) - Expr::int(2)).eval(&env), Err(EvalError::Undefined));
        assert_eq!(Expr::var("y").eval(&env), Err(EvalError::Unbound(Symbol::new("y"))));
    }

    /// A power whose base or exponent is known only roughly has no first-order bound: the
    /// soundness test compared `x^atan2(tan(pi), a)` (exponent -pi in f64, its error spanning
    /// the branch cut up to pi) with the exact `x^atan2(0, a)` and saw 0.03 ± 0.2 against 31.
    #[test]
    fn rough_powers_have_no_error_bound() {
        let (x, a) = (Symbol::new("x"), Symbol::new("a"));
        let env = |s: Symbol| {
            Some(if s == x {
                2.985851693921415
            } else if s == a {
                -1.0660109733856706
            } else {
                0.0
            })
        };
        let rough = Expr::pow(
            Expr::sym(x),
            // `tan(pi/3)^2 - 3`: 0, about -4e-16 in f64 (`tan(pi)` is folded to 0 exactly)
            Expr::call(
                Func::Atan2,
                vec![
                    Expr::add(vec![
                        Expr::powi(Expr::call1(Func::Tan, Expr::pi() / Expr::int(3)), 2),
                        Expr::int(-3),
                    ]),
                    Expr::sym(a),
                ],
            ),
        );
        assert_eq!(rough.eval_with_error(&env), Err(EvalError::Undefined));
        let exact = Expr::pow(Expr::sym(x), Expr::call(Func::Atan2, vec![Expr::zero(), Expr::sym(a)]));
        let (v, e) = exact.eval_with_error(&env).unwrap();
        assert!((v - 2.985851693921415f64.powf(std::f64::consts::PI)).abs() <= e && e < 1e-12);
        // a precise base and exponent keep their bound
        let (v, e) = Expr::pow(Expr::sym(x), Expr::rational(1, 3)).eval_with_error(&env).unwrap();
        assert!((v - 2.985851693921415f64.cbrt()).abs() <= e && e < 1e-14);
    }

    /// An underflow loses the value: `sign(exp(1/z^3))` at z = -0.087 evaluates as `sign(0)`,
    /// against the exact 1 (a report of the stress runs); no bound is given there.
    #[test]
    fn underflow_has_no_error_bound() {
        let z = Symbol::new("z");
        let env = |_: Symbol| Some(-0.087);
        let e = Expr::call1(Func::Sign, Expr::call1(Func::Exp, Expr::powi(Expr::sym(z), -3)));
        assert_eq!(e.eval_with_error(&env), Err(EvalError::Undefined));
        assert_eq!(Expr::powi(Expr::sym(z), -400).eval_with_error(&|_| Some(1e3)), Err(EvalError::Undefined));
        assert_eq!(
            (Expr::var("a") * Expr::var("b")).eval_with_error(&|_| Some(1e-200)),
            Err(EvalError::Undefined)
        );
        // an exact zero is no underflow
        assert_eq!(
            (Expr::var("a") * Expr::var("b")).eval_with_error(&|s| Some(if s.name() == "a" {
                0.0
            } else {
                2.0
            })),
            Ok((0.0, 0.0))
        );
    }
}
