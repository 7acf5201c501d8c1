//! Dimensions: the units a parameter declares (`unit = "m/s^2"`) read as a dimension over the
//! SI base dimensions mass, length, time and current, and the dimension of every expression
//! of the model checked against what its place needs (a force is `kg*m/s^2`).
//!
//! Only dimensions are compared, never scale factors: `ft` and `m` are both lengths. A name
//! whose dimension is not known (a parameter without a unit, an unknown reaction) matches
//! anything, so a model that declares no units is never rejected; the check applies where the
//! units make it decidable. Angles (`rad`, `deg`) are dimensionless.

use std::ops::{Div, Mul};

use motus_expr::{Ast, AstKind, BinOp, Callee, Func, Span};

/// A dimension: exponents of mass, length, time and current, each doubled (so that a square
/// root of any dimension is one).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub struct Dim([i32; 4]);

const NAMES: [&str; 4] = ["kg", "m", "s", "A"];

impl Dim {
    pub const NONE: Dim = Dim([0; 4]);
    pub const MASS: Dim = Dim([2, 0, 0, 0]);
    pub const LENGTH: Dim = Dim([0, 2, 0, 0]);
    pub const TIME: Dim = Dim([0, 0, 2, 0]);
    pub const CURRENT: Dim = Dim([0, 0, 0, 2]);

    /// `self^(num/den)`, when the result is a dimension (half-integer exponents).
    pub fn pow(self, num: i64, den: i64) -> Option<Dim> {
        let mut out = [0; 4];
        for (o, e) in out.iter_mut().zip(self.0) {
            let scaled = i64::from(e) * num;
            if scaled % den != 0 {
                return None;
            }
            *o = i32::try_from(scaled / den).ok()?;
        }
        Some(Dim(out))
    }

    /// The force dimension, `kg*m/s^2`.
    pub fn force() -> Dim {
        Dim::MASS.mul(Dim::LENGTH).div(Dim::TIME).div(Dim::TIME)
    }

    pub fn is_none(self) -> bool {
        self == Dim::NONE
    }
}

impl Mul for Dim {
    type Output = Dim;
    fn mul(self, o: Dim) -> Dim {
        Dim(std::array::from_fn(|i| self.0[i] + o.0[i]))
    }
}

impl Div for Dim {
    type Output = Dim;
    fn div(self, o: Dim) -> Dim {
        Dim(std::array::from_fn(|i| self.0[i] - o.0[i]))
    }
}

impl std::fmt::Display for Dim {
    /// In SI base units: `kg*m/s^2`, `1/s`, `1` for a dimensionless quantity.
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        let power = |name: &str, e: i32| {
            let e = e.abs();
            match (e % 2, e / 2) {
                (0, 1) => name.to_owned(),
                (0, n) => format!("{name}^{n}"),
                _ => format!("{name}^({e}/2)"),
            }
        };
        let up: Vec<String> = (0..4).filter(|&i| self.0[i] > 0).map(|i| power(NAMES[i], self.0[i])).collect();
        let down: Vec<String> =
            (0..4).filter(|&i| self.0[i] < 0).map(|i| power(NAMES[i], self.0[i])).collect();
        let num = if up.is_empty() { "1".to_owned() } else { up.join("*") };
        match down.len() {
            0 => write!(f, "{num}"),
            1 => write!(f, "{num}/{}", down[0]),
            _ => write!(f, "{num}/({})", down.join("*")),
        }
    }
}

/// The dimension of a unit name.
fn unit_dim(name: &str) -> Option<Dim> {
    let (m, l, t, i) = (Dim::MASS, Dim::LENGTH, Dim::TIME, Dim::CURRENT);
    let force = Dim::force();
    let energy = force.mul(l);
    Some(match name {
        "kg" | "g" | "mg" | "t_metric" | "slug" => m,
        "m" | "cm" | "mm" | "km" | "um" | "nm" | "ft" | "in" | "yd" | "mi" => l,
        "s" | "ms" | "us" | "min" | "h" | "hr" | "day" => t,
        "N" | "kN" | "lb" | "lbf" | "dyn" => force,
        "J" | "kJ" | "erg" => energy,
        "W" | "kW" => energy.div(t),
        "Pa" | "kPa" | "psi" => force.div(l).div(l),
        "Hz" | "rpm" => Dim::NONE.div(t),
        "rad" | "deg" | "rev" | "1" => Dim::NONE,
        "A" => i,
        "C" => i.mul(t),
        "V" => energy.div(t).div(i),
        "T" => m.div(t).div(t).div(i),
        "ohm" => energy.div(t).div(i).div(i),
        _ => return None,
    })
}

