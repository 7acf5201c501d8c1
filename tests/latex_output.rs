//! `motus derive --format latex`: every bundled example gives one display per model, its
//! equations and reactions as the rows of one amsmath `aligned`, in the order and with the
//! terms of the text output. No TeX engine is needed (none may be installed): the output is
//! checked structurally, as TeX would read it (balanced groups, `\left`/`\right`,
//! environments and displays; only known control words; `&` and `\\` only inside `aligned`).

use motus::expr::{Expr, parse, to_latex};
use motus_model::{derive_model, load};

mod common;
use common::{bundled_models, motus};

/// The control words the LaTeX printer and `derive` may write (amsmath and LaTeX2e).
const KNOWN: &str = "begin end left right frac sqrt dot ddot dddot hat widehat mathrm text \
    operatorname cdot times lVert rVert pi sin cos tan sinh cosh tanh ln arcsin arccos arctan \
    alpha beta gamma delta epsilon zeta eta theta iota kappa lambda mu nu xi rho sigma tau \
    upsilon phi chi psi omega varepsilon vartheta varpi varrho varsigma varphi \
    Gamma Delta Theta Lambda Xi Pi Sigma Upsilon Phi Psi Omega";

/// Check LaTeX as TeX reads it; Err names the first fault. Lines starting with `%` are
/// comments (the title).
fn check_structure(tex: &str) -> Result<(), String> {
    let mut open: Vec<String> = Vec::new();
    for (n, line) in tex.lines().enumerate() {
        if line.starts_with('%') {
            continue;
        }
        let at = |what: &str| format!("line {}: {what} in {line:?}", n + 1);
        let mut rest = line;
        while let Some(c) = rest.chars().next() {
            rest = &rest[c.len_utf8()..];
            match c {
                '\\' => {
                    let word: String = rest.chars().take_while(char::is_ascii_alphabetic).collect();
                    if word.is_empty() {
                        // a control symbol: `\\`, `\[`, `\]`, `\{`, `\}`, `\,`, `\_`
                        let symbol = rest.chars().next().ok_or_else(|| at("a lone `\\`"))?;
                        rest = &rest[symbol.len_utf8()..];
                        match symbol {
                            '[' => open.push("display".into()),
                            ']' if open.last().is_some_and(|o| o == "display") => {
                                open.pop();
                            }
                            '\\' if open.last().is_some_and(|o| o == "aligned") => {}
                            '{' | '}' | '_' | ',' | ' ' => {}
                            _ => return Err(at(&format!("`\\{symbol}` out of place"))),
                        }
                        continue;
                    }
                    rest = &rest[word.len()..];
                    if !KNOWN.split_whitespace().any(|k| k == word) {
                        return Err(at(&format!("unknown control word \\{word}")));
                    }
                    match word.as_str() {
                        "begin" | "end" => {
                            let name = rest
                                .strip_prefix('{')
                                .and_then(|r| r.split_once('}'))
                                .ok_or_else(|| at(&format!("\\{word} without {{name}}")))?;
                            rest = name.1;
                            if word == "begin" {
                                if name.0 != "aligned" || open.last().is_none_or(|o| o != "display") {
                                    return Err(at(&format!("\\begin{{{}}} outside a display", name.0)));
                                }
                                open.push(name.0.to_owned());
                            } else if open.pop().as_deref() != Some(name.0) {
                                return Err(at(&format!("\\end{{{}}} closes nothing open", name.0)));
                            }
                        }
                        "left" | "right" => {
                            let delimiter = rest.chars().next().ok_or_else(|| at("a missing delimiter"))?;
                            if !"()[]|.".contains(delimiter) {
                                return Err(at(&format!("\\{word}{delimiter}")));
                            }
                            rest = &rest[1..];
                            if word == "left" {
                                open.push("left".into());
                            } else if open.pop().as_deref() != Some("left") {
                                return Err(at("a \\right without its \\left"));
                            }
                        }
                        _ => {}
                    }
                }
                '{' => open.push("{".into()),
                '}' if open.pop().as_deref() != Some("{") => return Err(at("a `}` closing nothing")),
                '^' | '_' if !rest.starts_with('{') => return Err(at(&format!("`{c}` without a group"))),
                '&' if !open.iter().any(|o| o == "aligned") => return Err(at("`&` outside aligned")),
                '%' | '#' | '$' | '~' => return Err(at(&format!("`{c}`"))),
                _ => {}
            }
        }
        // groups and \left…\right never span lines; environments do
        if open.last().is_some_and(|o| o == "{" || o == "left") {
            return Err(at("a group left open at the end of the line"));
        }
    }
    match open.last() {
        Some(o) => Err(format!("`{o}` never closed")),
        None => Ok(()),
    }
}

