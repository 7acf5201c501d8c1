//! `Expr::operation_count`: hand-counted cases, and the count of the printed text as the
//! oracle on random expressions (the count is defined on the printed form).

use motus_expr::parse;
use motus_expr::strategy::arb_expr;
use proptest::prelude::*;

/// The operations of a printed expression, read off the text: the characters `+ - * / ^`
/// and every `(` that follows a name (a call; a grouping `(` follows an operator, `(` or
/// the start). Independent of the tree the count walks.
fn count_in_text(text: &str) -> usize {
    let chars: Vec<char> = text.chars().collect();
    let operators = chars.iter().filter(|c| "+-*/^".contains(**c)).count();
    let calls = chars.windows(2).filter(|w| w[1] == '(' && w[0].is_ascii_alphanumeric()).count();
    operators + calls
}

#[track_caller]
fn counts(text: &str, expected: usize) {
    let e = parse(text).expect("parses");
    assert_eq!(e.operation_count(), expected, "{text} printed as {e}");
    assert_eq!(count_in_text(&e.to_string()), expected, "{text} printed as {e}");
}

#[test]
fn hand_counted() {
    // counted by hand, operator by operator, on the printed form
    counts("x", 0);
    counts("pi", 0);
    counts("3", 0);
    counts("-3", 1); // unary minus
    counts("3/2", 1); // the rational's slash
    counts("-x", 1);
    counts("x + y", 1);
    counts("x - y", 1);
    counts("-x - y", 2); // unary minus, minus
    counts("2*x", 1);
    counts("x/2", 1);
    counts("-x/2", 2);
    counts("g*m/l", 2); // *, /
    counts("x^2", 1);
    counts("1/x^2", 2); // /, ^
    counts("a/(b*c)", 2); // /, *
    counts("sqrt(x)", 1); // a call, not a power
    counts("x^(3/2)", 2); // ^, the exponent's /
    counts("sin(x)", 1);
    counts("sin(x)^2", 2);
    counts("atan2(y, x)", 1);
    counts("(x + y)^2", 2);
    counts("x^2 + 2*x*y + y^2", 6); // + + ^ * * ^
    counts("-g*sin(theta)", 3); // -, *, sin
    // the belt's textbook form (issue 12): - * sin - * * * cos sign +
    counts("-g*sin(theta) - nu*g*cos(theta)*sign(x' + V)", 10);
    // the disk on a turntable: ( + ) ^ *
    counts("(omega + Omega)^2*x", 3);
    counts("x*(Omega^2 + omega^2 + 2*Omega*omega)", 7);
    counts("omega^2*r*cos(alpha)^2", 5);
    counts("omega^2*r*(1 - sin(alpha)^2)", 6); // ^ * * - sin ^
}

proptest! {
    #[test]
    fn count_is_the_printed_operations(e in arb_expr()) {
        let text = e.to_string();
        prop_assert_eq!(e.operation_count(), count_in_text(&text), "{}", text);
    }
}
