//! The report's HTML: sections in reading order, every piece of model text escaped
//! ([`xml_text`]), the equations as MathML, nothing fetched and no script.

use super::Captured;
use crate::analysis::{AnalysedForm, Analysis, Options, Value, analyze_chosen, format_number};
use crate::cli::derive::mass_matrix::Derived;
use motus_expr::print::mathml::{math_block, math_inline, symbol_mathml, to_mathml, xml_text};
use motus_expr::{Expr, Symbol};
use motus_model::{Model, ModelError};
use std::fmt::Write as _;

/// What the page is made of.
pub(crate) struct Parts<'a> {
    pub(crate) model: &'a Model,
    /// The model file as written.
    pub(crate) source: &'a str,
    pub(crate) derived: &'a Derived,
    /// The form `motus analyze` works on (from the same derivations), or why none.
    pub(crate) analysis: Result<AnalysedForm, ModelError>,
    /// `motus derive --trace`'s text.
    pub(crate) trace: &'a str,
    /// `motus simulate --plot` and the SVG it wrote.
    pub(crate) simulation: &'a Captured,
    pub(crate) svg: Option<&'a str>,
}

/// Plain, print-friendly: system fonts only (nothing to fetch).
const STYLE: &str = "body{font-family:sans-serif;max-width:60rem;margin:2rem auto;padding:0 1rem;color:#111;line-height:1.4}\
h1{font-size:1.6rem;margin-bottom:0.2rem}h2{font-size:1.25rem;border-bottom:1px solid #ccc;margin-top:2rem}\
pre{background:#f6f6f6;padding:0.6rem;overflow-x:auto;font-size:0.85rem}\
math[display=block]{margin:0.5rem 0;font-size:1.15rem}table{border-collapse:collapse}\
td,th{border:1px solid #ccc;padding:0.3rem 0.6rem;text-align:left;vertical-align:middle}\
.note{color:#555}svg{max-width:100%;height:auto}";

/// Text for a `<pre>`: each line escaped, the line breaks kept.
fn pre(text: &str) -> String {
    let lines: Vec<String> = text.lines().map(xml_text).collect();
    format!("<pre>{}</pre>\n", lines.join("\n"))
}

/// `lhs = rhs` as a displayed equation.
fn equation(lhs: &str, rhs: &Expr) -> String {
    format!("{}\n", math_block(&format!("{lhs}<mo>=</mo>{}", to_mathml(rhs))))
}

fn acceleration(q: Symbol) -> String {
    symbol_mathml(q.derivative().derivative())
}

fn equations(s: &mut String, model: &Model, derived: &Derived) {
    s.push_str("<section id=\"equations\"><h2>Equations of motion</h2>\n");
    match derived {
        Derived::Explicit(eom) => {
            if eom.equations.is_empty() {
                s.push_str("<p>None: every coordinate is fixed (a prescribed motion).</p>\n");
            }
            for e in &eom.equations {
                s.push_str(&equation(&acceleration(e.coordinate), &e.rhs));
            }
            if !eom.reactions.is_empty() {
                s.push_str("<h3>Reactions</h3>\n");
                for r in &eom.reactions {
                    s.push_str(&equation(&symbol_mathml(r.name), &r.expr));
                }
            }
        }
        Derived::MassMatrix(form) => {
            s.push_str("<p>In the mass-matrix form <i>M q\u{308} = f</i> (row by row):</p>\n");
            for (row, f) in form.mass_matrix.iter().zip(&form.forcing) {
                let lhs = Expr::add(
                    row.iter()
                        .zip(&form.free_coordinates)
                        .filter(|(m, _)| !m.is_zero())
                        .map(|(m, q)| m * &Expr::sym(q.derivative().derivative()))
                        .collect(),
                );
                s.push_str(&equation(&to_mathml(&lhs), f));
            }
            if !form.reactions.is_empty() {
                s.push_str("<h3>Reactions (in terms of the accelerations)</h3>\n");
                for r in &form.reactions {
                    s.push_str(&equation(&symbol_mathml(r.name), &r.expr));
                }
            }
        }
    }
    // `[outputs]`, as `motus derive` prints them
    let outputs = crate::derivation::outputs(model);
    if !outputs.is_empty() {
        s.push_str("<h3>Outputs</h3>\n");
        for (name, e) in &outputs {
            s.push_str(&equation(&symbol_mathml(*name), e));
        }
    }
    s.push_str("</section>\n");
}

