//! The MathML printer (`motus report`): each construct against a hand-written expected
//! string, and the escaping of text that could open markup.

use motus_expr::print::mathml::{math_block, to_mathml, xml_text};
use motus_expr::{Expr, Func, Symbol};

fn v(name: &str) -> Expr {
    Expr::var(name)
}

/// The `order`-th time derivative of `name`.
fn d(name: &str, order: u8) -> Expr {
    Expr::sym(Symbol::with_order(name, order))
}

fn n(k: i64) -> Expr {
    Expr::int(k)
}

#[track_caller]
fn check(e: Expr, expected: &str) {
    assert_eq!(to_mathml(&e), expected, "MathML of {e}");
}

// The invisible operators, spelt out once: times (U+2062) and function application (U+2061).
const T: &str = "<mo>\u{2062}</mo>";
const A: &str = "<mo>\u{2061}</mo>";

#[test]
fn symbols_dots_greek_subscripts() {
    check(v("x"), "<mi>x</mi>");
    check(d("x", 1), "<mover accent=\"true\"><mi>x</mi><mo>\u{2d9}</mo></mover>");
    check(d("phi", 2), "<mover accent=\"true\"><mi>φ</mi><mo>\u{a8}</mo></mover>");
    check(d("x", 3), "<mover accent=\"true\"><mi>x</mi><mo>\u{20db}</mo></mover>");
    check(d("x", 4), "<msup><mi>x</mi><mrow><mo>(</mo><mn>4</mn><mo>)</mo></mrow></msup>");
    check(v("Omega"), "<mi>Ω</mi>");
    check(v("varphi"), "<mi>ϕ</mi>");
    check(v("e_phi"), "<msub><mi>e</mi><mi>φ</mi></msub>");
    check(d("e_r", 1), "<msub><mover accent=\"true\"><mi>e</mi><mo>\u{2d9}</mo></mover><mi>r</mi></msub>");
    check(v("m0"), "<msub><mi>m</mi><mn>0</mn></msub>");
    check(v("F_max"), "<msub><mi>F</mi><mi>max</mi></msub>");
    check(Expr::pi(), "<mi>π</mi>");
}

#[test]
fn fractions_products_sums() {
    let (g, l, m, x, y) = (v("g"), v("l"), v("m"), v("x"), v("y"));
    check(&g / &l, "<mrow><mfrac><mrow><mi>g</mi></mrow><mrow><mi>l</mi></mrow></mfrac></mrow>");
    check(
        -(&m * &g) / l.clone(),
        &format!(
            "<mrow><mo>−</mo><mfrac><mrow><mi>g</mi>{T}<mi>m</mi></mrow><mrow><mi>l</mi></mrow></mfrac></mrow>"
        ),
    );
    check(&n(2) * &x, &format!("<mrow><mn>2</mn>{T}<mi>x</mi></mrow>"));
    check(
        &n(2) * &Expr::pow(n(3), x.clone()),
        "<mrow><mn>2</mn><mo>·</mo><msup><mrow><mn>3</mn></mrow><mrow><mi>x</mi></mrow></msup></mrow>",
    );
    check(&n(2) * &Expr::sqrt(n(3)), &format!("<mrow><mn>2</mn>{T}<msqrt><mn>3</mn></msqrt></mrow>"));
    check(Expr::rational(-3, 2), "<mo>−</mo><mfrac><mn>3</mn><mn>2</mn></mfrac>");
    check(&x - &y, "<mrow><mi>x</mi><mo>−</mo><mi>y</mi></mrow>");
    check(
        -(&x + &y),
        "<mrow><mo>−</mo><mrow><mo>(</mo><mrow><mi>x</mi><mo>+</mo><mi>y</mi></mrow><mo>)</mo></mrow></mrow>",
    );
    // r'' - r phi'^2, the radial acceleration of (6.4)
    let radial = &d("r", 2) - &(&v("r") * &Expr::powi(d("phi", 1), 2));
    check(
        radial,
        &format!(
            "<mrow><mover accent=\"true\"><mi>r</mi><mo>\u{a8}</mo></mover><mo>−</mo><mrow><mi>r</mi>{T}<msup><mrow><mover accent=\"true\"><mi>φ</mi><mo>\u{2d9}</mo></mover></mrow><mrow><mn>2</mn></mrow></msup></mrow></mrow>"
        ),
    );
}

