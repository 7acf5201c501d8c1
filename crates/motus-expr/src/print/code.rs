//! Source code printers: an expression as an `f64` expression of Rust or a `double`
//! expression of C, for exporting right-hand sides.
//!
//! - Numbers are float literals, exact whenever the rational is a `f64`: `1.0`, `0.5`,
//!   `1e20`. Any other rational is the quotient of two literals, `1.0 / 3.0`, which IEEE
//!   division rounds to the nearest `f64`; it is parenthesised where precedence requires
//!   (`(1.0 / 3.0).sqrt()`, but `x.powf(1.0 / 3.0)`). A literal that is the receiver of a
//!   Rust method carries a type suffix, `2.0_f64.sqrt()`, since `2.0.sqrt()` does not compile.
//! - `pi` is `std::f64::consts::PI` / `M_PI` (C: with glibc, defined unless a strict `-std=c..`
//!   mode is asked for; define `_USE_MATH_DEFINES` on MSVC).
//! - Products are written as quotients, as the text printer reads them: `g * m / l`,
//!   `-1.0 / (2.0 * x)`, rather than multiplying by reciprocals.
//! - Powers: an integer power is `x.powi(n)` in Rust; in C, a power 2 or 3 of a symbol (or
//!   `M_PI`) is repeated multiplication, `x * x`, and every other integer power is
//!   `pow(b, n.0)` (repeating a compound base would evaluate it again). A negative power is a
//!   quotient, `1.0 / x.powi(2)`. `x^(1/2)` is `x.sqrt()` / `sqrt(x)`; other exponents are
//!   `x.powf(p)` / `pow(x, p)`.
//! - Functions: Rust methods (`x.sin()`, `y.atan2(x)`, `x.abs()`, `x.ln()`) and C `math.h`
//!   calls (`sin(x)`, `atan2(y, x)`, `fabs(x)`, `log(x)`). `sign` is exact at zero in both:
//!   Rust's `signum` gives `1.0` at `0.0`, so Rust gets a `match` that evaluates its argument
//!   once, `(match x { v if v > 0.0 => 1.0_f64, v if v < 0.0 => -1.0, _ => 0.0 })`, and C gets
//!   `((double)((x > 0.0) - (x < 0.0)))` (its argument appears twice; it is pure). Both give
//!   `0.0` for NaN.
//! - Vector functions (`dot`, `cross`, `norm`, `unit`) have no scalar code: an error naming
//!   the function.
//!
//! Symbols are named by a caller's closure, [`default_name`] if nothing else is needed; the
//! closure is also the place to avoid a name that is a keyword of the target language.

use num_bigint::BigInt;
use num_rational::BigRational;
use num_traits::{One, Signed, ToPrimitive};

use crate::Symbol;
use crate::expr::{Expr, Func, Kind};
use crate::print::text::{half, quotient};

/// Why an expression has no code.
#[derive(Clone, Debug, PartialEq, Eq, thiserror::Error)]
pub enum CodegenError {
    /// A vector function, which has no scalar value.
    #[error("vector function `{0}` has no scalar code; project it onto a basis first")]
    VectorFunction(Func),
    /// A constant beyond the range of `f64`.
    #[error("constant {0} is out of the range of f64")]
    OutOfRange(BigRational),
    /// The undefined value: refused rather than compiled to a NaN that would go unnoticed.
    #[error("the expression is undefined (a division by zero or a function outside its domain)")]
    Undefined,
}

/// The default variable name of a symbol: `x` is `x`, `x'` is `x_d1`, `x''` is `x_d2`.
pub fn default_name(s: Symbol) -> String {
    match s.order() {
        0 => s.name().to_owned(),
        n => format!("{}_d{n}", s.name()),
    }
}

/// The expression as Rust source of type `f64`, symbols named by `name_of`.
pub fn to_rust(e: &Expr, name_of: &dyn Fn(Symbol) -> String) -> Result<String, CodegenError> {
    Gen { lang: Lang::Rust, name_of }.expr(e).map(|(s, _)| s)
}

/// The expression as C source of type `double` (needs `<math.h>`), symbols named by
/// `name_of`.
pub fn to_c(e: &Expr, name_of: &dyn Fn(Symbol) -> String) -> Result<String, CodegenError> {
    Gen { lang: Lang::C, name_of }.expr(e).map(|(s, _)| s)
}

#[derive(Clone, Copy, PartialEq, Eq)]
enum Lang {
    Rust,
    C,
}

/// Binding strength of generated code, shared by Rust and C.
#[derive(Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Debug)]
enum Prec {
    /// `a + b`, `a - b`.
    Additive,
    /// A chain of `*` and `/` ending in a division: nothing may be multiplied on its right.
    Quotient,
    /// A chain of `*` only.
    Product,
    /// `-a`.
    Unary,
    /// A name, literal, call, method call or parenthesised expression.
    Primary,
}

type Code = Result<(String, Prec), CodegenError>;

struct Gen<'a> {
    lang: Lang,
    name_of: &'a dyn Fn(Symbol) -> String,
}