/// The MathML of an equilibrium's value of `q`.
fn value(q: Symbol, v: &Value) -> String {
    let q = symbol_mathml(q);
    let rhs = match v {
        Value::Exact(e) => to_mathml(e),
        Value::Family { at, period } => format!(
            "{}<mo>+</mo><mi>n</mi><mo>\u{2062}</mo>{}<mo>,</mo><mspace width=\"0.5em\"/><mi>n</mi><mo>\u{2208}</mo><mi>\u{2124}</mi>",
            to_mathml(at),
            to_mathml(period)
        ),
        Value::Number(x) => format!("<mn>{}</mn>", xml_text(&format_number(*x))),
        Value::Any => "<mtext>any</mtext>".to_owned(),
    };
    math_inline(&format!("{q}<mo>=</mo>{rhs}"))
}

fn analysis_tables(s: &mut String, analysis: &Analysis) {
    s.push_str("<h3>Equilibria</h3>\n");
    if analysis.equilibria.is_empty() {
        s.push_str("<p>None.</p>\n");
    } else {
        s.push_str("<table><tr><th>equilibrium</th><th>class (6.105)</th><th>provided</th></tr>\n");
        for e in &analysis.equilibria {
            let values: Vec<String> = e.values.iter().map(|(q, v)| value(*q, v)).collect();
            let class = e.class.map(|c| c.as_str().to_owned()).unwrap_or_else(|| "not decided".to_owned());
            let mut provided: Vec<String> = Vec::new();
            if let Some(c) = &e.exists_if {
                provided.push(format!("exists if {c}"));
            }
            if let Some(c) = &e.condition {
                provided.push(format!("at the parameter values: {c}"));
            }
            if let Some((other, c)) = &e.otherwise {
                provided.push(format!("{} when {c}", other.as_str()));
            }
            let _ = writeln!(
                s,
                "<tr><td>{}</td><td>{}</td><td>{}</td></tr>",
                values.join(", "),
                xml_text(&class),
                xml_text(&provided.join("; "))
            );
        }
        s.push_str("</table>\n");
    }
    if let Some(cf) = &analysis.closed_form {
        s.push_str("<h3>Closed form</h3>\n");
        match &cf.named {
            Some(named) => {
                for (q, text) in &named.solutions {
                    let rhs = motus_expr::parse(text).unwrap_or_else(|_| Expr::undefined());
                    s.push_str(&equation(
                        &format!("{}<mo>(</mo><mi>t</mi><mo>)</mo>", symbol_mathml(*q)),
                        &rhs,
                    ));
                }
                s.push_str("<p>where</p>\n<table>\n");
                for d in &named.definitions {
                    let _ = writeln!(
                        s,
                        "<tr><td>{}</td><td>{}</td></tr>",
                        math_inline(&format!("{}<mo>=</mo>{}", symbol_mathml(d.name), to_mathml(&d.value))),
                        xml_text(d.about)
                    );
                }
                s.push_str("</table>\n");
            }
            None => {
                for (q, e) in &cf.solutions {
                    s.push_str(&equation(&format!("{}<mo>(</mo><mi>t</mi><mo>)</mo>", symbol_mathml(*q)), e));
                }
            }
        }
        if let Some(c) = &cf.condition {
            let _ = writeln!(
                s,
                "<p class=\"note\">For the case {} (at the parameter values).</p>",
                xml_text(&c.to_string())
            );
        }
    }
}