#[test]
fn powers_and_roots() {
    let (x, y) = (v("x"), v("y"));
    check(Expr::powi(x.clone(), 2), "<msup><mrow><mi>x</mi></mrow><mrow><mn>2</mn></mrow></msup>");
    check(Expr::sqrt(&x + &y), "<msqrt><mrow><mi>x</mi><mo>+</mo><mi>y</mi></mrow></msqrt>");
    check(Expr::pow(x.clone(), Expr::rational(1, 3)), "<mroot><mrow><mi>x</mi></mrow><mn>3</mn></mroot>");
    check(
        Expr::pow(x.clone(), Expr::rational(3, 2)),
        "<msup><mrow><mi>x</mi></mrow><mrow><mn>3</mn><mo>/</mo><mn>2</mn></mrow></msup>",
    );
    check(
        Expr::pow(&x + &y, v("n")),
        "<msup><mrow><mo>(</mo><mrow><mi>x</mi><mo>+</mo><mi>y</mi></mrow><mo>)</mo></mrow><mrow><mi>n</mi></mrow></msup>",
    );
}

#[test]
fn functions_and_signs() {
    let (g, l, phi, x, y) = (v("g"), v("l"), v("phi"), v("x"), v("y"));
    check(Expr::sin(phi.clone()), &format!("<mrow><mi>sin</mi>{A}<mi>φ</mi></mrow>"));
    check(
        Expr::sin(&n(2) * &x),
        &format!(
            "<mrow><mi>sin</mi>{A}<mrow><mo>(</mo><mrow><mn>2</mn>{T}<mi>x</mi></mrow><mo>)</mo></mrow></mrow>"
        ),
    );
    // -g sin(phi)/l, the pendulum of (6.4): the function after the fraction
    check(
        Expr::div(-(&g * &Expr::sin(phi.clone())), l.clone()),
        &format!(
            "<mrow><mo>−</mo><mfrac><mrow><mi>g</mi></mrow><mrow><mi>l</mi></mrow></mfrac>{T}<mrow><mi>sin</mi>{A}<mi>φ</mi></mrow></mrow>"
        ),
    );
    check(
        Expr::powi(Expr::cos(phi.clone()), 2),
        &format!("<mrow><msup><mi>cos</mi><mrow><mn>2</mn></mrow></msup>{A}<mi>φ</mi></mrow>"),
    );
    check(Expr::call1(Func::Exp, x.clone()), "<msup><mi>e</mi><mrow><mi>x</mi></mrow></msup>");
    check(Expr::call1(Func::Log, x.clone()), &format!("<mrow><mi>ln</mi>{A}<mi>x</mi></mrow>"));
    check(
        Expr::call1(Func::Abs, d("x", 1)),
        "<mrow><mo>|</mo><mover accent=\"true\"><mi>x</mi><mo>\u{2d9}</mo></mover><mo>|</mo></mrow>",
    );
    check(Expr::call1(Func::Sign, v("v")), &format!("<mrow><mi>sign</mi>{A}<mi>v</mi></mrow>"));
    check(
        Expr::call1(Func::Sign, &x - &y),
        &format!(
            "<mrow><mi>sign</mi>{A}<mrow><mo>(</mo><mrow><mi>x</mi><mo>−</mo><mi>y</mi></mrow><mo>)</mo></mrow></mrow>"
        ),
    );
    check(
        Expr::call(Func::Atan2, vec![y.clone(), x.clone()]),
        &format!(
            "<mrow><mi>atan2</mi>{A}<mrow><mo>(</mo><mi>y</mi><mo>,</mo><mi>x</mi><mo>)</mo></mrow></mrow>"
        ),
    );
    check(Expr::call(Func::Cross, vec![v("r"), v("F")]), "<mrow><mi>r</mi><mo>×</mo><mi>F</mi></mrow>");
    check(Expr::call(Func::Dot, vec![v("a"), v("b")]), "<mrow><mi>a</mi><mo>·</mo><mi>b</mi></mrow>");
    check(Expr::call1(Func::Norm, v("v")), "<mrow><mo>‖</mo><mi>v</mi><mo>‖</mo></mrow>");
    check(
        Expr::call1(Func::Unit, v("r")),
        "<mover accent=\"true\"><mrow><mi>r</mi></mrow><mo>^</mo></mover>",
    );
}

