//! The LaTeX printer shows a sum's terms in the text printer's order (highest derivative,
//! then degree, a positive term first where there is one): hand-picked sums, and on random
//! expressions the text output as the oracle, term by term.

use motus_expr::strategy::arb_expr;
use motus_expr::{Expr, Kind, parse, to_latex};
use proptest::prelude::*;

/// The top-level terms of printed text, each with its sign: `x - 2*y + 1` is
/// `[(+, "x"), (-, "2*y"), (+, "1")]`. The text printer writes a binary `+`/`-` with a space on
/// each side and nothing else so; brackets `( )` nest.
fn text_terms(text: &str) -> Vec<(bool, String)> {
    split_terms(text, |rest| match rest.as_bytes()[0] {
        b'(' => 1,
        b')' => -1,
        _ => 0,
    })
}

/// The top-level terms of LaTeX from [`to_latex`]: the same, with `{ }` and
/// `\left \right` nesting.
fn latex_terms(tex: &str) -> Vec<(bool, String)> {
    split_terms(tex, |rest| {
        if rest.starts_with('{') || rest.starts_with("\\left") {
            1
        } else if rest.starts_with('}') || rest.starts_with("\\right") {
            -1
        } else {
            0
        }
    })
}

fn split_terms(s: &str, nesting: impl Fn(&str) -> i32) -> Vec<(bool, String)> {
    let (mut terms, mut depth, mut start) = (Vec::new(), 0, 0);
    let mut negative = s.starts_with('-');
    if negative {
        start = 1;
    }
    let mut i = start;
    while i < s.len() {
        let rest = &s[i..];
        // escaped braces are characters, not nesting
        if rest.starts_with("\\{") || rest.starts_with("\\}") {
            i += 2;
            continue;
        }
        depth += nesting(rest);
        if depth == 0 && (rest.starts_with(" + ") || rest.starts_with(" - ")) {
            terms.push((negative, s[start..i].to_owned()));
            negative = rest.starts_with(" - ");
            i += 3;
            start = i;
            continue;
        }
        i += rest.chars().next().map_or(1, char::len_utf8);
    }
    terms.push((negative, s[start..].to_owned()));
    terms
}

/// The LaTeX the printer gives a sum must be its text terms, in the text's order, each
/// written as LaTeX (a term that is itself a sum, `-(a + b)`, in `\left( \right)`).
fn latex_from_text(e: &Expr) -> Vec<(bool, String)> {
    text_terms(&e.to_string())
        .into_iter()
        .map(|(negative, term)| {
            let t = parse(&term).unwrap_or_else(|err| panic!("term {term:?} of {e}: {err:?}"));
            let tex = to_latex(&t);
            let tex = if matches!(t.kind(), Kind::Add(_)) { format!("\\left({tex}\\right)") } else { tex };
            (negative, tex)
        })
        .collect()
}

#[track_caller]
fn shown(text: &str, expected: &str) {
    let e = parse(text).expect("parses");
    assert_eq!(to_latex(&e), expected, "{text}");
    assert_eq!(latex_terms(expected), latex_from_text(&e), "{text}");
}

#[test]
fn hand_picked_sums() {
    // a positive term leads: the chapter writes 1 - zeta^2 (6.92)
    shown("-zeta^2 + 1", r"1 - \zeta^{2}");
    shown("-x + y", r"y - x");
    // every term negative: the leading minus is unary
    shown("-a - b", r"-a - b");
    // highest time derivative first: r'' - r*phi'^2 and r*phi'' + 2*r'*phi' (6.4)
    shown("-r*phi'^2 + r''", r"\ddot{r} - r \dot{\phi}^{2}");
    shown("2*r'*phi' + r*phi''", r"r \ddot{\phi} + 2 \dot{\phi} \dot{r}");
    // then highest degree: x^2 + 2*x + 1
    shown("1 + 2*x + x^2", r"x^{2} + 2 x + 1");
    // inside a product, a quotient and a power the same order holds
    shown("g*(1 - zeta^2)", r"g \left(1 - \zeta^{2}\right)");
    shown("(-zeta^2 + 1)/m", r"\frac{1 - \zeta^{2}}{m}");
    shown("sqrt(-x^2 + l^2)", r"\sqrt{l^{2} - x^{2}}");
}

#[test]
fn the_oracle_reads_terms() {
    // the splitters themselves, on text and LaTeX whose terms are known
    assert_eq!(
        text_terms("-a*(b - c) + d/(e + f)"),
        [(true, "a*(b - c)".into()), (false, "d/(e + f)".into())]
    );
    assert_eq!(
        latex_terms(r"\frac{a - b}{c} - \left(d + e\right) + \{x\}"),
        [(false, r"\frac{a - b}{c}".into()), (true, r"\left(d + e\right)".into()), (false, r"\{x\}".into())]
    );
}

proptest! {
    #[test]
    fn latex_terms_follow_the_text_order(e in arb_expr()) {
        prop_assert_eq!(latex_terms(&to_latex(&e)), latex_from_text(&e), "{}", e);
    }
}