fn analysis(s: &mut String, model: &Model, form: &Result<AnalysedForm, ModelError>) {
    s.push_str("<section id=\"analysis\"><h2>Analysis</h2>\n");
    // the form `motus analyze` works on (the mass-matrix form of linked particles; refused,
    // with the reason, for [constraints] and equations too large to analyse)
    let result = match form {
        Err(e) => Err(e.to_string()),
        Ok(form) => match analyze_chosen(model, form, &Options::default()) {
            Ok(crate::Analyzed::Done(a)) => Ok(*a),
            Ok(crate::Analyzed::Refused(why)) => Err(why),
            Err(e) => Err(e.to_string()),
        },
    };
    match result {
        Ok(a) => {
            analysis_tables(s, &a);
            s.push_str("<h3>In full (<code>motus analyze</code>)</h3>\n");
            s.push_str(&pre(&a.to_text()));
        }
        Err(why) => {
            let _ = writeln!(s, "<p class=\"note\">Not analysed: {}</p>", xml_text(&why));
        }
    }
    s.push_str("</section>\n");
}

/// The SVG as an element of the page: without an XML declaration, if it has one.
fn inline_svg(svg: &str) -> &str {
    match svg.find("<svg") {
        Some(i) => &svg[i..],
        None => svg,
    }
}

fn trajectory(s: &mut String, simulation: &Captured, svg: Option<&str>) {
    s.push_str("<section id=\"trajectory\"><h2>Trajectory (<code>motus simulate --plot</code>)</h2>\n");
    match svg {
        Some(svg) if svg.contains("<svg") => {
            s.push_str("<figure>");
            s.push_str(inline_svg(svg).trim_end());
            s.push_str("</figure>\n");
        }
        _ => s.push_str("<p class=\"note\">No plot was written.</p>\n"),
    }
    if simulation.code != 0 {
        s.push_str("<p class=\"note\">The simulation did not complete:</p>\n");
    }
    if !simulation.err.trim().is_empty() {
        s.push_str(&pre(&simulation.err));
    }
    s.push_str("</section>\n");
}

/// The whole page.
pub(crate) fn html(parts: &Parts) -> String {
    let m = parts.model;
    let mut s = String::new();
    let title = xml_text(&m.name);
    s.push_str("<!DOCTYPE html>\n<html xmlns=\"http://www.w3.org/1999/xhtml\" lang=\"en\">\n<head>\n");
    s.push_str("<meta charset=\"utf-8\"/>\n");
    let _ = writeln!(s, "<title>{title}: motus report</title>");
    let _ = writeln!(s, "<style>{STYLE}</style>\n</head>\n<body>");
    let _ = writeln!(s, "<h1>{title}</h1>");
    if !m.source.is_empty() {
        let _ = writeln!(s, "<p>Source: {}</p>", xml_text(&m.source));
    }
    let free: Vec<String> =
        parts.derived.free_coordinates().iter().map(|q| math_inline(&symbol_mathml(*q))).collect();
    let _ = writeln!(
        s,
        "<p>Free coordinates: {}. Time derivatives are written with dots over the letter.</p>",
        if free.is_empty() { "none".to_owned() } else { free.join(", ") }
    );
    s.push_str("<nav><a href=\"#equations\">Equations</a> · <a href=\"#analysis\">Analysis</a> · <a href=\"#trajectory\">Trajectory</a> · <a href=\"#derivation\">Derivation</a> · <a href=\"#model\">Model file</a></nav>\n");
    equations(&mut s, m, parts.derived);
    analysis(&mut s, m, &parts.analysis);
    trajectory(&mut s, parts.simulation, parts.svg);
    s.push_str("<section id=\"derivation\"><h2>Derivation (<code>motus derive --trace</code>)</h2>\n");
    s.push_str(&pre(parts.trace));
    s.push_str("</section>\n<section id=\"model\"><h2>Model file</h2>\n");
    s.push_str(&pre(parts.source));
    let _ = writeln!(
        s,
        "</section>\n<footer><p class=\"note\">Written by motus {}.</p></footer>\n</body>\n</html>",
        env!("CARGO_PKG_VERSION")
    );
    s
}
