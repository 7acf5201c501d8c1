//! The LaTeX printer, for reports and `motus derive --format latex`.
//!
//! Output is math-mode LaTeX (no surrounding `$`), needing `amsmath` only for `\dddot`.
//!
//! Conventions, chosen to read like a mechanics textbook:
//!
//! - Symbols: time derivatives as dots (`x'` is `\dot{x}`, `phi''` is `\ddot{\phi}`, order 3
//!   `\dddot{x}`, order 4 and up `x^{(4)}`); Greek names as letters (`phi` is `\phi`,
//!   `Omega` is `\Omega`, also `varphi`, `vartheta`, `varepsilon`, …; `omicron` is `o`, as
//!   LaTeX has no `\omicron`); the part after the first underscore, or trailing digits, as a
//!   subscript (`e_phi` is `e_{\phi}`, `m0` is `m_{0}`), with the dots over the main letter
//!   (`e_r'` is `\dot{e}_{r}`); other names of more than one letter as `\mathrm{name}`.
//! - Products by juxtaposition: factors separated by one space (`g m`, `2 x`), except that a
//!   factor starting with a digit follows a `\cdot` (`2 \cdot 3^{x}`), and an operator-style
//!   function (`\sin`, `\ln`, `\arctan`, …) is attached with no space (`r\cos\theta`).
//!   Operator-style functions are moved to the end of their product, where nothing follows
//!   them that could be read as part of their argument: `x e^{y}\sin\phi`, never
//!   `\sin\phi x`.
//! - Quotients as `\frac{numer}{denom}`; when the numerator has both operator-style functions
//!   and other factors, the functions stand after the fraction: `-g*sin(phi)/l` is
//!   `-\frac{g}{l}\sin\phi`, while `sin(phi)/l` is `\frac{\sin\phi}{l}`.
//! - Powers `x^{2}`; `x^(1/2)` as `\sqrt{x}`, `x^(1/q)` as `\sqrt[q]{x}`; other rational
//!   exponents written inline with a slash, `x^{3/2}` (a `\frac` in a superscript is too small
//!   to read); a compound base in `\left(…\right)`; a positive integer power of a trigonometric,
//!   hyperbolic or logarithm function on the function name, `\sin^{2}x`.
//! - Functions: `\sin\phi` when the argument is a single symbol (or `pi`, or a natural number:
//!   `\ln 2`), `\sin\left(2 x\right)` otherwise; `exp(x)` as `e^{x}`, `log` as `\ln`, `asin` as `\arcsin`,
//!   `atan2(y, x)` as `\operatorname{atan2}\left(y, x\right)`, `abs(x)` as `\left|x\right|`,
//!   `sign` as `\operatorname{sign}`; `dot(a, b)` as `a \cdot b`, `cross(a, b)` as
//!   `a \times b` (parenthesised as a factor of a larger product), `norm(a)` as
//!   `\lVert a \rVert`, `unit(a)` as `\hat{a}` (`\widehat{…}` for a compound argument).
//! - Sums in the text printer's order (highest time derivative first, then highest degree,
//!   and a positive term first where there is one: `1 - \zeta^{2}`, not `-\zeta^{2} + 1`).
//! - `pi` is `\pi`; a term with a negative coefficient is a subtraction; parentheses are
//!   `\left( \right)`.

use num_bigint::BigInt;
use num_rational::BigRational;
use num_traits::{One, Signed};

use crate::Symbol;
use crate::expr::{Expr, Func, Kind};
use crate::print::layout::{
    bare_operator_argument, bare_power_base, condition_side_grouped, fraction, is_operator_factor,
    is_quotient, operator_name, positive_integer, power_on_name, product, sum_terms,
    vector_operand_bracketed,
};
use crate::print::text::half;

/// The expression as LaTeX math (see the module documentation for the conventions).
pub fn to_latex(e: &Expr) -> String {
    let mut out = String::new();
    write_expr(&mut out, e);
    out
}

/// The LaTeX of a symbol: `phi''` is `\ddot{\phi}`, `e_r` is `e_{r}`, `m0'` is `\dot{m}_{0}`.
pub fn symbol_latex(s: Symbol) -> String {
    let (head, sub) = split_name(s.name());
    let mut out = match s.order() {
        0 => head,
        1 => format!("\\dot{{{head}}}"),
        2 => format!("\\ddot{{{head}}}"),
        3 => format!("\\dddot{{{head}}}"),
        _ => head,
    };
    if let Some(sub) = sub {
        out.push_str("_{");
        out.push_str(&sub);
        out.push('}');
    }
    if s.order() >= 4 {
        out.push_str(&format!("^{{({})}}", s.order()));
    }
    out
}

