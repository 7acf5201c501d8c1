//! The MathML printer, for `motus report` (browsers lay out MathML Core natively: no script,
//! no fonts to fetch).
//!
//! Output is presentation MathML: [`to_mathml`] gives the content of a `<math>` element,
//! [`math_block`] the element itself. It is well-formed XML as well as HTML: no entity but
//! `&amp; &lt; &gt; &quot; &#39;`, other characters written as themselves (UTF-8).
//!
//! Conventions, those of the LaTeX printer (`print::latex`), so both read alike:
//!
//! - Time derivatives as dots over the letter (`x'` is `x` with one dot, `phi''` is `φ` with
//!   two, order 3 three dots, order 4 and up a parenthesised order as a superscript, `x⁽⁴⁾`):
//!   `<mover accent="true"><mi>x</mi><mo>˙</mo></mover>`. Dots, not primes: a prime on a
//!   subscripted name (`e_r'`) would read as a derivative of the subscript.
//! - Greek names as letters (`phi` is `φ`, `Omega` is `Ω`, `varphi` is `ϕ`); the part after
//!   the first underscore, or trailing digits, as a subscript (`<msub>`); other names of more
//!   than one letter upright (`<mi>` of several letters is upright in MathML).
//! - Products by juxtaposition with an invisible times (U+2062), `·` before a factor that
//!   starts with a digit; operator-style functions (`sin`, `ln`, …) at the end of their
//!   product, applied with the invisible function application (U+2061).
//! - Quotients as `<mfrac>`, with operator-style functions after the fraction when the
//!   numerator has other factors too; `x^(1/2)` as `<msqrt>`, `x^(1/q)` as `<mroot>`, other
//!   rational exponents inline with a slash; a positive integer power of a trigonometric,
//!   hyperbolic or logarithm function on its name (`sin² φ`).
//! - `exp(x)` as `e` with a superscript, `abs` as bars, `norm` as double bars, `sign` as an
//!   upright `sign`, `unit(a)` as `a` with a hat, `dot` as `·`, `cross` as `×`.
//! - Sums in the text printer's order; subtraction with the minus sign U+2212.
//!
//! Every piece of text that reaches the output passes through [`xml_text`], so a name
//! can never open an element or an entity.

use num_bigint::BigInt;
use num_rational::BigRational;
use num_traits::{One, Signed};

use crate::Symbol;
use crate::expr::{Expr, Func, Kind};
use crate::print::escape::visible;
use crate::print::layout::{
    bare_operator_argument, bare_power_base, condition_side_grouped, fraction, is_quotient, operator_name,
    positive_integer, power_on_name, product, sum_terms, vector_operand_bracketed,
};
use crate::print::text::half;

/// The MathML namespace, for [`math_block`].
pub const MATHML_NS: &str = "http://www.w3.org/1998/Math/MathML";

/// Invisible times (U+2062) and function application (U+2061).
const TIMES: &str = "<mo>\u{2062}</mo>";
const APPLY: &str = "<mo>\u{2061}</mo>";

/// `s` as XML (and HTML) character data or attribute value: `& < > " '` as
/// `&amp; &lt; &gt; &quot; &#39;`, and the hidden characters (control characters, which XML
/// 1.0 mostly forbids, and the bidirectional controls) as their visible `\uXXXX` escapes.
pub fn xml_text(s: &str) -> String {
    let mut out = String::with_capacity(s.len() + 8);
    for c in visible(s).chars() {
        match c {
            '&' => out.push_str("&amp;"),
            '<' => out.push_str("&lt;"),
            '>' => out.push_str("&gt;"),
            '"' => out.push_str("&quot;"),
            '\'' => out.push_str("&#39;"),
            // not characters in XML 1.0
            '\u{fffe}' | '\u{ffff}' => out.push_str(&format!("\\u{:04x}", c as u32)),
            _ => out.push(c),
        }
    }
    out
}

/// The expression as the content of a `<math>` element (see the module documentation).
pub fn to_mathml(e: &Expr) -> String {
    let mut out = String::new();
    write_expr(&mut out, e);
    out
}

/// `content` (MathML, e.g. from [`to_mathml`]) in a displayed `<math>` element.
pub fn math_block(content: &str) -> String {
    format!("<math xmlns=\"{MATHML_NS}\" display=\"block\"><mrow>{content}</mrow></math>")
}

/// `content` in an inline `<math>` element.
pub fn math_inline(content: &str) -> String {
    format!("<math xmlns=\"{MATHML_NS}\"><mrow>{content}</mrow></math>")
}

