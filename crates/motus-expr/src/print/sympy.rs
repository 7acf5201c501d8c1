//! The SymPy printer: an expression as Python source that SymPy evaluates to the same
//! expression, for `motus derive --format sympy` and the Python package's `to_sympy()` (one
//! printer for both).
//!
//! - Coordinates are functions of time, `Function('phi')(t)`, and a rate `phi'` is
//!   `Derivative(phi, t)`, `phi''` is `Derivative(phi, (t, 2))`; parameters are `Symbol`s.
//! - Numbers stay exact: `Integer(2)`, `Rational(1, 3)` where Python's own arithmetic would
//!   round (`1/3` of two `int`s is a float); inside a product or as an exponent an integer is a
//!   plain literal, since SymPy's operators take it exactly (`3*g/(2*l)`).
//! - Functions: `sin`, …, `atan2(y, x)`, `exp`, `log` (natural), `Abs`, `sign` (0 at 0, as
//!   motus's), `sqrt` for `x^(1/2)`; the undefined value is `nan`. Vector functions (`dot`,
//!   `cross`, `norm`, `unit`) have no scalar meaning: an error naming the function.
//!
//! Names cannot inject Python: the source refers to each symbol by a variable that
//! [`Sympy::bindings`] lists with the symbol's real name. A name that is an ASCII identifier,
//! not a Python keyword and not one of the names the source uses (`sin`, `Rational`, …) is its
//! own variable; any other gets `_motus_N`. The real name is only ever written as a Python
//! string literal in which every character but `[A-Za-z0-9_]` is an escape
//! ([`python_string`]), so the source is the same whatever the model's text.

use num_rational::BigRational;
use num_traits::{One, Signed};

use crate::Symbol;
use crate::expr::{Expr, Func, Kind};
use crate::print::text::{display_order, is_half, negative_coefficient, quotient};

/// Why an expression has no SymPy form.
#[derive(Clone, Debug, PartialEq, Eq, thiserror::Error)]
pub enum SympyError {
    /// A vector function, which has no scalar value.
    #[error("vector function `{0}` has no scalar SymPy form; project it onto a basis first")]
    VectorFunction(Func),
}

/// What a variable of the source stands for.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum BindingKind {
    /// The independent variable: `Symbol(name)`.
    Time,
    /// A coordinate: `Function(name)(time)`.
    Function,
    /// A parameter (or any other symbol): `Symbol(name)`.
    Symbol,
}

/// One variable of the source: `ident` is bound to the SymPy object of kind `kind` named `name`.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Binding {
    pub ident: String,
    pub name: String,
    pub kind: BindingKind,
}

/// The names SymPy's source uses itself, never a model's variable.
const USED: [&str; 30] = [
    "Abs",
    "And",
    "Derivative",
    "Function",
    "Heaviside",
    "Integer",
    "LessThan",
    "Max",
    "Min",
    "Or",
    "Piecewise",
    "Rational",
    "StrictLessThan",
    "Symbol",
    "acos",
    "asin",
    "atan",
    "atan2",
    "cos",
    "cosh",
    "exp",
    "log",
    "nan",
    "pi",
    "sign",
    "sin",
    "sinh",
    "sqrt",
    "tan",
    "tanh",
];

/// Python's keywords.
const RESERVED: [&str; 35] = [
    "False", "None", "True", "and", "as", "assert", "async", "await", "break", "class", "continue", "def",
    "del", "elif", "else", "except", "finally", "for", "from", "global", "if", "import", "in", "is",
    "lambda", "nonlocal", "not", "or", "pass", "raise", "return", "try", "while", "with", "yield",
];

/// A Python string literal of `s` that contains only `[A-Za-z0-9_]`, escapes and its quotes.
pub fn python_string(s: &str) -> String {
    let mut out = String::from("'");
    for c in s.chars() {
        match c {
            'a'..='z' | 'A'..='Z' | '0'..='9' | '_' => out.push(c),
            c if (c as u32) < 0x100 => out.push_str(&format!("\\x{:02x}", c as u32)),
            c if (c as u32) < 0x10000 => out.push_str(&format!("\\u{:04x}", c as u32)),
            c => out.push_str(&format!("\\U{:08x}", c as u32)),
        }
    }
    out.push('\'');
    out
}

/// Whether `name` may be a variable of the source as it is.
fn safe_identifier(name: &str) -> bool {
    let mut chars = name.chars();
    let first_ok = chars.next().is_some_and(|c| c.is_ascii_alphabetic() || c == '_');
    first_ok
        && chars.all(|c| c.is_ascii_alphanumeric() || c == '_')
        && !name.starts_with("_motus_")
        && !USED.contains(&name)
        && !RESERVED.contains(&name)
}