/// Units the reader knows, for messages.
pub const KNOWN_UNITS: &str =
    "kg g slug m cm mm km ft in mi s ms min h N kN lb lbf J W Pa Hz rpm rad deg rev A C V T ohm";

/// Why a unit string is not one.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct UnitError {
    /// Byte range in the unit string.
    pub at: (usize, usize),
    pub message: String,
}

/// Read a unit such as `N*m^2/C^2`, `kg/s`, `1/m`, `m/s^2`, `(kg*m)/s^2`.
pub fn parse_unit(text: &str) -> Result<Dim, UnitError> {
    let mut p = UnitParser { s: text.as_bytes(), at: 0 };
    p.skip();
    if p.at == p.s.len() {
        return Ok(Dim::NONE);
    }
    let d = p.product()?;
    p.skip();
    if p.at != p.s.len() {
        return Err(UnitError { at: (p.at, p.s.len()), message: "unexpected text in the unit".into() });
    }
    Ok(d)
}

struct UnitParser<'a> {
    s: &'a [u8],
    at: usize,
}

impl UnitParser<'_> {
    fn skip(&mut self) {
        while self.at < self.s.len() && self.s[self.at] == b' ' {
            self.at += 1;
        }
    }

    fn peek(&mut self) -> Option<u8> {
        self.skip();
        self.s.get(self.at).copied()
    }

    fn product(&mut self) -> Result<Dim, UnitError> {
        let mut d = self.power()?;
        loop {
            match self.peek() {
                Some(b'*') | Some(b'.') => {
                    self.at += 1;
                    d = d.mul(self.power()?);
                }
                Some(b'/') => {
                    self.at += 1;
                    d = d.div(self.power()?);
                }
                _ => return Ok(d),
            }
        }
    }

    fn power(&mut self) -> Result<Dim, UnitError> {
        let base = self.atom()?;
        if self.peek() != Some(b'^') {
            return Ok(base);
        }
        self.at += 1;
        self.skip();
        let start = self.at;
        let paren = self.peek() == Some(b'(');
        if paren {
            self.at += 1;
        }
        let num = self.integer()?;
        // a fraction only in parentheses: `m^2/s` is m^2 over s
        let den = if paren && self.peek() == Some(b'/') {
            self.at += 1;
            self.integer()?
        } else {
            1
        };
        if paren {
            if self.peek() != Some(b')') {
                return Err(UnitError {
                    at: (start, self.at),
                    message: "unclosed `(` in the exponent".into(),
                });
            }
            self.at += 1;
        }
        base.pow(num, den).ok_or(UnitError {
            at: (start, self.at),
            message: "only integer and half-integer powers of units are dimensions".into(),
        })
    }

    fn integer(&mut self) -> Result<i64, UnitError> {
        self.skip();
        let start = self.at;
        if self.s.get(self.at) == Some(&b'-') {
            self.at += 1;
        }
        while self.at < self.s.len() && self.s[self.at].is_ascii_digit() {
            self.at += 1;
        }
        std::str::from_utf8(&self.s[start..self.at])
            .ok()
            .and_then(|t| t.parse().ok())
            .filter(|n: &i64| n.abs() <= 64)
            .ok_or(UnitError {
                at: (start, self.at.max(start + 1)),
                message: "expected an integer exponent".into(),
            })
    }

    fn atom(&mut self) -> Result<Dim, UnitError> {
        self.skip();
        let start = self.at;
        match self.s.get(self.at) {
            Some(b'(') => {
                self.at += 1;
                let d = self.product()?;
                if self.peek() != Some(b')') {
                    return Err(UnitError { at: (start, self.at), message: "unclosed `(`".into() });
                }
                self.at += 1;
                Ok(d)
            }
            Some(c) if c.is_ascii_alphanumeric() => {
                while self.at < self.s.len()
                    && (self.s[self.at].is_ascii_alphanumeric() || self.s[self.at] == b'_')
                {
                    self.at += 1;
                }
                let name = std::str::from_utf8(&self.s[start..self.at]).unwrap_or("");
                unit_dim(name)
                    .ok_or(UnitError { at: (start, self.at), message: format!("unknown unit `{name}`") })
            }
            _ => Err(UnitError {
                at: (start, (start + 1).min(self.s.len())),
                message: "expected a unit".into(),
            }),
        }
    }
}