#[test]
fn the_checker_finds_faults() {
    let fine = "% title\n\\[\n\\begin{aligned}\nx &= \\frac{a}{b} \\\\\ny &= \\left(a + b\\right)^{2}\n\\end{aligned}\n\\]\n";
    assert_eq!(check_structure(fine), Ok(()));
    for bad in [
        "\\[\n\\begin{aligned}\nx &= \\frac{a}{b\n\\end{aligned}\n\\]",
        "\\[\n\\begin{aligned}\nx &= \\left(a\n\\end{aligned}\n\\]",
        "\\[\n\\begin{aligned}\nx &= a\n\\]",
        "\\[\n\\begin{aligned}\nx &= a\n\\end{aligned}",
        "x &= a",
        "\\[\nx = a \\\\ y\n\\]",
        "\\[\n\\begin{aligned}\nx &= \\input{f}\n\\end{aligned}\n\\]",
        "\\[\n\\begin{aligned}\nx &= a^2\n\\end{aligned}\n\\]",
        "\\begin{aligned}\nx &= a\n\\end{aligned}",
    ] {
        assert!(check_structure(bad).is_err(), "accepted {bad:?}");
    }
}

/// The rows `lhs &= rhs` of each model's `aligned`, block by block.
fn blocks(tex: &str) -> Vec<Vec<(String, String)>> {
    let mut out = Vec::new();
    let mut rows: Option<Vec<(String, String)>> = None;
    for line in tex.lines() {
        match line {
            "\\begin{aligned}" => rows = Some(Vec::new()),
            "\\end{aligned}" => out.push(rows.take().expect("an open aligned")),
            _ => {
                if let Some(rows) = rows.as_mut() {
                    let row = line.strip_suffix(" \\\\").unwrap_or(line);
                    let (lhs, rhs) = row.split_once(" &= ").unwrap_or_else(|| panic!("row {line:?}"));
                    rows.push((lhs.to_owned(), rhs.to_owned()));
                }
            }
        }
    }
    out
}

/// The top-level terms of printed text (binary `+`/`-` are spaced; brackets nest), or of
/// LaTeX (`{ }` and `\left \right` nest), each with its sign.
fn terms(s: &str, latex: bool) -> Vec<(bool, String)> {
    let (mut out, mut depth) = (Vec::new(), 0i32);
    let mut negative = s.starts_with('-');
    let (mut start, mut i) = (usize::from(negative), usize::from(negative));
    while i < s.len() {
        let rest = &s[i..];
        if latex && (rest.starts_with("\\{") || rest.starts_with("\\}")) {
            i += 2;
            continue;
        }
        let opens =
            if latex { rest.starts_with('{') || rest.starts_with("\\left") } else { rest.starts_with('(') };
        let closes =
            if latex { rest.starts_with('}') || rest.starts_with("\\right") } else { rest.starts_with(')') };
        depth += i32::from(opens) - i32::from(closes);
        if depth == 0 && (rest.starts_with(" + ") || rest.starts_with(" - ")) {
            out.push((negative, s[start..i].to_owned()));
            negative = rest.starts_with(" - ");
            i += 3;
            start = i;
            continue;
        }
        i += rest.chars().next().map_or(1, char::len_utf8);
    }
    out.push((negative, s[start..].to_owned()));
    out
}

/// The terms a LaTeX row must have: the text output's terms, in its order, each as LaTeX.
fn expected_terms(e: &Expr) -> Vec<(bool, String)> {
    terms(&e.to_string(), false)
        .into_iter()
        .map(|(negative, term)| {
            let t = parse(&term).unwrap_or_else(|err| panic!("term {term:?} of {e}: {err:?}"));
            let tex = to_latex(&t);
            let sum = matches!(t.kind(), motus::expr::Kind::Add(_));
            (negative, if sum { format!("\\left({tex}\\right)") } else { tex })
        })
        .collect()
}