/// A name as (main letter, subscript), both already LaTeX.
fn split_name(name: &str) -> (String, Option<String>) {
    if let Some(i) = name.find('_')
        && i > 0
        && i + 1 < name.len()
    {
        let (head, rest) = (&name[..i], &name[i + 1..]);
        let (sub_head, sub_sub) = split_name(rest);
        let sub = match sub_sub {
            Some(s) => format!("{sub_head}_{{{s}}}"),
            None => sub_head,
        };
        return (name_latex(head), Some(sub));
    }
    let digits = name.len() - name.trim_end_matches(|c: char| c.is_ascii_digit()).len();
    if digits > 0 && digits < name.len() {
        let (head, sub) = name.split_at(name.len() - digits);
        return (name_latex(head), Some(sub.to_owned()));
    }
    (name_latex(name), None)
}

/// Names of Greek letters that LaTeX writes as `\name`.
const GREEK: &str = "alpha beta gamma delta epsilon zeta eta theta iota kappa lambda mu nu xi pi rho \
    sigma tau upsilon phi chi psi omega varepsilon vartheta varpi varrho varsigma varphi \
    Gamma Delta Theta Lambda Xi Pi Sigma Upsilon Phi Psi Omega";

/// A name without subscript: a Greek letter, a single character, digits, or `\mathrm{name}`.
fn name_latex(name: &str) -> String {
    if GREEK.split_whitespace().any(|g| g == name) {
        return format!("\\{name}");
    }
    if name == "omicron" {
        return "o".to_owned();
    }
    if name.chars().count() == 1 || name.chars().all(|c| c.is_ascii_digit()) {
        return name.to_owned();
    }
    format!("\\mathrm{{{}}}", name.replace('_', "\\_"))
}

/// The LaTeX of an operator-style function's name: `\sin`, `\ln`, `\operatorname{sign}`.
fn operator(func: Func) -> Option<String> {
    operator_name(func).map(|name| match func {
        Func::Sign => format!("\\operatorname{{{name}}}"),
        _ => format!("\\{name}"),
    })
}

fn parenthesised(out: &mut String, e: &Expr) {
    out.push_str("\\left(");
    write_expr(out, e);
    out.push_str("\\right)");
}

fn write_number(out: &mut String, n: &BigRational) {
    if n.is_negative() {
        out.push('-');
    }
    if n.is_integer() {
        out.push_str(&n.numer().abs().to_string());
    } else {
        out.push_str(&format!("\\frac{{{}}}{{{}}}", n.numer().abs(), n.denom()));
    }
}

fn write_expr(out: &mut String, e: &Expr) {
    match e.kind() {
        Kind::Num(n) => write_number(out, n),
        Kind::Pi => out.push_str("\\pi"),
        Kind::Undefined => out.push_str("\\text{undefined}"),
        Kind::Sym(s) => out.push_str(&symbol_latex(*s)),
        Kind::Add(terms) => {
            for (i, term) in sum_terms(terms).iter().enumerate() {
                if term.minus {
                    out.push_str(if i == 0 { "-" } else { " - " });
                } else if i > 0 {
                    out.push_str(" + ");
                }
                if term.bracketed {
                    parenthesised(out, &term.shown);
                } else {
                    write_expr(out, &term.shown);
                }
            }
        }
        Kind::Mul(_) => write_quotient(out, e),
        Kind::Pow(..) if is_quotient(e) => write_quotient(out, e),
        Kind::Pow(b, x) => write_power(out, b, x),
        Kind::Call(func, args) => write_call(out, *func, args, None),
    }
}

/// A product, possibly a fraction, laid out by [`fraction`].
fn write_quotient(out: &mut String, e: &Expr) {
    let q = fraction(e);
    if q.negative {
        out.push('-');
    }
    let Some((denom_coeff, denom)) = &q.denom else {
        return write_product(out, &q.numer_coeff, &q.numer, false);
    };
    out.push_str("\\frac{");
    write_product(out, &q.numer_coeff, &q.numer, true);
    out.push_str("}{");
    write_product(out, denom_coeff, denom, true);
    out.push('}');
    for f in &q.after {
        write_expr(out, f);
    }
}

/// A [`product`], juxtaposed: `r\cos\theta` (an operator attached), `2 \cdot 3^{x}` (a
/// factor starting with a digit after a `\cdot`), `g m` otherwise.
fn write_product(out: &mut String, coeff: &BigInt, factors: &[Expr], in_fraction: bool) {
    let layout = product(coeff, factors, in_fraction);
    let mut first = true;
    if let Some(c) = layout.coefficient {
        out.push_str(&c.to_string());
        first = false;
    }
    for (f, bracketed) in layout.factors {
        let mut piece = String::new();
        if bracketed {
            parenthesised(&mut piece, f);
        } else {
            write_expr(&mut piece, f);
        }
        if !first {
            if is_operator_factor(f) {
                // attached: `r\cos\theta`
            } else if piece.starts_with(|c: char| c.is_ascii_digit()) {
                out.push_str(" \\cdot ");
            } else {
                out.push(' ');
            }
        }
        first = false;
        out.push_str(&piece);
    }
}