/// A dimension mismatch in an expression: the part, its dimension and what was expected.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Mismatch {
    pub span: Span,
    pub found: Dim,
    pub expected: Dim,
    /// What the place needs (`a force`, `the argument of sin`, `terms of one dimension`).
    pub what: &'static str,
}

/// The dimension of `ast`, `None` when it involves a name of unknown dimension; `dim_of`
/// gives each name's (vector names included: `i` is dimensionless, `pos` a length).
pub fn dimension(ast: &Ast, dim_of: &dyn Fn(&AstKind) -> Option<Dim>) -> Result<Option<Dim>, Mismatch> {
    let dimensionless = |a: &Ast, what: &'static str| -> Result<(), Mismatch> {
        match dimension(a, dim_of)? {
            Some(d) if !d.is_none() => Err(Mismatch { span: a.span, found: d, expected: Dim::NONE, what }),
            _ => Ok(()),
        }
    };
    Ok(match &ast.kind {
        // 0 has every dimension (`z - 0`, `0*k`)
        AstKind::Num(n) if n.numer().bits() == 0 => None,
        AstKind::Num(_) | AstKind::Pi => Some(Dim::NONE),
        AstKind::Sym(_) => dim_of(&ast.kind),
        AstKind::Neg(a) => dimension(a, dim_of)?,
        AstKind::Sum(terms) => {
            let mut so_far: Option<Dim> = None;
            for t in terms {
                match (so_far, dimension(&t.ast, dim_of)?) {
                    (Some(x), Some(y)) if x != y => {
                        // the term that differs from what came before
                        return Err(Mismatch {
                            span: t.ast.span,
                            found: y,
                            expected: x,
                            what: "terms of one dimension",
                        });
                    }
                    (None, d) => so_far = d,
                    _ => {}
                }
            }
            so_far
        }
        AstKind::Product(factors) => {
            let mut product = Some(Dim::NONE);
            for f in factors {
                let d = dimension(&f.ast, dim_of)?;
                product = match (product, d) {
                    (Some(x), Some(y)) if f.op == BinOp::Div => Some(x.div(y)),
                    (Some(x), Some(y)) => Some(x.mul(y)),
                    _ => None,
                };
            }
            product
        }
        AstKind::Pow(a, b) => {
            let base = dimension(a, dim_of)?;
            match &b.kind {
                AstKind::Num(n) => {
                    let (num, den) = (n.numer().try_into().ok(), n.denom().try_into().ok());
                    match (base, num, den) {
                        (Some(d), Some(num), Some(den)) => d.pow(num, den),
                        _ => None,
                    }
                }
                AstKind::Neg(inner) if matches!(inner.kind, AstKind::Num(_)) => {
                    let AstKind::Num(n) = &inner.kind else { unreachable!() };
                    let (num, den): (Option<i64>, Option<i64>) =
                        (n.numer().try_into().ok(), n.denom().try_into().ok());
                    match (base, num, den) {
                        (Some(d), Some(num), Some(den)) => d.pow(-num, den),
                        _ => None,
                    }
                }
                _ => {
                    // a symbolic exponent: both must be dimensionless
                    dimensionless(b, "a dimensionless exponent")?;
                    dimensionless(a, "a dimensionless base (the exponent is not a number)")?;
                    Some(Dim::NONE)
                }
            }
        }
        AstKind::Call { func, args } => match func {
            Callee::Sqrt => dimension(&args[0], dim_of)?.and_then(|d| d.pow(1, 2)),
            Callee::Func(f) => match f {
                Func::Abs | Func::Norm => dimension(&args[0], dim_of)?,
                Func::Sign | Func::Unit => {
                    dimension(&args[0], dim_of)?;
                    Some(Dim::NONE)
                }
                Func::Dot | Func::Cross => match (dimension(&args[0], dim_of)?, dimension(&args[1], dim_of)?)
                {
                    (Some(x), Some(y)) => Some(x.mul(y)),
                    _ => None,
                },
                // switching functions: sides compared, and branches, in one dimension
                Func::Step => {
                    dimension(&args[0], dim_of)?;
                    Some(Dim::NONE)
                }
                Func::Min | Func::Max | Func::Less | Func::LessEq | Func::If => {
                    let first = usize::from(*f == Func::If);
                    if first == 1 {
                        dimension(&args[0], dim_of)?;
                    }
                    let (x, y) = (dimension(&args[first], dim_of)?, dimension(&args[first + 1], dim_of)?);
                    if let (Some(x), Some(y)) = (x, y)
                        && x != y
                    {
                        return Err(Mismatch {
                            span: args[first + 1].span,
                            found: y,
                            expected: x,
                            what: "both sides in one dimension",
                        });
                    }
                    if f.is_condition() { Some(Dim::NONE) } else { x.or(y) }
                }
                Func::And | Func::Or => {
                    dimension(&args[0], dim_of)?;
                    dimension(&args[1], dim_of)?;
                    Some(Dim::NONE)
                }
                Func::Atan2 => {
                    match (dimension(&args[0], dim_of)?, dimension(&args[1], dim_of)?) {
                        (Some(x), Some(y)) if x != y => {
                            return Err(Mismatch {
                                span: args[1].span,
                                found: y,
                                expected: x,
                                what: "the arguments of atan2 in one dimension",
                            });
                        }
                        _ => {}
                    }
                    Some(Dim::NONE)
                }
                _ => {
                    dimensionless(&args[0], "a dimensionless argument")?;
                    Some(Dim::NONE)
                }
            },
        },
    })
}