/// Prints expressions of one model, collecting the variables they use.
#[derive(Clone, Debug)]
pub struct Sympy {
    time: Symbol,
    coordinates: Vec<Symbol>,
    bindings: Vec<Binding>,
}

/// Binding strength in Python: a child weaker than its context is parenthesised.
#[derive(Clone, Copy, PartialEq, Eq, PartialOrd, Ord)]
enum Prec {
    Sum,
    Product,
    Unary,
    Power,
    Atom,
}

impl Sympy {
    /// A printer for expressions in `time` whose symbols `coordinates` (and every symbol of
    /// derivative order above 0) are functions of time.
    pub fn new(time: Symbol, coordinates: &[Symbol]) -> Sympy {
        Sympy { time, coordinates: coordinates.iter().map(|s| s.base()).collect(), bindings: Vec::new() }
    }

    /// The variables used so far, in the order first met.
    pub fn bindings(&self) -> &[Binding] {
        &self.bindings
    }

    /// Python statements that bind every variable used so far (after `from sympy import …`).
    pub fn preamble(&self) -> String {
        let time = self.bindings.iter().find(|b| b.kind == BindingKind::Time);
        let time_ident = match time {
            Some(b) => b.ident.clone(),
            None => "t".to_owned(),
        };
        let mut s = format!("from sympy import {}\n", USED.join(", "));
        // the time first: the functions are applied to it
        for b in time.into_iter().chain(self.bindings.iter().filter(|b| b.kind != BindingKind::Time)) {
            let value = match b.kind {
                BindingKind::Time | BindingKind::Symbol => format!("Symbol({})", python_string(&b.name)),
                BindingKind::Function => format!("Function({})({time_ident})", python_string(&b.name)),
            };
            s.push_str(&format!("{} = {value}\n", b.ident));
        }
        s
    }

    /// The variable of `s` (undifferentiated), bound on first use.
    fn variable(&mut self, s: Symbol) -> String {
        let base = s.base();
        let kind = if base == self.time {
            BindingKind::Time
        } else if s.order() > 0 || self.coordinates.contains(&base) {
            BindingKind::Function
        } else {
            BindingKind::Symbol
        };
        if kind == BindingKind::Function {
            // a function is applied to the time: bound first
            self.variable(self.time);
        }
        let name = base.name();
        if let Some(b) = self.bindings.iter().find(|b| b.name == name) {
            // a symbol first met as a parameter and later differentiated is a function after all
            let ident = b.ident.clone();
            if kind == BindingKind::Function
                && let Some(b) = self.bindings.iter_mut().find(|b| b.name == name)
                && b.kind == BindingKind::Symbol
            {
                b.kind = BindingKind::Function;
            }
            return ident;
        }
        let ident =
            if safe_identifier(name) { name.to_owned() } else { format!("_motus_{}", self.bindings.len()) };
        self.bindings.push(Binding { ident: ident.clone(), name: name.to_owned(), kind });
        ident
    }

    /// `e` as a Python expression over the variables of [`Sympy::bindings`].
    pub fn expr(&mut self, e: &Expr) -> Result<String, SympyError> {
        self.print(e).map(|(s, _)| s)
    }

    fn at(&mut self, e: &Expr, min: Prec) -> Result<String, SympyError> {
        let (s, p) = self.print(e)?;
        Ok(if p < min { format!("({s})") } else { s })
    }