#[test]
fn every_bundled_example_is_one_aligned_display_in_the_text_order() {
    let models = bundled_models();
    let mut rows_checked = 0;
    for path in &models {
        let file = path.to_string_lossy().into_owned();
        // the rows below are the explicit form's; the triple pendulum is printed in the
        // mass-matrix form (tests/derive_form.rs)
        if file.ends_with("triple-pendulum.toml") {
            continue;
        }
        let (code, tex, err) = motus(&["derive", &file, "--format", "latex"]);
        assert_eq!((code, err.as_str()), (0, ""), "{file}");
        check_structure(&tex).unwrap_or_else(|e| panic!("{file}: {e}\n{tex}"));
        assert!(tex.starts_with("% "), "{file}: the title comment first\n{tex}");
        let eom = derive_model(&load(path).expect("loads")).expect("derives");
        let results: Vec<(Expr, &Expr)> = eom
            .equations
            .iter()
            .map(|e| (Expr::sym(e.coordinate.derivative().derivative()), &e.rhs))
            .chain(eom.reactions.iter().map(|r| (Expr::sym(r.name), &r.expr)))
            .collect();
        let blocks = blocks(&tex);
        assert_eq!(blocks.len(), 1, "{file}: one aligned\n{tex}");
        assert_eq!(tex.matches("\\[\n").count(), 1, "{file}: one display\n{tex}");
        let rows = &blocks[0];
        assert_eq!(rows.len(), results.len(), "{file}: a row per equation and reaction\n{tex}");
        // `\\` between rows, not after the last
        assert_eq!(tex.matches(" \\\\\n").count(), rows.len() - 1, "{file}\n{tex}");
        for ((lhs, rhs), (name, e)) in rows.iter().zip(&results) {
            assert_eq!(*lhs, to_latex(name), "{file}: rows in the order of the text output");
            assert_eq!(terms(rhs, true), expected_terms(e), "{file}: {name} = {e} is {rhs}");
            rows_checked += 1;
        }
    }
    assert!(models.len() >= 25 && rows_checked >= 60, "{} models, {rows_checked} rows", models.len());
}

#[test]
fn several_models_are_several_displays() {
    let (code, tex, _) = motus(&[
        "derive",
        "examples/pendulum-cylindrical.toml",
        "examples/two-charges.toml",
        "--format",
        "latex",
    ]);
    assert_eq!(code, 0);
    check_structure(&tex).unwrap_or_else(|e| panic!("{e}\n{tex}"));
    let sizes: Vec<usize> = blocks(&tex).iter().map(Vec::len).collect();
    assert_eq!(sizes, [2, 4], "{tex}");
    assert_eq!(tex.lines().filter(|l| l.starts_with("% ")).count(), 2, "{tex}");
}

#[test]
fn no_results_is_a_comment_not_an_empty_display() {
    let (code, tex, err) = motus(&["derive", "tests/data/readability/at-rest.toml", "--format", "latex"]);
    assert_eq!((code, err.as_str()), (0, ""));
    assert_eq!(
        tex,
        "% a particle at rest\n% no equations of motion (every coordinate is fixed) and no reactions\n"
    );
    check_structure(&tex).unwrap_or_else(|e| panic!("{e}\n{tex}"));
}

/// The sums are in the text printer's order: a positive term first (the reaction of the
/// pendulum, (6.67c): T = m*(l*phi'^2 + g*cos(phi))).
#[test]
fn pendulum_rows_read_as_the_chapter() {
    let (_, tex, _) = motus(&["derive", "examples/pendulum-cylindrical.toml", "--format", "latex"]);
    let rows = &blocks(&tex)[0];
    assert_eq!(rows[0], (r"\ddot{\phi}".to_owned(), r"-\frac{g}{l}\sin\phi".to_owned()));
    assert_eq!(rows[1].0, "T");
    let text_t = common::text("pendulum-cylindrical.toml", &[]);
    assert!(text_t.contains("T = m*(l*phi'^2 + g*cos(phi))"), "{text_t}");
    assert_eq!(rows[1].1, r"m \left(l \dot{\phi}^{2} + g\cos\phi\right)");
}