/// Check that `ast` has dimension `expected` (or an unknown one); a sum is checked term by
/// term so that the message names the offending term.
pub fn check(
    ast: &Ast,
    expected: Dim,
    what: &'static str,
    dim_of: &dyn Fn(&AstKind) -> Option<Dim>,
) -> Result<(), Mismatch> {
    let mut terms = Vec::new();
    collect_terms(ast, &mut terms);
    for term in terms {
        if let Some(found) = dimension(term, dim_of)?
            && found != expected
        {
            return Err(Mismatch { span: term.span, found, expected, what });
        }
    }
    Ok(())
}

/// The terms of a sum (through negations), without recursion.
fn collect_terms<'a>(ast: &'a Ast, out: &mut Vec<&'a Ast>) {
    let mut stack = vec![ast];
    while let Some(node) = stack.pop() {
        match &node.kind {
            AstKind::Sum(terms) => stack.extend(terms.iter().rev().map(|t| &t.ast)),
            AstKind::Neg(a) => stack.push(a),
            _ => out.push(node),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn units() {
        assert_eq!(parse_unit("kg").unwrap(), Dim::MASS);
        assert_eq!(parse_unit("N").unwrap(), Dim::force());
        assert_eq!(parse_unit("kg*m/s^2").unwrap(), Dim::force());
        assert_eq!(parse_unit("(kg*m)/s^2").unwrap(), Dim::force());
        assert_eq!(parse_unit("lb").unwrap(), parse_unit("slug*ft/s^2").unwrap());
        assert_eq!(parse_unit("1/m").unwrap(), Dim::NONE.div(Dim::LENGTH));
        assert_eq!(parse_unit("rad/s").unwrap(), Dim::NONE.div(Dim::TIME));
        assert_eq!(parse_unit("").unwrap(), Dim::NONE);
        assert_eq!(parse_unit("m^(1/2)").unwrap(), Dim([0, 1, 0, 0]));
        // N m^2/C^2 times C^2/m^2 is a force
        let k = parse_unit("N*m^2/C^2").unwrap();
        assert_eq!(k.mul(parse_unit("C^2/m^2").unwrap()), Dim::force());
        assert_eq!(parse_unit("V/m").unwrap().mul(parse_unit("C").unwrap()), Dim::force(), "qE");
        assert_eq!(parse_unit("T").unwrap().mul(parse_unit("C*m/s").unwrap()), Dim::force(), "q v B");
        let e = parse_unit("kg/sec").unwrap_err();
        assert_eq!((e.at, e.message.as_str()), ((3, 6), "unknown unit `sec`"));
        assert!(parse_unit("m^x").is_err());
        assert!(parse_unit("m^(1/3)").is_err());
        assert!(parse_unit("kg m").is_err());
        assert!(parse_unit("(kg").is_err());
    }

    #[test]
    fn display() {
        assert_eq!(Dim::force().to_string(), "kg*m/s^2");
        assert_eq!(Dim::NONE.to_string(), "1");
        assert_eq!(Dim::NONE.div(Dim::TIME).to_string(), "1/s");
        assert_eq!(Dim::MASS.div(Dim::TIME).div(Dim::LENGTH).to_string(), "kg/(m*s)");
        assert_eq!(Dim([0, 1, 0, 0]).to_string(), "m^(1/2)");
    }
}
