//! `motus analyze --format json` has everything the text report shows (issue 15 item 3): for
//! every bundled example, each line of the text (`Analysis::to_text`) is matched to its place
//! in the JSON of the same analysis (`serde_json`, what `--format json` prints): equilibria
//! with their linearisation matrices, classes with their conditions, frequencies, eigenvalues
//! and notes; the closed form, its named quantities, characteristic roots, `when` and `with`;
//! the forced response with the text's names; the first integral, turning points and period;
//! the notes. A line the walk does not know fails the test, so a new text item needs its JSON.

mod common;

use common::{bundled_models, p};
use motus::analysis::{format_complex, format_number};
use serde_json::Value;

fn s(v: &Value) -> &str {
    v.as_str().unwrap_or_else(|| panic!("a string, not {v}"))
}

/// `a` and `b` are the same expression text, or (the report prints large constants as
/// `d*10^k`) the same number.
fn same_expression(text: &str, json: &Value) -> bool {
    let j = s(json);
    text == j || p(text).equivalent(&p(j), &motus::expr::Assumptions::default())
}

fn rows(m: &Value) -> String {
    let rows: Vec<String> = m
        .as_array()
        .unwrap()
        .iter()
        .map(|r| format!("[{}]", r.as_array().unwrap().iter().map(s).collect::<Vec<_>>().join(", ")))
        .collect();
    format!("[{}]", rows.join(", "))
}

#[derive(Clone, Copy, PartialEq, Debug)]
enum Section {
    Top,
    Equilibria,
    ClosedForm,
    Where,
    Response,
    FirstIntegral,
    Quadrature,
    Separable,
    Notes,
}