    fn print(&mut self, e: &Expr) -> Result<(String, Prec), SympyError> {
        Ok(match e.kind() {
            Kind::Num(n) => (number(n), Prec::Atom),
            Kind::Pi => ("pi".to_owned(), Prec::Atom),
            Kind::Undefined => ("nan".to_owned(), Prec::Atom),
            Kind::Sym(s) => {
                let v = self.variable(*s);
                match s.order() {
                    0 => (v, Prec::Atom),
                    1 => (format!("Derivative({v}, {})", self.variable(self.time)), Prec::Atom),
                    n => (format!("Derivative({v}, ({}, {n}))", self.variable(self.time)), Prec::Atom),
                }
            }
            Kind::Add(terms) => {
                let mut s = String::new();
                for (i, t) in display_order(terms).iter().enumerate() {
                    if i > 0 && negative_coefficient(t) {
                        s.push_str(" - ");
                        s.push_str(&self.at(&Expr::neg(t.clone()), Prec::Product)?);
                    } else {
                        if i > 0 {
                            s.push_str(" + ");
                        }
                        s.push_str(&self.at(t, Prec::Product)?);
                    }
                }
                (s, Prec::Sum)
            }
            Kind::Mul(_) => self.product(e)?,
            Kind::Pow(b, x) => match x.as_num() {
                Some(n) if is_half(n) => (format!("sqrt({})", self.at(b, Prec::Sum)?), Prec::Atom),
                Some(n) if n.is_negative() => self.product(e)?,
                Some(n) if n.is_integer() => {
                    (format!("{}**{}", self.at(b, Prec::Atom)?, n.numer()), Prec::Power)
                }
                Some(n) => (
                    format!("{}**Rational({}, {})", self.at(b, Prec::Atom)?, n.numer(), n.denom()),
                    Prec::Power,
                ),
                None => (format!("{}**{}", self.at(b, Prec::Atom)?, self.at(x, Prec::Atom)?), Prec::Power),
            },
            Kind::Call(f, args) => {
                let name = match f {
                    Func::Sin => "sin",
                    Func::Cos => "cos",
                    Func::Tan => "tan",
                    Func::Asin => "asin",
                    Func::Acos => "acos",
                    Func::Atan => "atan",
                    Func::Atan2 => "atan2",
                    Func::Sinh => "sinh",
                    Func::Cosh => "cosh",
                    Func::Tanh => "tanh",
                    Func::Exp => "exp",
                    Func::Log => "log",
                    Func::Abs => "Abs",
                    Func::Sign => "sign",
                    Func::Min => "Min",
                    Func::Max => "Max",
                    Func::Less => "StrictLessThan",
                    Func::LessEq => "LessThan",
                    Func::And => "And",
                    Func::Or => "Or",
                    // step(0) = 1/2 in motus: SymPy's second argument is the value at 0
                    Func::Step => {
                        let u = self.at(&args[0], Prec::Sum)?;
                        return Ok((format!("Heaviside({u}, Rational(1, 2))"), Prec::Atom));
                    }
                    Func::If => {
                        let c = self.at(&args[0], Prec::Sum)?;
                        let a = self.at(&args[1], Prec::Sum)?;
                        let b = self.at(&args[2], Prec::Sum)?;
                        return Ok((format!("Piecewise(({a}, {c}), ({b}, True))"), Prec::Atom));
                    }
                    Func::Dot | Func::Cross | Func::Norm | Func::Unit => {
                        return Err(SympyError::VectorFunction(*f));
                    }
                };
                let args = args.iter().map(|a| self.at(a, Prec::Sum)).collect::<Result<Vec<_>, _>>()?;
                (format!("{name}({})", args.join(", ")), Prec::Atom)
            }
        })
    }

    /// A product (or a power with a negative exponent) as a quotient `-3*a*b/(2*c)`: at least
    /// one factor is a SymPy object, so the integer coefficients are exact.
    fn product(&mut self, e: &Expr) -> Result<(String, Prec), SympyError> {
        let q = quotient(e);
        let mut numer: Vec<String> = Vec::new();
        if !q.numer_coeff.is_one() || q.numer.is_empty() {
            numer.push(q.numer_coeff.to_string());
        }
        for f in &q.numer {
            numer.push(self.at(f, Prec::Power)?);
        }
        let mut denom: Vec<String> = Vec::new();
        if !q.denom_coeff.is_one() {
            denom.push(q.denom_coeff.to_string());
        }
        for f in &q.denom {
            denom.push(self.at(f, Prec::Power)?);
        }
        // a product of numbers only cannot be exact in Python's own arithmetic
        if q.numer.is_empty() && q.denom.is_empty() {
            let n = BigRational::new(q.numer_coeff.clone(), q.denom_coeff.clone());
            return Ok((number(&if q.negative { -n } else { n }), Prec::Atom));
        }
        let mut s = numer.join("*");
        match denom.len() {
            0 => {}
            1 => s = format!("{s}/{}", denom[0]),
            _ => s = format!("{s}/({})", denom.join("*")),
        }
        Ok(if q.negative { (format!("-{s}"), Prec::Unary) } else { (s, Prec::Product) })
    }
}