/// The literal of a `f64`, if the rational is one exactly.
fn exact_f64(n: &BigRational) -> Option<f64> {
    let f = n.to_f64().filter(|f| f.is_finite())?;
    (BigRational::from_float(f).as_ref() == Some(n)).then_some(f)
}

fn float_literal(f: f64, typed: bool) -> String {
    // `Debug` is the shortest text that reads back as the same `f64`, always with a `.` or an
    // exponent, so it is a float literal of Rust and C alike.
    let mut s = format!("{f:?}");
    if typed {
        s.push_str("_f64");
    }
    s
}

fn integer_literal(n: &BigInt, typed: bool) -> Result<String, CodegenError> {
    let f = n.to_f64().filter(|f| f.is_finite());
    f.map(|f| float_literal(f, typed))
        .ok_or_else(|| CodegenError::OutOfRange(BigRational::from_integer(n.clone())))
}

impl Gen<'_> {
    fn at(&self, e: &Expr, min: Prec) -> Result<String, CodegenError> {
        let (s, p) = self.expr(e)?;
        Ok(if p < min { format!("({s})") } else { s })
    }

    /// The receiver of a Rust method call, or the argument of a C call.
    fn operand(&self, e: &Expr) -> Result<String, CodegenError> {
        match (self.lang, e.kind()) {
            (Lang::Rust, Kind::Num(n)) => {
                let (s, p) = self.number(n, true)?;
                Ok(if p < Prec::Primary { format!("({s})") } else { s })
            }
            (Lang::Rust, _) => self.at(e, Prec::Primary),
            (Lang::C, _) => self.at(e, Prec::Additive),
        }
    }

    /// A rational as a literal; `typed` gives the first literal Rust's `_f64` suffix.
    fn number(&self, n: &BigRational, typed: bool) -> Code {
        if let Some(f) = exact_f64(n) {
            let p = if f < 0.0 { Prec::Unary } else { Prec::Primary };
            return Ok((float_literal(f, typed), p));
        }
        let numer = integer_literal(n.numer(), typed);
        let denom = integer_literal(n.denom(), false);
        if let (Ok(numer), Ok(denom)) = (numer, denom) {
            return Ok((format!("{numer} / {denom}"), Prec::Quotient));
        }
        // numerator or denominator beyond f64: the nearest f64 of the ratio, if it has one
        match n.to_f64().filter(|f| f.is_finite() && *f != 0.0) {
            Some(f) => Ok((float_literal(f, typed), if f < 0.0 { Prec::Unary } else { Prec::Primary })),
            None => Err(CodegenError::OutOfRange(n.clone())),
        }
    }

    fn expr(&self, e: &Expr) -> Code {
        match e.kind() {
            Kind::Num(n) => self.number(n, false),
            Kind::Undefined => Err(CodegenError::Undefined),
            Kind::Pi => Ok((
                match self.lang {
                    Lang::Rust => "std::f64::consts::PI",
                    Lang::C => "M_PI",
                }
                .to_owned(),
                Prec::Primary,
            )),
            Kind::Sym(s) => Ok(((self.name_of)(*s), Prec::Primary)),
            Kind::Add(terms) => {
                let mut out = String::new();
                for (i, t) in terms.iter().enumerate() {
                    let (c, _) = t.split_coefficient();
                    if i == 0 {
                        out.push_str(&self.at(t, Prec::Additive)?);
                    } else if c.is_negative() {
                        out.push_str(" - ");
                        out.push_str(&self.at(&Expr::neg(t.clone()), Prec::Quotient)?);
                    } else {
                        out.push_str(" + ");
                        out.push_str(&self.at(t, Prec::Quotient)?);
                    }
                }
                Ok((out, Prec::Additive))
            }
            Kind::Mul(_) => self.quotient(e),
            // a negative power is a quotient, except `0^-n`, which `quotient` keeps as it is
            Kind::Pow(b, x) if x.as_num().is_some_and(Signed::is_negative) && !b.is_zero() => {
                self.quotient(e)
            }
            Kind::Pow(b, x) => self.power(b, x),
            Kind::Call(func, args) => self.call(*func, args),
        }
    }

    fn quotient(&self, e: &Expr) -> Code {
        let q = quotient(e);
        let mut numer = Vec::new();
        if !q.numer_coeff.is_one() || q.numer.is_empty() {
            numer.push(integer_literal(&q.numer_coeff, false)?);
        }
        for f in &q.numer {
            numer.push(self.at(f, Prec::Product)?);
        }
        let mut out = String::new();
        if q.negative {
            out.push('-');
        }
        out.push_str(&numer.join(" * "));
        let mut denom = Vec::new();
        if !q.denom_coeff.is_one() {
            denom.push(integer_literal(&q.denom_coeff, false)?);
        }
        if denom.is_empty() && q.denom.len() == 1 {
            out.push_str(" / ");
            out.push_str(&self.at(&q.denom[0], Prec::Unary)?);
            return Ok((out, Prec::Quotient));
        }
        for f in &q.denom {
            denom.push(self.at(f, Prec::Product)?);
        }
        Ok(match denom.len() {
            0 if numer.len() == 1 && q.negative => (out, Prec::Unary),
            0 => (out, Prec::Product),
            1 => (format!("{out} / {}", denom[0]), Prec::Quotient),
            _ => (format!("{out} / ({})", denom.join(" * ")), Prec::Quotient),
        })
    }

    fn power(&self, b: &Expr, x: &Expr) -> Code {
        let call = |s: String| Ok((s, Prec::Primary));
        let Some(n) = x.as_num() else {
            return match self.lang {
                Lang::Rust => call(format!("{}.powf({})", self.operand(b)?, self.at(x, Prec::Additive)?)),
                Lang::C => call(format!("pow({}, {})", self.operand(b)?, self.at(x, Prec::Additive)?)),
            };
        };
        if *n == half() {
            return match self.lang {
                Lang::Rust => call(format!("{}.sqrt()", self.operand(b)?)),
                Lang::C => call(format!("sqrt({})", self.operand(b)?)),
            };
        }
        let exponent = self.number(n, false)?.0;
        match self.lang {
            Lang::Rust => match n.to_integer().to_i32().filter(|_| n.is_integer()) {
                Some(k) => call(format!("{}.powi({k})", self.operand(b)?)),
                None => call(format!("{}.powf({exponent})", self.operand(b)?)),
            },
            Lang::C => {
                let atom = matches!(b.kind(), Kind::Sym(_) | Kind::Pi);
                match n.to_integer().to_i32().filter(|_| n.is_integer()) {
                    Some(k @ 2..=3) if atom => {
                        let base = self.at(b, Prec::Primary)?;
                        let k = usize::try_from(k).expect("positive");
                        Ok((vec![base; k].join(" * "), Prec::Product))
                    }
                    _ => call(format!("pow({}, {exponent})", self.operand(b)?)),
                }
            }
        }
    }

    fn call(&self, func: Func, args: &[Expr]) -> Code {
        if func.is_vector() {
            return Err(CodegenError::VectorFunction(func));
        }
        let primary = |s: String| Ok((s, Prec::Primary));
        if let Some(code) = self.switching(func, args)? {
            return primary(code);
        }
        match self.lang {
            Lang::Rust => {
                let method = match func {
                    Func::Atan2 => {
                        let (y, x) = (self.operand(&args[0])?, self.at(&args[1], Prec::Additive)?);
                        return primary(format!("{y}.atan2({x})"));
                    }
                    Func::Sign => {
                        let a = self.at(&args[0], Prec::Additive)?;
                        return primary(format!(
                            "(match {a} {{ v if v > 0.0 => 1.0_f64, v if v < 0.0 => -1.0, _ => 0.0 }})"
                        ));
                    }
                    Func::Log => "ln",
                    Func::Abs => "abs",
                    _ => func.name(),
                };
                primary(format!("{}.{method}()", self.operand(&args[0])?))
            }
            Lang::C => {
                let name = match func {
                    Func::Sign => {
                        let a = self.at(&args[0], Prec::Additive)?;
                        return primary(format!("((double)(({a} > 0.0) - ({a} < 0.0)))"));
                    }
                    Func::Abs => "fabs",
                    _ => func.name(),
                };
                let args: Vec<String> = args.iter().map(|a| self.operand(a)).collect::<Result<_, _>>()?;
                primary(format!("{name}({})", args.join(", ")))
            }
        }
    }

    /// `step`, `min`, `max`, `if` and conditions, parenthesised; `None` for other functions.
    /// `if` evaluates only the chosen branch, as the interpreter does.
    fn switching(&self, func: Func, args: &[Expr]) -> Result<Option<String>, CodegenError> {
        let side = |i: usize| self.at(&args[i], Prec::Additive);
        let rust = self.lang == Lang::Rust;
        Ok(Some(match func {
            Func::Step if rust => {
                format!("(match {} {{ v if v > 0.0 => 1.0_f64, v if v < 0.0 => 0.0, _ => 0.5 }})", side(0)?)
            }
            Func::Step => {
                let a = side(0)?;
                format!("(({a} > 0.0) ? 1.0 : (({a} < 0.0) ? 0.0 : 0.5))")
            }
            Func::Min | Func::Max if rust => format!("{}.{func}({})", self.operand(&args[0])?, side(1)?),
            Func::Min | Func::Max => format!("f{func}({}, {})", side(0)?, side(1)?),
            Func::If if rust => format!("(if {} {{ {} }} else {{ {} }})", side(0)?, side(1)?, side(2)?),
            Func::If => format!("({} ? {} : {})", side(0)?, self.operand(&args[1])?, self.operand(&args[2])?),
            Func::Less | Func::LessEq => format!("({} {func} {})", side(0)?, side(1)?),
            Func::And => format!("({} && {})", side(0)?, side(1)?),
            Func::Or => format!("({} || {})", side(0)?, side(1)?),
            _ => return Ok(None),
        }))
    }
}