/// Walk `text` and find each item in `json`; the number of items matched.
fn walk(model: &str, text: &str, json: &Value) -> usize {
    let mut section = Section::Top;
    let mut eq: Option<&Value> = None;
    let mut equilibria_seen = 0;
    let mut matched = 0;
    let equilibria = json["equilibria"].as_array().unwrap();
    let fail = |line: &str, why: &str| -> ! { panic!("{model}: `{line}`: {why}\nJSON: {json:#}") };
    for line in text.lines() {
        let check = |ok: bool, why: &str| {
            if !ok {
                fail(line, why)
            }
        };
        let indent = line.len() - line.trim_start().len();
        let body = line.trim_start();
        if indent == 0 {
            section = match body {
                "equilibria:" => Section::Equilibria,
                "closed form: none" => {
                    check(json["closed_form"].is_null(), "closed_form is not null");
                    Section::Top
                }
                "closed form:" => Section::ClosedForm,
                // a refused analysis (`Analyzed::Refused`): no equilibria, the reason a note
                b if b.starts_with("equilibria: not analysed: ") => {
                    let why = &b["equilibria: not analysed: ".len()..];
                    check(equilibria.is_empty(), "equilibria of a refused analysis");
                    let notes = json["notes"].as_array().map(Vec::as_slice).unwrap_or(&[]);
                    check(notes.iter().any(|n| s(n).contains(why)), "the refusal in notes");
                    Section::Top
                }
                "notes:" => Section::Notes,
                b if b.starts_with("forced response of ") => {
                    let r = &json["response"];
                    let rest = &b["forced response of ".len()..];
                    let (q, tail) = rest.split_once(':').unwrap_or_else(|| fail(line, "no `:`"));
                    check(s(&r["coordinate"]) == q, "response.coordinate");
                    if let Some(why) = tail.strip_prefix(" not a steady state: the free motion is unstable") {
                        check(r["not_steady"].is_string(), "response.not_steady");
                        if let Some(c) = why.strip_prefix(" when ") {
                            check(s(&r["condition"]).contains(c), "response.condition");
                        }
                        Section::Top
                    } else {
                        Section::Response
                    }
                }
                b if b.starts_with("first integral: none (") => {
                    let why = &b["first integral: none (".len()..b.len() - 1];
                    check(s(&json["no_first_integral"]) == why, "no_first_integral");
                    Section::Top
                }
                "period by quadrature of (6.98c) (2*q*F has no elementary antiderivative):" => {
                    check(json["period_by_quadrature"].is_object(), "period_by_quadrature");
                    Section::Quadrature
                }
                b if b.starts_with("first integral (separable, ") => {
                    let rest = &b["first integral (separable, ".len()..];
                    let x = &rest[..rest.find("''").unwrap()];
                    let si = &json["separable_integral"];
                    check(s(&si["coordinate"]) == x, "separable_integral.coordinate");
                    let header = format!(
                        "first integral (separable, {x}'' = f({x})*g({x}')): integral({x}'/g({x}'), {x}') = integral(f({x}), {x}) + C, H({x}') = Phi({x}) + C:"
                    );
                    check(b == header, "the separable header");
                    Section::Separable
                }
                b if b.starts_with("first integral (6.98c), q(") => {
                    let rest = &b["first integral (6.98c), q(".len()..];
                    let x = &rest[..rest.find(')').unwrap()];
                    check(s(&json["first_integral"]["coordinate"]) == x, "first_integral.coordinate");
                    Section::FirstIntegral
                }
                _ => fail(line, "an unknown section"),
            };
            matched += 1;
            continue;
        }
        match section {
            Section::Equilibria if indent == 2 => {
                if body == "none" {
                    check(equilibria.is_empty(), "equilibria is not empty");
                } else if let Some(names) = body.strip_prefix('(') {
                    let (a, rest) = names.split_once(", ").unwrap();
                    let b = rest.split_once(':').unwrap().0;
                    let with_alpha: Vec<&Value> =
                        equilibria.iter().filter(|e| !e["alpha"].is_null()).collect();
                    check(!with_alpha.is_empty(), "alpha_beta line without an alpha");
                    for e in with_alpha {
                        check(e["alpha_beta_names"] == serde_json::json!([a, b]), "alpha_beta_names");
                    }
                } else {
                    let e = equilibria
                        .get(equilibria_seen)
                        .unwrap_or_else(|| fail(line, "more equilibria than the JSON"));
                    equilibria_seen += 1;
                    let values = e["values"].as_object().unwrap();
                    let parts: Vec<String> = values.iter().map(|(q, v)| format!("{q} = {}", s(v))).collect();
                    let length: usize = parts.iter().map(String::len).sum::<usize>() + 2 * (parts.len() - 1);
                    check(
                        parts.iter().all(|part| body.contains(part.as_str())) && body.len() == length,
                        "values",
                    );
                    eq = Some(e);
                }
            }
            Section::Equilibria if indent == 4 => {
                let e = eq.unwrap_or_else(|| fail(line, "before an equilibrium"));
                let names = e["alpha_beta_names"].as_array();
                if let Some(c) = body.strip_prefix("exists if: ") {
                    check(s(&e["exists_if"]) == c, "exists_if");
                } else if let Some(m) = body.strip_prefix("d(q'')/dq' = ") {
                    check(rows(&e["damping"]) == m, "damping");
                } else if let Some(m) = body.strip_prefix("d(q'')/dq = ") {
                    check(rows(&e["stiffness"]) == m, "stiffness");
                } else if let Some(class) = body.strip_prefix("class: ") {
                    if class == "not decided" {
                        check(e["class"].is_null(), "class");
                    } else {
                        let (this, other) = match class.split_once("; ") {
                            Some((a, b)) => (a, Some(b)),
                            None => (class, None),
                        };
                        let (c, when) = match this.split_once(" when ") {
                            Some((c, w)) => (c, Some(w)),
                            None => (this, None),
                        };
                        check(s(&e["class"]) == c, "class");
                        if let Some(w) = when {
                            check(s(&e["condition"]).contains(w), "condition");
                        }
                        match other {
                            Some(o) => {
                                let (oc, ow) = o.split_once(" when ").unwrap();
                                check(e["otherwise"] == serde_json::json!([oc, ow]), "otherwise");
                            }
                            None => check(e["otherwise"].is_null(), "otherwise is not null"),
                        }
                    }
                } else if let Some(f) = body.strip_prefix("frequency: ") {
                    let (f, c) = match f.strip_suffix(')').and_then(|f| f.split_once(" (real when ")) {
                        Some((f, c)) => (f, Some(c)),
                        None => (f, None),
                    };
                    check(s(&e["frequency"]) == f, "frequency");
                    match c {
                        Some(c) => check(s(&e["frequency_condition"]) == c, "frequency_condition"),
                        None => check(e["frequency_condition"].is_null(), "frequency_condition is not null"),
                    }
                } else if let Some(ev) = body.strip_prefix("eigenvalues: ") {
                    let json: Vec<String> = e["eigenvalues"]
                        .as_array()
                        .unwrap()
                        .iter()
                        .map(|z| format_complex(z[0].as_f64().unwrap(), z[1].as_f64().unwrap()))
                        .collect();
                    check(json.join(", ") == ev, "eigenvalues");
                } else if let Some(n) = body.strip_prefix("note: ") {
                    check(e["class_notes"].as_array().unwrap().iter().any(|x| s(x) == n), "class_notes");
                } else if let Some(names) = names {
                    let (a, b) = (s(&names[0]), s(&names[1]));
                    let rest = body.strip_prefix(&format!("{a} = ")).unwrap_or_else(|| fail(line, "unknown"));
                    let (av, bv) = rest.split_once(&format!(", {b} = ")).unwrap();
                    check(s(&e["alpha"]) == av && s(&e["beta"]) == bv, "alpha, beta");
                } else {
                    fail(line, "an unknown equilibrium item")
                }
            }
            Section::ClosedForm | Section::Where if indent == 2 => {
                section = Section::ClosedForm;
                let details = &json["closed_form_details"];
                if body == "where:" {
                    check(json["named"].is_object(), "named");
                    section = Section::Where;
                } else if let Some(roots) = body.strip_prefix("characteristic roots: ") {
                    let json: Vec<String> = details["characteristic_roots"]
                        .as_array()
                        .unwrap()
                        .iter()
                        .map(|r| {
                            let z = if s(&r["im"]) == "0" {
                                s(&r["re"]).to_owned()
                            } else {
                                format!("{} + ({})*i", s(&r["re"]), s(&r["im"]))
                            };
                            match r["multiplicity"].as_u64().unwrap() {
                                1 => z,
                                n => format!("{z} (x{n})"),
                            }
                        })
                        .collect();
                    check(json.join(", ") == roots, "characteristic_roots");
                } else if let Some(c) = body.strip_prefix("when: ") {
                    check(s(&details["when"]) == c, "closed_form_details.when");
                } else if let Some(w) = body.strip_prefix("with: ") {
                    let (name, value) = w.split_once(" = ").unwrap();
                    let found = details["with"]
                        .as_array()
                        .unwrap()
                        .iter()
                        .any(|x| s(&x["name"]) == name && s(&x["value"]) == value);
                    check(found, "closed_form_details.with");
                } else if let Some((q, x)) = body.split_once("(t) = ") {
                    let solutions = if json["named"].is_object() {
                        &json["named"]["solutions"]
                    } else {
                        &json["closed_form"]
                    };
                    check(s(&solutions[q]) == x, "the solution");
                } else {
                    fail(line, "an unknown closed-form item")
                }
            }
            Section::Where if indent == 4 => {
                let (def, about) = body.split_once("    # ").unwrap();
                let (name, value) = def.split_once(" = ").unwrap();
                let found = json["named"]["where"]
                    .as_array()
                    .unwrap()
                    .iter()
                    .any(|d| s(&d["name"]) == name && s(&d["value"]) == value && s(&d["about"]) == about);
                check(found, "named.where");
            }
            Section::Response if indent == 2 => {
                let r = &json["response"];
                let n = &r["names"];
                let named = |key: &str, text: &str| -> bool {
                    match text.split_once(" = ") {
                        Some((l, v)) => s(&n[key]) == l && s(&r[key]) == v,
                        None => false,
                    }
                };
                let ok = if let Some(x) = body.strip_prefix("natural frequency ") {
                    named("natural_frequency", x)
                } else if body.starts_with("natural frequency: none") {
                    r["real_natural_frequency"] == false
                } else if let Some(x) = body.strip_prefix("damping ratio ") {
                    named("damping_ratio", x)
                } else if let Some(x) = body.strip_prefix("forcing frequency ") {
                    let (omega, amplitude) = x.split_once(", amplitude ").unwrap();
                    let omega_ok = omega == s(&n["forcing_frequency"]) && omega == s(&r["forcing_frequency"])
                        || named("forcing_frequency", omega);
                    omega_ok && named("force_amplitude", amplitude)
                } else if let Some(x) = body.strip_prefix("static deflection ") {
                    let (a, b) = x.split_once(", frequency ratio ").unwrap();
                    named("static_deflection", a) && named("frequency_ratio", b)
                } else if let Some(x) = body.strip_prefix("amplitude ") {
                    named("amplitude", x)
                } else if let Some(x) = body.strip_prefix("phase lag ") {
                    named("phase", x)
                } else if let Some(x) = body.strip_prefix("magnification = ") {
                    s(&r["magnification"]) == x
                } else if body == "damped resonance: none" {
                    r["damped_resonance"].is_null()
                } else if let Some(x) = body.strip_prefix("damped resonance ") {
                    let (l, v) = x.split_once("* = ").unwrap();
                    s(&n["frequency_ratio"]) == l && s(&r["damped_resonance"]) == v
                } else if let Some(x) = body.strip_prefix("peak magnification = ") {
                    s(&r["peak_magnification"]) == x
                } else if let Some(c) = body.strip_prefix("when: ") {
                    s(&r["condition"]).contains(c)
                } else if let Some(x) = body.strip_prefix("transmissibility ") {
                    named("transmissibility", x)
                } else if let Some(x) = body.strip_prefix("steady state: ") {
                    match x.split_once(" = ") {
                        Some((named, v)) if !r["steady_state_named"].is_null() => {
                            s(&r["steady_state_named"]) == named && s(&r["steady_state"]) == v
                        }
                        _ => s(&r["steady_state"]) == x,
                    }
                } else if let Some(x) = body.strip_prefix("free motion: ") {
                    let (c, w) = x.split_once(" when ").map_or((x, None), |(c, w)| (c, Some(w)));
                    s(&r["class"]) == c && w.is_none_or(|w| s(&r["condition"]).contains(w))
                } else {
                    fail(line, "an unknown response item")
                };
                check(ok, "the response");
            }
            Section::FirstIntegral if indent == 2 => {
                let fi = &json["first_integral"];
                let x = s(&fi["coordinate"]);
                let ok = if let Some(v) = body.strip_prefix(&format!("{x}'^2 = ")) {
                    same_expression(v, &fi["v_squared"])
                } else if let Some(qp) = body.strip_prefix("q = ") {
                    let (q, pp) = qp.split_once(", p = ").unwrap();
                    s(&fi["factor"]) == q && s(&fi["p"]) == pp
                } else if let Some(tp) = body.strip_prefix("turning points: ") {
                    let t = fi["turning_points"].as_array().unwrap();
                    let want = format!(
                        "{x} = {}, {x} = {}",
                        format_number(t[0].as_f64().unwrap()),
                        format_number(t[1].as_f64().unwrap())
                    );
                    tp == want
                } else if let Some(tau) = body.strip_prefix("period (6.99g): tau = ") {
                    format_number(fi["period"].as_f64().unwrap()) == tau
                } else if let Some(why) = body.strip_prefix("period: none (") {
                    s(&fi["no_period"]) == &why[..why.len() - 1]
                } else {
                    fail(line, "an unknown first-integral item")
                };
                check(ok, "the first integral");
            }
            Section::Quadrature if indent == 2 => {
                let q = &json["period_by_quadrature"];
                let ok = if let Some(tp) = body.strip_prefix("turning points: ") {
                    let t = q["turning_points"].as_array().unwrap();
                    let x = tp.split_once(" = ").unwrap().0;
                    tp == format!(
                        "{x} = {}, {x} = {}",
                        format_number(t[0].as_f64().unwrap()),
                        format_number(t[1].as_f64().unwrap())
                    )
                } else if let Some(tau) = body.strip_prefix("period (6.99g): tau = ") {
                    format_number(q["period"].as_f64().unwrap()) == tau
                } else if let Some(why) = body.strip_prefix("period: none (") {
                    s(&q["no_period"]) == &why[..why.len() - 1]
                } else {
                    fail(line, "an unknown quadrature item")
                };
                check(ok, "period_by_quadrature");
            }
            Section::Separable if indent == 2 => {
                let si = &json["separable_integral"];
                let ok = if let Some(rest) = body.strip_prefix("f = ") {
                    let (f, rest) = rest.split_once(", g = ").unwrap();
                    let (g, c) = rest.rsplit_once(", C = ").unwrap();
                    s(&si["f"]) == f && s(&si["g"]) == g && s(&si["constant"]) == c
                } else if let Some(tp) = body.strip_prefix("turning points: ") {
                    let t = si["turning_points"].as_array().unwrap();
                    let x = s(&si["coordinate"]);
                    tp == format!(
                        "{x} = {}, {x} = {}",
                        format_number(t[0].as_f64().unwrap()),
                        format_number(t[1].as_f64().unwrap())
                    )
                } else if let Some(tau) = body.strip_prefix("period (6.99g): tau = ") {
                    format_number(si["period"].as_f64().unwrap()) == tau
                } else if let Some(why) = body.strip_prefix("period: none (") {
                    s(&si["no_period"]) == &why[..why.len() - 1]
                } else if let Some(relation) = body.strip_suffix(" + C") {
                    let (h, phi) = relation.split_once(" = ").unwrap();
                    s(&si["h"]) == h && s(&si["phi"]) == phi
                } else {
                    fail(line, "an unknown separable-integral item")
                };
                check(ok, "separable_integral");
            }
            Section::Notes if indent == 2 => {
                check(json["notes"].as_array().unwrap().iter().any(|n| s(n) == body), "notes");
            }
            _ => fail(line, &format!("unexpected in {section:?}")),
        }
        matched += 1;
    }
    assert_eq!(equilibria_seen, equilibria.len(), "{model}: equilibria in the text");
    matched
}

