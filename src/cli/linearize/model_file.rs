//! `motus linearize MODEL --about POINT --model OUT.toml`: a model file whose equations of
//! motion are the linearised ones, which motus reads back like any other.
//!
//! The format has no "equation" entry, so each free coordinate `q` becomes a particle whose
//! equation of motion is `q'' = f_lin` exactly: a length on a straight line (intrinsic,
//! curvature 0) pushed by `M*f_lin*e_t`, or an angle on a circle of radius `R` (cylindrical,
//! `r` and `z` fixed) pushed by `M*R*f_lin*e_phi`, its centripetal component balanced by the
//! known force `-M*R*q'^2*e_r`. `M` (kg) and `R` (m) are new parameters of value 1, so the
//! dimension check of the file read back is that of the linear equations themselves. The
//! parameters (values, units, descriptions, signs), `[initial]` (expressions kept) and the
//! numeric `[simulate]` settings are carried over; `stop_when` and `[outputs]` are not (they
//! may name reactions and fixed coordinates the linear model does not have), and a comment
//! says so.

use std::collections::BTreeSet;
use std::fmt::Write as _;

use motus_expr::{Expr, Symbol};
use motus_model::Model;
use motus_model::motus_mechanics::SystemKind;

/// The text of the model file: `point` the rest point, `rhs` the linear right-hand side of
/// each free coordinate, in the order of `coordinates`.
pub(super) fn model_text(
    model: &Model,
    input: &str,
    point: &[(Symbol, Expr)],
    coordinates: &[Symbol],
    rhs: &[Expr],
) -> String {
    let mut used: BTreeSet<String> = BTreeSet::new();
    used.extend(model.parameters.iter().map(|p| p.symbol.name().to_owned()));
    used.extend(model.unknowns.iter().map(|(s, _)| s.name().to_owned()));
    for particle in &model.problem.particles {
        used.insert(particle.name.clone());
        used.extend(particle.placement.coordinates.iter().map(|(s, _)| s.name().to_owned()));
    }
    let mut fresh = |base: &str| -> String {
        let name = std::iter::once(base.to_owned())
            .chain((1..).map(|n| format!("{base}_{n}")))
            .find(|n| !used.contains(n))
            .expect("an unused name");
        used.insert(name.clone());
        name
    };
    let angles: Vec<bool> = coordinates.iter().map(|q| is_angle(model, *q)).collect();
    let with_units = model.parameters.iter().any(|p| p.unit.is_some());
    let mass = fresh("mass_lin");
    let radius = angles.iter().any(|a| *a).then(|| fresh("radius_lin"));
    let at: Vec<String> = point.iter().map(|(q, v)| format!("{q} = {v}")).collect();
    let at = at.join(", ");

    let mut s = String::new();
    let _ = writeln!(s, "# Written by `motus linearize` from {}: the equations of motion of", quoted(input));
    let _ = writeln!(s, "# that model linearised about the rest point {at}.");
    let _ =
        writeln!(s, "# Each free coordinate is a particle of mass {mass} whose equation is the coordinate's");
    match &radius {
        Some(r) => {
            let _ = writeln!(
                s,
                "# linear equation: a length on a straight line (intrinsic, curvature 0), an angle on a"
            );
            let _ = writeln!(
                s,
                "# circle of radius {r} (cylindrical), its centripetal part balanced by the force `hold`."
            );
        }
        None => {
            let _ = writeln!(s, "# linear equation, on a straight line (intrinsic, curvature 0).");
        }
    }
    if !model.stop_when.is_empty() || !model.outputs.is_empty() {
        let _ = writeln!(
            s,
            "# Not carried over: [simulate] stop_when and [outputs] (they may name reactions and fixed"
        );
        let _ = writeln!(s, "# coordinates this model does not have).");
    }
    let _ = writeln!(s, "name = {}", quoted(&format!("{} (linearised about {at})", model.name)));
    if !model.source.is_empty() {
        let _ = writeln!(s, "source = {}", quoted(&model.source));
    }
    s.push_str("\n[parameters]\n");
    for info in &model.parameters {
        let mut fields = vec![format!("value = {}", number(info.value))];
        if let Some(unit) = &info.unit {
            fields.push(format!("unit = {}", quoted(unit)));
        }
        if let Some(about) = &info.about {
            fields.push(format!("about = {}", quoted(about)));
        }
        if !info.positive {
            fields.push("positive = false".to_owned());
        }
        let _ = writeln!(s, "{} = {{ {} }}", info.symbol, fields.join(", "));
    }
    let unit = |u: &str| if with_units { format!(", unit = {}", quoted(u)) } else { String::new() };
    let _ = writeln!(
        s,
        "{mass} = {{ value = 1.0{}, about = \"the mass of each coordinate's particle (any value)\" }}",
        unit("kg")
    );
    if let Some(r) = &radius {
        let _ = writeln!(
            s,
            "{r} = {{ value = 1.0{}, about = \"the radius of an angle's circle (any value)\" }}",
            unit("m")
        );
    }
    for ((q, f), angle) in coordinates.iter().zip(rhs).zip(&angles) {
        let particle = fresh(&format!("lin_{q}"));
        let _ = writeln!(s, "\n[particles.{particle}]");
        let _ = writeln!(s, "mass = {}", quoted(&mass));
        match (&radius, angle) {
            (Some(r), true) => {
                let (rn, zn) = (fresh(&format!("r_lin_{q}")), fresh(&format!("z_lin_{q}")));
                let _ = writeln!(
                    s,
                    "coordinates = {{ system = \"cylindrical\", names = [{}, {}, {}], fixed = {{ {rn} = {}, {zn} = \"0\" }} }}",
                    quoted(&rn),
                    quoted(q.name()),
                    quoted(&zn),
                    quoted(r)
                );
                let _ = writeln!(
                    s,
                    "forces = {{ linear = {}, hold = {} }}",
                    quoted(&format!("{mass}*{r}*({f})*e_phi")),
                    quoted(&format!("-{mass}*{r}*{q}'^2*e_r"))
                );
            }
            _ => {
                let _ = writeln!(
                    s,
                    "coordinates = {{ system = \"intrinsic\", names = [{}], curvature = \"0\" }}",
                    quoted(q.name())
                );
                let _ = writeln!(s, "forces = {{ linear = {} }}", quoted(&format!("{mass}*({f})*e_t")));
            }
        }
    }
    if !model.initial.is_empty() {
        s.push_str("\n[initial]\n");
        for initial in &model.initial {
            let value = match &initial.expression {
                Some(e) => quoted(&e.to_string()),
                None => number(initial.value),
            };
            let _ = writeln!(s, "{} = {value}", quoted(&initial.coordinate.to_string()));
        }
    }
    let settings = &model.simulate;
    let numbers = [
        ("t0", settings.t0.as_ref().map(|v| number(v.value))),
        ("t_end", settings.t_end.as_ref().map(|v| number(v.value))),
        ("dt", settings.dt.as_ref().map(|v| number(v.value))),
        ("method", settings.method.as_ref().map(|v| quoted(&v.value))),
        ("rtol", settings.rtol.as_ref().map(|v| number(v.value))),
        ("atol", settings.atol.as_ref().map(|v| number(v.value))),
        ("max_steps", settings.max_steps.as_ref().map(|v| v.value.to_string())),
        ("max_step", settings.max_step.as_ref().map(|v| number(v.value))),
    ];
    if numbers.iter().any(|(_, v)| v.is_some()) {
        s.push_str("\n[simulate]\n");
        for (key, value) in numbers {
            if let Some(v) = value {
                let _ = writeln!(s, "{key} = {v}");
            }
        }
    }
    s
}