fn mi(s: &str) -> String {
    format!("<mi>{}</mi>", xml_text(s))
}

fn mo(s: &str) -> String {
    format!("<mo>{}</mo>", xml_text(s))
}

fn mn(s: &str) -> String {
    format!("<mn>{}</mn>", xml_text(s))
}

/// The MathML of a symbol: `phi''` is `φ` with two dots, `e_r` is `e` sub `r`.
pub fn symbol_mathml(s: Symbol) -> String {
    let (head, sub) = split_name(s.name());
    let accent = match s.order() {
        1 => Some("\u{02d9}"),
        2 => Some("\u{00a8}"),
        3 => Some("\u{20db}"),
        _ => None,
    };
    let head = match accent {
        Some(a) => format!("<mover accent=\"true\">{head}{}</mover>", mo(a)),
        None => head,
    };
    let order = (s.order() >= 4)
        .then(|| format!("<mrow>{}{}{}</mrow>", mo("("), mn(&s.order().to_string()), mo(")")));
    match (sub, order) {
        (None, None) => head,
        (Some(sub), None) => format!("<msub>{head}{sub}</msub>"),
        (None, Some(order)) => format!("<msup>{head}{order}</msup>"),
        (Some(sub), Some(order)) => format!("<msubsup>{head}{sub}{order}</msubsup>"),
    }
}

/// A name as (main letter, subscript), both already MathML.
fn split_name(name: &str) -> (String, Option<String>) {
    if let Some(i) = name.find('_')
        && i > 0
        && i + 1 < name.len()
    {
        let (head, rest) = (&name[..i], &name[i + 1..]);
        let (sub_head, sub_sub) = split_name(rest);
        let sub = match sub_sub {
            Some(s) => format!("<msub>{sub_head}{s}</msub>"),
            None => sub_head,
        };
        return (name_mathml(head), Some(sub));
    }
    let digits = name.len() - name.trim_end_matches(|c: char| c.is_ascii_digit()).len();
    if digits > 0 && digits < name.len() {
        let (head, sub) = name.split_at(name.len() - digits);
        return (name_mathml(head), Some(mn(sub)));
    }
    (name_mathml(name), None)
}

/// Greek letters by name (the `var` forms included).
const GREEK: [(&str, &str); 39] = [
    ("alpha", "α"),
    ("beta", "β"),
    ("gamma", "γ"),
    ("delta", "δ"),
    ("epsilon", "ϵ"),
    ("zeta", "ζ"),
    ("eta", "η"),
    ("theta", "θ"),
    ("iota", "ι"),
    ("kappa", "κ"),
    ("lambda", "λ"),
    ("mu", "μ"),
    ("nu", "ν"),
    ("xi", "ξ"),
    ("omicron", "ο"),
    ("pi", "π"),
    ("rho", "ρ"),
    ("sigma", "σ"),
    ("tau", "τ"),
    ("upsilon", "υ"),
    ("phi", "φ"),
    ("chi", "χ"),
    ("psi", "ψ"),
    ("omega", "ω"),
    ("varepsilon", "ε"),
    ("vartheta", "ϑ"),
    ("varpi", "ϖ"),
    ("varrho", "ϱ"),
    ("varsigma", "ς"),
    ("varphi", "ϕ"),
    ("Gamma", "Γ"),
    ("Delta", "Δ"),
    ("Theta", "Θ"),
    ("Lambda", "Λ"),
    ("Xi", "Ξ"),
    ("Pi", "Π"),
    ("Sigma", "Σ"),
    ("Phi", "Φ"),
    ("Omega", "Ω"),
];

/// A name without subscript: a Greek letter, digits, or the name itself.
fn name_mathml(name: &str) -> String {
    if let Some((_, letter)) = GREEK.iter().find(|(g, _)| *g == name) {
        return mi(letter);
    }
    if !name.is_empty() && name.chars().all(|c| c.is_ascii_digit()) {
        return mn(name);
    }
    mi(name)
}

fn parenthesised(out: &mut String, e: &Expr) {
    out.push_str("<mrow><mo>(</mo>");
    write_expr(out, e);
    out.push_str("<mo>)</mo></mrow>");
}