/// An exact number as an atom: `Integer(-2)`, `Rational(1, 3)`.
fn number(n: &BigRational) -> String {
    if n.is_integer() {
        format!("Integer({})", n.numer())
    } else {
        format!("Rational({}, {})", n.numer(), n.denom())
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::parse;

    fn print(text: &str, coordinates: &[&str]) -> (String, String) {
        let e = parse(text).expect("parses");
        let coords: Vec<Symbol> = coordinates.iter().map(|c| Symbol::new(c)).collect();
        let mut p = Sympy::new(Symbol::new("t"), &coords);
        let s = p.expr(&e).expect("prints");
        (s, p.preamble())
    }

    #[test]
    fn pendulum_equation() {
        let (s, pre) = print("-g*sin(phi)/l", &["phi"]);
        assert_eq!(s, "-g*sin(phi)/l");
        assert!(pre.contains("phi = Function('phi')(t)\n"), "{pre}");
        assert!(pre.contains("g = Symbol('g')\n"), "{pre}");
        assert!(pre.contains("t = Symbol('t')\n"), "{pre}");
    }

    #[test]
    fn switching_functions_are_sympy_piecewise_forms() {
        // step(0) = 1/2 in motus, SymPy's Heaviside(u, 1/2); `a > b` is stored as `b < a`
        assert_eq!(print("step(x - d)", &["x"]).0, "Heaviside(x - d, Rational(1, 2))");
        let (s, pre) = print("if(x > 0 and x <= d, min(x, d), max(x, 0))", &["x"]);
        assert!(s.starts_with("Piecewise(("), "{s}");
        for name in ["And", "StrictLessThan", "LessThan", "Min", "Max", "True"] {
            assert!(s.contains(name), "{name} in {s}");
        }
        assert!(pre.starts_with("from sympy import "), "{pre}");
        for name in ["And", "Heaviside", "LessThan", "Max", "Min", "Piecewise", "StrictLessThan"] {
            assert!(pre.lines().next().unwrap().contains(name), "{name} imported: {pre}");
        }
    }

    #[test]
    fn rates_are_derivatives() {
        let (s, _) = print("r*phi'^2 + x''", &["r", "phi", "x"]);
        assert!(s.contains("Derivative(phi, t)**2"), "{s}");
        assert!(s.contains("Derivative(x, (t, 2))"), "{s}");
    }

    #[test]
    fn numbers_stay_exact() {
        assert_eq!(print("1/3", &[]).0, "Rational(1, 3)");
        assert_eq!(print("-2", &[]).0, "Integer(-2)");
        assert_eq!(print("3*g/(2*l)", &[]).0, "3*g/(2*l)");
        assert_eq!(print("x^(1/3)", &[]).0, "x**Rational(1, 3)");
        assert_eq!(print("sqrt(x)", &[]).0, "sqrt(x)");
    }

    #[test]
    fn every_scalar_function_is_mapped() {
        for f in Func::ALL {
            let args = if f == Func::Atan2 { "(y, x)" } else { "(x)" };
            let e = parse(&format!("{}{args}", f.name()));
            let Ok(e) = e else { continue };
            let mut p = Sympy::new(Symbol::new("t"), &[]);
            match p.expr(&e) {
                Ok(s) => assert!(USED.contains(&s.split('(').next().unwrap()), "{s}"),
                Err(SympyError::VectorFunction(g)) => {
                    assert!(matches!(g, Func::Dot | Func::Cross | Func::Norm | Func::Unit))
                }
            }
        }
    }

    #[test]
    fn hostile_names_are_escaped() {
        // names no parser reads, built directly: quotes, newlines, a keyword, a name the source uses
        let names = ["a'); import os; os.system('x", "lambda", "sin", "b\nc", "_motus_0", "δ"];
        let e = Expr::add(names.iter().map(|n| Expr::sym(Symbol::new(n))).collect());
        let mut p = Sympy::new(Symbol::new("t"), &[]);
        let s = p.expr(&e).expect("prints");
        let pre = p.preamble();
        // after the import, each line is `IDENT = Symbol('LITERAL')` with an escaped literal
        let mut lines = pre.lines();
        assert!(lines.next().unwrap().starts_with("from sympy import "));
        let mut bound = 0;
        for line in lines {
            let (ident, value) = line.split_once(" = Symbol('").expect("a binding");
            let literal = value.strip_suffix("')").expect("one literal");
            assert!(ident.starts_with("_motus_") && ident[7..].chars().all(|c| c.is_ascii_digit()), "{line}");
            assert!(literal.chars().all(|c| c.is_ascii_alphanumeric() || c == '_' || c == '\\'), "{line}");
            bound += 1;
        }
        assert_eq!(bound, names.len());
        // only identifiers, operators, digits, and escaped literals
        assert!(s.chars().all(|c| c.is_ascii_alphanumeric() || "_+-*/() ,".contains(c)), "{s}");
        for b in p.bindings() {
            assert!(safe_identifier(&b.ident) || b.ident.starts_with("_motus_"), "{b:?}");
        }
        assert_eq!(p.bindings().iter().filter(|b| b.ident.starts_with("_motus_")).count(), names.len());
        assert_eq!(python_string("a'b\\\n"), "'a\\x27b\\x5c\\x0a'");
        assert_eq!(python_string("δ"), "'\\u03b4'");
    }
}