fn write_power(out: &mut String, b: &Expr, x: &Expr) {
    if let Some(n) = x.as_num() {
        if *n == half() {
            out.push_str("\\sqrt{");
            write_expr(out, b);
            out.push('}');
            return;
        }
        if n.numer().is_one() && n.denom() > &BigInt::from(2) {
            out.push_str(&format!("\\sqrt[{}]{{", n.denom()));
            write_expr(out, b);
            out.push('}');
            return;
        }
    }
    if let Kind::Call(f, args) = b.kind()
        && power_on_name(*f)
        && positive_integer(x).is_some()
    {
        write_call(out, *f, args, Some(x));
        return;
    }
    if bare_power_base(b) {
        write_expr(out, b);
    } else {
        parenthesised(out, b);
    }
    out.push_str("^{");
    match x.as_num() {
        Some(n) if !n.is_integer() => {
            out.push_str(&format!("{}/{}", n.numer(), n.denom()));
        }
        _ => write_expr(out, x),
    }
    out.push('}');
}

/// A call; `power` is a positive integer power written on an operator's name.
fn write_call(out: &mut String, func: Func, args: &[Expr], power: Option<&Expr>) {
    if let Some(name) = operator(func) {
        out.push_str(&name);
        if let Some(p) = power {
            out.push_str("^{");
            write_expr(out, p);
            out.push('}');
        }
        let arg = &args[0];
        if bare_operator_argument(arg) {
            let mut bare = String::new();
            write_expr(&mut bare, arg);
            if power.is_none() && !bare.starts_with('\\') {
                out.push(' ');
            }
            out.push_str(&bare);
        } else {
            parenthesised(out, arg);
        }
        return;
    }
    match func {
        Func::Exp => {
            out.push_str("e^{");
            write_expr(out, &args[0]);
            out.push('}');
        }
        Func::Atan2 => {
            out.push_str("\\operatorname{atan2}\\left(");
            write_expr(out, &args[0]);
            out.push_str(", ");
            write_expr(out, &args[1]);
            out.push_str("\\right)");
        }
        Func::Abs => {
            out.push_str("\\left|");
            write_expr(out, &args[0]);
            out.push_str("\\right|");
        }
        Func::Norm => {
            out.push_str("\\lVert ");
            write_expr(out, &args[0]);
            out.push_str(" \\rVert");
        }
        Func::Unit => {
            if let Kind::Sym(s) = args[0].kind() {
                out.push_str(&format!("\\hat{{{}}}", symbol_latex(*s)));
            } else {
                out.push_str("\\widehat{");
                write_expr(out, &args[0]);
                out.push('}');
            }
        }
        Func::Dot | Func::Cross => {
            let op = if func == Func::Dot { " \\cdot " } else { " \\times " };
            for (i, a) in args.iter().enumerate() {
                if i > 0 {
                    out.push_str(op);
                }
                if vector_operand_bracketed(i, a) {
                    parenthesised(out, a);
                } else {
                    write_expr(out, a);
                }
            }
        }
        Func::Step | Func::Min | Func::Max => {
            let name = match func {
                Func::Step => "\\operatorname{step}",
                Func::Min => "\\min",
                _ => "\\max",
            };
            out.push_str(name);
            out.push_str("\\left(");
            for (i, a) in args.iter().enumerate() {
                if i > 0 {
                    out.push_str(", ");
                }
                write_expr(out, a);
            }
            out.push_str("\\right)");
        }
        Func::If => {
            out.push_str("\\begin{cases} ");
            write_expr(out, &args[1]);
            out.push_str(" & \\text{if } ");
            write_condition(out, &args[0]);
            out.push_str(" \\\\ ");
            write_expr(out, &args[2]);
            out.push_str(" & \\text{otherwise} \\end{cases}");
        }
        Func::Less | Func::LessEq | Func::And | Func::Or => {
            write_condition(out, &Expr::call(func, args.to_vec()))
        }
        _ => unreachable!("operator-style functions are handled above"),
    }
}

/// A condition of `if`: `a < b`, `a \le b`, `and` and `or` in words, an `or` under an `and`
/// in parentheses.
fn write_condition(out: &mut String, e: &Expr) {
    let Kind::Call(func, args) = e.kind() else { return write_expr(out, e) };
    match func {
        Func::Less | Func::LessEq => {
            write_expr(out, &args[0]);
            out.push_str(if *func == Func::Less { " < " } else { " \\le " });
            write_expr(out, &args[1]);
        }
        Func::And | Func::Or => {
            for (i, side) in args.iter().enumerate() {
                if i > 0 {
                    out.push_str(if *func == Func::And { " \\text{ and } " } else { " \\text{ or } " });
                }
                let grouped = condition_side_grouped(*func, side);
                if grouped {
                    out.push_str("\\left(");
                }
                write_condition(out, side);
                if grouped {
                    out.push_str("\\right)");
                }
            }
        }
        _ => write_expr(out, e),
    }
}