/// Whether the free coordinate `q` is an angle (cylindrical `phi`, spherical `theta`, `phi`).
fn is_angle(model: &Model, q: Symbol) -> bool {
    model.problem.particles.iter().any(|p| {
        p.placement.coordinates.iter().position(|(c, _)| *c == q).is_some_and(|i| {
            matches!((p.placement.system, i), (SystemKind::Cylindrical, 1) | (SystemKind::Spherical, 1 | 2))
        })
    })
}

/// A TOML float that reads back to the same bits (`{:?}` is the shortest round trip and
/// always has a `.` or an exponent).
fn number(v: f64) -> String {
    format!("{v:?}")
}

/// A TOML basic string: `"` and `\` escaped, every control character as `\uXXXX`.
pub(super) fn quoted(text: &str) -> String {
    let mut out = String::with_capacity(text.len() + 2);
    out.push('"');
    for c in text.chars() {
        match c {
            '"' => out.push_str("\\\""),
            '\\' => out.push_str("\\\\"),
            c if c.is_control() => {
                let _ = write!(out, "\\u{:04X}", c as u32);
            }
            c => out.push(c),
        }
    }
    out.push('"');
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn quoted_strings_read_back_as_written() {
        for text in ["plain", "a \"quote\"", "back\\slash", "new\nline\ttab\u{7f}", "ünï ✓", "'''"] {
            let doc = format!("key = {}", quoted(text));
            let table: toml::Table = doc.parse().unwrap_or_else(|e| panic!("{doc}: {e}"));
            assert_eq!(table["key"].as_str(), Some(text), "{doc}");
        }
    }

    #[test]
    fn numbers_read_back_to_the_same_bits() {
        for v in [0.0, 1.0, -2.5, 7.292e-5, 1e16, 1e-300, 0.1 + 0.2, f64::MAX] {
            let doc = format!("key = {}", number(v));
            let table: toml::Table = doc.parse().unwrap_or_else(|e| panic!("{doc}: {e}"));
            assert_eq!(table["key"].as_float().map(f64::to_bits), Some(v.to_bits()), "{doc}");
        }
    }
}