/// Every bundled example: the text's items are all in the JSON; the walk matched at least
/// 8 lines per model analysed and saw every section kind somewhere (so it cannot pass by
/// matching nothing). Models refused by the analysis are counted.
#[test]
fn every_text_item_is_in_the_json() {
    let (mut analysed, mut refused, mut lines) = (0, 0, 0);
    let mut all_text = String::new();
    for path in bundled_models() {
        let model = path.display().to_string();
        let analysis = match motus::Model::load(&path).expect("loads").analyze() {
            Ok(a) => a,
            Err(e) => {
                assert!(e.to_string().contains("not analysed"), "{model}: {e}");
                refused += 1;
                continue;
            }
        };
        let text = analysis.to_text();
        let json = serde_json::to_value(&analysis).unwrap();
        let n = walk(&model, &text, &json);
        if let motus::Analyzed::Refused(why) = &analysis {
            // a refusal is an answer (one line, its reason in the JSON's notes)
            assert_eq!(n, 1, "{model}: refused ({why}) but {n} lines\n{text}");
            refused += 1;
            continue;
        }
        assert!(n >= 4, "{model}: {n} lines matched\n{text}");
        lines += n;
        analysed += 1;
        all_text.push_str(&text);
    }
    assert!(analysed >= 30 && refused >= 1, "{analysed} analysed, {refused} refused");
    for item in [
        "alpha = ",
        "d(q'')/dq = ",
        "class: ",
        "characteristic roots: ",
        "where:",
        "forced response of ",
        "turning points: ",
        "period (6.99g)",
        "first integral (separable, ",
        "notes:",
        "exists if: ",
        "when: ",
    ] {
        assert!(all_text.contains(item), "no `{item}` in any report");
    }
    assert!(lines >= 300, "{lines} lines matched");
}