#[test]
fn text_is_escaped() {
    assert_eq!(xml_text(r#"a<b & "c" 'd' >"#), "a&lt;b &amp; &quot;c&quot; &#39;d&#39; &gt;");
    // control characters (most not allowed in XML 1.0) and bidirectional controls stay visible
    assert_eq!(xml_text("x\u{0}y\u{1b}\u{202e}"), r"x\u0000y\u001b\u202e");
    // a symbol whose name is markup (not one the parser makes, but the printer never trusts it)
    check(v("a<b&c\"d"), "<mi>a&lt;b&amp;c&quot;d</mi>");
    check(v("x_<i>"), "<msub><mi>x</mi><mi>&lt;i&gt;</mi></msub>");
    let block = math_block(&to_mathml(&v("x")));
    assert_eq!(
        block,
        "<math xmlns=\"http://www.w3.org/1998/Math/MathML\" display=\"block\"><mrow><mi>x</mi></mrow></math>"
    );
}

/// Whether `s` is a well-formed XML fragment of the printer's kind: every element closed in
/// order (or self-closed), attributes quoted, and `&` only in the five predefined entities.
fn well_formed(s: &str) -> Result<(), String> {
    let mut stack: Vec<&str> = Vec::new();
    let mut rest = s;
    while let Some(i) = rest.find(['<', '&', '>']) {
        let (text_end, c) = (i, rest.as_bytes()[i]);
        if c == b'>' {
            return Err(format!("a raw `>` in text at {text_end}"));
        }
        if c == b'&' {
            let entity =
                ["&amp;", "&lt;", "&gt;", "&quot;", "&#39;"].iter().find(|e| rest[i..].starts_with(*e));
            let Some(e) = entity else { return Err(format!("a raw `&` at {}", &rest[i..])) };
            rest = &rest[i + e.len()..];
            continue;
        }
        let close = i + rest[i..].find('>').ok_or("an unclosed tag")?;
        let tag = &rest[i + 1..close];
        if let Some(name) = tag.strip_prefix('/') {
            if stack.pop() != Some(name) {
                return Err(format!("`</{name}>` closes another element"));
            }
        } else {
            let self_closed = tag.ends_with('/');
            let tag = tag.trim_end_matches('/');
            let name = tag.split(' ').next().unwrap();
            if name.is_empty() || !name.chars().all(|c| c.is_ascii_alphanumeric()) {
                return Err(format!("a bad element name `{name}`"));
            }
            for attr in tag.split(' ').skip(1) {
                let (k, v) = attr.split_once('=').ok_or("an attribute without a value")?;
                if k.is_empty() || !(v.starts_with('"') && v.ends_with('"') && v.len() >= 2) {
                    return Err(format!("a bad attribute `{attr}`"));
                }
            }
            if !self_closed {
                stack.push(name);
            }
        }
        rest = &rest[close + 1..];
    }
    if stack.is_empty() { Ok(()) } else { Err(format!("unclosed: {stack:?}")) }
}

#[test]
fn the_checker_catches_broken_markup() {
    assert!(well_formed("<mrow><mi>x</mi></mrow>").is_ok());
    for bad in ["<mrow><mi>x</mrow></mi>", "<mi>a<b</mi>", "<mi>a & b</mi>", "<mi>x", "<mo>></mo>"] {
        assert!(well_formed(bad).is_err(), "{bad}");
    }
}

proptest::proptest! {
    #![proptest_config(proptest::prelude::ProptestConfig::with_cases(2000))]
    /// Every random expression prints as well-formed MathML in a `<math>` element.
    #[test]
    fn random_expressions_give_well_formed_mathml(e in motus_expr::strategy::arb_expr()) {
        let block = math_block(&to_mathml(&e));
        proptest::prop_assert!(well_formed(&block).is_ok(), "{e}: {:?}\n{block}", well_formed(&block));
    }
}