fn write_number(out: &mut String, n: &BigRational) {
    if n.is_negative() {
        out.push_str(&mo("\u{2212}"));
    }
    if n.is_integer() {
        out.push_str(&mn(&n.numer().abs().to_string()));
    } else {
        out.push_str(&format!(
            "<mfrac>{}{}</mfrac>",
            mn(&n.numer().abs().to_string()),
            mn(&n.denom().to_string())
        ));
    }
}

fn write_expr(out: &mut String, e: &Expr) {
    match e.kind() {
        Kind::Num(n) => write_number(out, n),
        Kind::Pi => out.push_str(&mi("π")),
        Kind::Undefined => out.push_str("<mtext>undefined</mtext>"),
        Kind::Sym(s) => out.push_str(&symbol_mathml(*s)),
        Kind::Add(terms) => {
            out.push_str("<mrow>");
            for (i, term) in sum_terms(terms).iter().enumerate() {
                if term.minus {
                    out.push_str(&mo("\u{2212}"));
                } else if i > 0 {
                    out.push_str(&mo("+"));
                }
                if term.bracketed {
                    parenthesised(out, &term.shown);
                } else {
                    write_expr(out, &term.shown);
                }
            }
            out.push_str("</mrow>");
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
    out.push_str("<mrow>");
    if q.negative {
        out.push_str(&mo("\u{2212}"));
    }
    match &q.denom {
        None => write_product(out, &q.numer_coeff, &q.numer, false),
        Some((denom_coeff, denom)) => {
            out.push_str("<mfrac><mrow>");
            write_product(out, &q.numer_coeff, &q.numer, true);
            out.push_str("</mrow><mrow>");
            write_product(out, denom_coeff, denom, true);
            out.push_str("</mrow></mfrac>");
            for f in &q.after {
                out.push_str(TIMES);
                write_expr(out, f);
            }
        }
    }
    out.push_str("</mrow>");
}

/// A [`product`], with an invisible times between factors, `·` before one that starts with a
/// digit.
fn write_product(out: &mut String, coeff: &BigInt, factors: &[Expr], in_fraction: bool) {
    let layout = product(coeff, factors, in_fraction);
    let mut first = true;
    if let Some(c) = layout.coefficient {
        out.push_str(&mn(&c.to_string()));
        first = false;
    }
    for (f, bracketed) in layout.factors {
        if !first {
            out.push_str(if starts_with_digit(f) { "<mo>·</mo>" } else { TIMES });
        }
        first = false;
        if bracketed {
            parenthesised(out, f);
        } else {
            write_expr(out, f);
        }
    }
}

/// Whether a factor is printed starting with a digit (a number, or a power of one).
fn starts_with_digit(e: &Expr) -> bool {
    match e.kind() {
        Kind::Num(_) => true,
        // a root starts with its radical sign
        Kind::Pow(b, x) => {
            matches!(b.kind(), Kind::Num(n) if !n.is_negative())
                && !x.as_num().is_some_and(|n| n.numer().is_one() && n.denom() > &BigInt::one())
        }
        _ => false,
    }
}

fn write_power(out: &mut String, b: &Expr, x: &Expr) {
    if let Some(n) = x.as_num() {
        if *n == half() {
            out.push_str("<msqrt>");
            write_expr(out, b);
            out.push_str("</msqrt>");
            return;
        }
        if n.numer().is_one() && n.denom() > &BigInt::from(2) {
            out.push_str("<mroot><mrow>");
            write_expr(out, b);
            out.push_str("</mrow>");
            out.push_str(&mn(&n.denom().to_string()));
            out.push_str("</mroot>");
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
    out.push_str("<msup>");
    if bare_power_base(b) {
        out.push_str("<mrow>");
        write_expr(out, b);
        out.push_str("</mrow>");
    } else {
        parenthesised(out, b);
    }
    out.push_str("<mrow>");
    match x.as_num() {
        Some(n) if !n.is_integer() => {
            if n.is_negative() {
                out.push_str(&mo("\u{2212}"));
            }
            out.push_str(&mn(&n.numer().abs().to_string()));
            out.push_str(&mo("/"));
            out.push_str(&mn(&n.denom().to_string()));
        }
        _ => write_expr(out, x),
    }
    out.push_str("</mrow></msup>");
}

/// A call; `power` is a positive integer power written on an operator's name.
fn write_call(out: &mut String, func: Func, args: &[Expr], power: Option<&Expr>) {
    if let Some(name) = operator_name(func) {
        out.push_str("<mrow>");
        match power {
            Some(p) => {
                out.push_str("<msup>");
                out.push_str(&mi(name));
                out.push_str("<mrow>");
                write_expr(out, p);
                out.push_str("</mrow></msup>");
            }
            None => out.push_str(&mi(name)),
        }
        out.push_str(APPLY);
        let arg = &args[0];
        if bare_operator_argument(arg) {
            write_expr(out, arg);
        } else {
            parenthesised(out, arg);
        }
        out.push_str("</mrow>");
        return;
    }
    match func {
        Func::Exp => {
            out.push_str("<msup>");
            out.push_str(&mi("e"));
            out.push_str("<mrow>");
            write_expr(out, &args[0]);
            out.push_str("</mrow></msup>");
        }
        Func::Atan2 => {
            out.push_str("<mrow>");
            out.push_str(&mi("atan2"));
            out.push_str(APPLY);
            out.push_str("<mrow><mo>(</mo>");
            write_expr(out, &args[0]);
            out.push_str("<mo>,</mo>");
            write_expr(out, &args[1]);
            out.push_str("<mo>)</mo></mrow></mrow>");
        }
        Func::Abs | Func::Norm => {
            let bar = if func == Func::Abs { "|" } else { "‖" };
            out.push_str("<mrow>");
            out.push_str(&mo(bar));
            write_expr(out, &args[0]);
            out.push_str(&mo(bar));
            out.push_str("</mrow>");
        }
        Func::Unit => {
            out.push_str("<mover accent=\"true\"><mrow>");
            write_expr(out, &args[0]);
            out.push_str("</mrow>");
            out.push_str(&mo("^"));
            out.push_str("</mover>");
        }
        Func::Dot | Func::Cross => {
            let op = if func == Func::Dot { "·" } else { "×" };
            out.push_str("<mrow>");
            for (i, a) in args.iter().enumerate() {
                if i > 0 {
                    out.push_str(&mo(op));
                }
                if vector_operand_bracketed(i, a) {
                    parenthesised(out, a);
                } else {
                    write_expr(out, a);
                }
            }
            out.push_str("</mrow>");
        }
        Func::Step | Func::Min | Func::Max => {
            out.push_str("<mrow>");
            out.push_str(&mi(func.name()));
            out.push_str(APPLY);
            out.push_str("<mrow><mo>(</mo>");
            for (i, a) in args.iter().enumerate() {
                if i > 0 {
                    out.push_str("<mo>,</mo>");
                }
                write_expr(out, a);
            }
            out.push_str("<mo>)</mo></mrow></mrow>");
        }
        Func::If => {
            // a brace and a two-row table, as `cases` in LaTeX
            out.push_str("<mrow><mo>{</mo><mtable columnalign=\"left\"><mtr><mtd>");
            write_expr(out, &args[1]);
            out.push_str("</mtd><mtd><mtext>if&#xA0;</mtext>");
            write_condition(out, &args[0]);
            out.push_str("</mtd></mtr><mtr><mtd>");
            write_expr(out, &args[2]);
            out.push_str("</mtd><mtd><mtext>otherwise</mtext></mtd></mtr></mtable></mrow>");
        }
        Func::Less | Func::LessEq | Func::And | Func::Or => {
            write_condition(out, &Expr::call(func, args.to_vec()))
        }
        _ => unreachable!("operator-style functions are handled above"),
    }
}

/// A condition of `if`: `a < b`, `a ≤ b`, `and` and `or` in words, an `or` under an `and` in
/// parentheses.
fn write_condition(out: &mut String, e: &Expr) {
    let Kind::Call(func, args) = e.kind() else { return write_expr(out, e) };
    match func {
        Func::Less | Func::LessEq => {
            out.push_str("<mrow>");
            write_expr(out, &args[0]);
            out.push_str(&mo(if *func == Func::Less { "<" } else { "≤" }));
            write_expr(out, &args[1]);
            out.push_str("</mrow>");
        }
        Func::And | Func::Or => {
            out.push_str("<mrow>");
            for (i, side) in args.iter().enumerate() {
                if i > 0 {
                    out.push_str(if *func == Func::And {
                        "<mtext>&#xA0;and&#xA0;</mtext>"
                    } else {
                        "<mtext>&#xA0;or&#xA0;</mtext>"
                    });
                }
                let grouped = condition_side_grouped(*func, side);
                if grouped {
                    out.push_str("<mo>(</mo>");
                }
                write_condition(out, side);
                if grouped {
                    out.push_str("<mo>)</mo>");
                }
            }
            out.push_str("</mrow>");
        }
        _ => write_expr(out, e),
    }
}
