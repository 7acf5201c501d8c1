//! Reading a model file: TOML with spans to a [`Model`], checking every name and expression
//! and reporting mistakes at their bytes in the file.
//!
//! Every [`Ast`] read from the file has its spans moved into the file (the string's start,
//! plus its opening quote), so that later errors about a part of an expression — those of
//! [`motus_mechanics::derive`] included — point into the file directly.

use motus_expr::{
    Assumptions, Ast, AstKind, Expr, Span, Substitution, Symbol, TimeDerivative, check_divisors,
    check_divisors_where, parse_ast,
};
use motus_mechanics::forces::{ALL_BASIS_NAMES, Context, ForceErrorKind, Value, eval};
use motus_mechanics::{
    Coordinate, Fictitious, Force, ForceError, Frame, Particle, Placement, Problem, SystemKind, Vector,
};
use toml::Spanned;
use toml::de::{DeString, DeTable, DeValue};

use crate::error::{ModelError, SourceFile};
use crate::units::{self, Dim};
use crate::{Model, ModelSpans, ParameterInfo, ParticleSpans, StopCondition};
use std::collections::{BTreeMap, BTreeSet};
use std::ops::Div;

/// The name of the particle of a one-particle model: `pos_P` and `vel_P` name its position
/// and velocity.
pub(crate) const PARTICLE: &str = "P";

const TOP_KEYS: [&str; 11] = [
    "name",
    "source",
    "mass",
    "parameters",
    "coordinates",
    "unknowns",
    "forces",
    "frame",
    "initial",
    "simulate",
    "particles",
];
/// The keys of a particle's coordinates; `names` only for a particle of several.
const COORDINATE_KEYS: [&str; 5] = ["system", "fixed", "curvature", "path", "names"];
const PARTICLE_KEYS: [&str; 3] = ["mass", "coordinates", "forces"];
const SIMULATE_KEYS: [&str; 9] =
    ["t0", "t_end", "dt", "method", "rtol", "atol", "max_steps", "max_step", "stop_when"];
const FRAME_KEYS: [&str; 3] = ["angular_velocity", "origin_acceleration", "fictitious"];
const PARAMETER_KEYS: [&str; 4] = ["value", "unit", "about", "positive"];
const FICTITIOUS: [&str; 4] = ["coriolis", "centripetal", "euler", "translation"];

type Item<'i> = Spanned<DeValue<'i>>;
type Key<'i> = Spanned<DeString<'i>>;

fn span<T>(s: &Spanned<T>) -> Span {
    s.span().into()
}

/// A table's entries in the order they are written.
fn entries<'t, 'i>(table: &'t DeTable<'i>) -> Vec<(&'t Key<'i>, &'t Item<'i>)> {
    let mut v: Vec<_> = table.iter().collect();
    v.sort_by_key(|(k, _)| k.span().start);
    v
}

fn type_name(v: &DeValue<'_>) -> &'static str {
    match v {
        DeValue::String(_) => "a string",
        DeValue::Integer(_) => "an integer",
        DeValue::Float(_) => "a float",
        DeValue::Boolean(_) => "a boolean",
        DeValue::Datetime(_) => "a date",
        DeValue::Array(_) => "an array",
        DeValue::Table(_) => "a table",
    }
}

/// Where an expression may be written, which decides the names it may use.
#[derive(Clone, Copy, PartialEq, Eq)]
enum Scope {
    Force,
    Fixed,
    Curvature,
    Path,
    Frame,
    Mass,
}

/// A name and what it names, for clashes.
struct Declared {
    what: &'static str,
    span: Option<Span>,
}

/// What the reader knows of a particle: its coordinates' names (in the system's order) and
/// which of them are free.
struct ParticleScope {
    name: String,
    system: SystemKind,
    coordinates: Vec<Symbol>,
    free: Vec<Symbol>,
}

struct Reader<'s> {
    file: SourceFile,
    src: &'s str,
    particles: Vec<ParticleScope>,
    /// The particle whose parts are being read.
    current: usize,
    parameters: Vec<Symbol>,
    /// The same, for lookups (a model may declare 10^5 parameters).
    parameter_set: BTreeSet<Symbol>,
    unknowns: Vec<Symbol>,
    declared: BTreeMap<Symbol, Declared>,
    /// What is known of the parameters' signs (once they are read), for the zero tests of
    /// divisors.
    assumptions: Assumptions,
    /// Expressions whose dimension must be checked once every unit is known: the
    /// expression, the dimension its place needs, the place (`force `drag``) and what it is.
    dim_checks: Vec<(Ast, Dim, String, &'static str)>,
}

/// The offset of a string value's text within its TOML literal `raw` (after the opening
/// quotes, and the newline that opens a multi-line string), or `None` if the literal's text is
/// not the decoded value (it has escapes or line continuations).
fn text_offset(raw: &str, decoded: &str) -> Option<usize> {
    let delim = ["\"\"\"", "'''", "\"", "'"].into_iter().find(|d| raw.starts_with(d))?;
    let mut at = delim.len();
    if delim.len() == 3 {
        for nl in ["\r\n", "\n"] {
            if raw[at..].starts_with(nl) {
                at += nl.len();
                break;
            }
        }
    }
    let body = &raw[at..];
    (body.starts_with(decoded) && body[decoded.len()..].starts_with(delim)).then_some(at)
}

/// The symbol a name is, if it is one (`phi`, or with `primes` allowed `phi'`). A declared
/// name starts with a letter: `_` and `_x` lex as names but read as placeholders, and the
/// exported Rust and C could not declare `_`.
fn symbol_name(name: &str, max_order: u8) -> Option<Symbol> {
    if !name.starts_with(|c: char| c.is_ascii_alphabetic()) {
        return None;
    }
    match parse_ast(name) {
        Ok(Ast { kind: AstKind::Sym(s), span })
            if span.start == 0 && span.end == name.len() && s.order() <= max_order =>
        {
            Some(s)
        }
        _ => None,
    }
}

impl<'s> Reader<'s> {
    fn wrong_type(&self, key: &str, expected: &'static str, item: &Item<'_>) -> ModelError {
        ModelError::WrongType {
            file: self.file.clone(),
            key: key.to_owned(),
            expected,
            found: type_name(item.get_ref()),
            span: span(item),
        }
    }

    fn unknown_key(
        &self,
        what: &'static str,
        key: &Key<'_>,
        place: &str,
        known: &[&'static str],
    ) -> ModelError {
        ModelError::UnknownKey {
            file: self.file.clone(),
            what,
            name: key.get_ref().to_string(),
            place: place.to_owned(),
            span: span(key),
            known: known.to_vec(),
        }
    }

    fn table<'t, 'i>(&self, key: &str, item: &'t Item<'i>) -> Result<&'t DeTable<'i>, ModelError> {
        item.get_ref().as_table().ok_or_else(|| self.wrong_type(key, "a table", item))
    }

    fn string<'t>(&self, key: &str, item: &'t Item<'_>) -> Result<&'t str, ModelError> {
        item.get_ref().as_str().ok_or_else(|| self.wrong_type(key, "a string", item))
    }

    fn number(&self, key: &str, item: &Item<'_>) -> Result<f64, ModelError> {
        let value = match item.get_ref() {
            DeValue::Integer(i) => {
                i64::from_str_radix(&i.as_str().replace('_', ""), i.radix()).ok().map(|v| v as f64)
            }
            DeValue::Float(f) => f.as_str().replace('_', "").parse::<f64>().ok(),
            _ => None,
        };
        value.filter(|v| v.is_finite()).ok_or_else(|| self.wrong_type(key, "a finite number", item))
    }

    fn declare(&mut self, symbol: Symbol, what: &'static str, at: Option<Span>) -> Result<(), ModelError> {
        if let Some(first) = self.declared.get(&symbol) {
            return Err(ModelError::DuplicateName {
                file: self.file.clone(),
                name: symbol.name().to_owned(),
                first: first.what,
                first_span: first.span,
                second: what,
                span: at.unwrap_or_default(),
            });
        }
        self.declared.insert(symbol, Declared { what, span: at });
        Ok(())
    }

    /// A declared name (a parameter's or an unknown's): a plain symbol, not taken.
    fn name(&mut self, key: &Key<'_>, what: &'static str) -> Result<Symbol, ModelError> {
        let name = key.get_ref().as_ref();
        let symbol = symbol_name(name, 0).ok_or_else(|| ModelError::InvalidName {
            file: self.file.clone(),
            name: name.to_owned(),
            span: span(key),
        })?;
        self.declare(symbol, what, Some(span(key)))?;
        Ok(symbol)
    }

    /// The expression in a string value (or a number), spans moved into the file.
    fn expr(&self, key: &str, item: &Item<'_>) -> Result<Ast, ModelError> {
        let at = span(item);
        let (text, offset) = match item.get_ref() {
            DeValue::String(s) => {
                let offset = text_offset(at.text(self.src), s).ok_or_else(|| ModelError::Escape {
                    file: self.file.clone(),
                    key: key.to_owned(),
                    span: at,
                })?;
                (s.as_ref(), at.start + offset)
            }
            DeValue::Integer(i) if i.radix() == 10 => (i.as_str(), at.start),
            DeValue::Float(f) => (f.as_str(), at.start),
            _ => return Err(self.wrong_type(key, "an expression (a string)", item)),
        };
        let mut ast = parse_ast(text)
            .and_then(|ast| check_divisors(&ast, &self.assumptions).map(|()| ast).map_err(|e| vec![e]))
            .map_err(|errors| ModelError::Parse {
                file: self.file.clone(),
                key: key.to_owned(),
                errors: errors.into_iter().map(|e| e.shifted(offset)).collect(),
            })?;
        if matches!(item.get_ref(), DeValue::String(_)) {
            ast.for_each_node_mut(&mut |n| n.span = n.span.shifted(offset));
        } else {
            // a number's text may differ from the file's (`1_000`): point at the whole number
            ast.for_each_node_mut(&mut |n| n.span = at);
        }
        Ok(ast)
    }

    fn particle(&self) -> &ParticleScope {
        &self.particles[self.current]
    }

    /// The coordinates of every particle.
    fn all_coordinates(&self) -> impl Iterator<Item = Symbol> + '_ {
        self.particles.iter().flat_map(|p| p.coordinates.iter().copied())
    }

    /// Every free coordinate, particle by particle.
    fn all_free(&self) -> Vec<Symbol> {
        self.particles.iter().flat_map(|p| p.free.iter().copied()).collect()
    }

    /// Whether `s` may be written in an expression of `scope`.
    fn allowed(&self, s: Symbol, scope: Scope) -> bool {
        let base = s.base();
        let order = s.order();
        let plain = order == 0;
        let param = plain && self.parameter_set.contains(&s);
        let time = s == Symbol::new("t");
        let own = &self.particle().coordinates;
        let arc_length = plain && own.first() == Some(&s);
        let basis = plain && ALL_BASIS_NAMES.contains(&s.name());
        match scope {
            Scope::Force => {
                param
                    || time
                    || (plain && self.unknowns.contains(&s))
                    || (order <= 2 && self.all_coordinates().any(|c| c == base))
                    || basis
                    || (plain && self.particle_names().contains(&s.name().to_owned()))
            }
            Scope::Fixed => param || time || (plain && self.particle().free.contains(&s)),
            Scope::Curvature => param || time || arc_length,
            Scope::Path => param || arc_length,
            Scope::Frame => param || time || (plain && ["i", "j", "k"].contains(&s.name())),
            Scope::Mass => {
                param || time || (order <= 1 && own.contains(&base)) || (plain && s == Symbol::new("speed"))
            }
        }
    }

    /// `pos`, `vel`, `speed` (of the particle itself) and `pos_X`, `vel_X` of every particle.
    fn particle_names(&self) -> Vec<String> {
        let mut names: Vec<String> = vec!["pos".into(), "vel".into(), "speed".into()];
        for p in &self.particles {
            names.push(format!("pos_{}", p.name));
            names.push(format!("vel_{}", p.name));
        }
        names
    }

    /// The names `scope` allows, for "did you mean".
    fn candidates(&self, scope: Scope) -> Vec<String> {
        let mut names: Vec<String> = self.parameters.iter().map(|s| s.name().to_owned()).collect();
        names.push("t".into());
        let own: Vec<String> = self.particle().coordinates.iter().map(|s| s.name().to_owned()).collect();
        match scope {
            Scope::Force => {
                names.extend(self.unknowns.iter().map(|s| s.name().to_owned()));
                names.extend(self.all_coordinates().map(|s| s.name().to_owned()));
                names.extend(ALL_BASIS_NAMES.iter().map(|s| (*s).to_owned()));
                names.extend(self.particle_names());
            }
            Scope::Fixed => names.extend(self.particle().free.iter().map(|s| s.name().to_owned())),
            Scope::Curvature | Scope::Path => names.extend(own.into_iter().take(1)),
            Scope::Frame => names.extend(["i", "j", "k"].map(String::from)),
            Scope::Mass => {
                names.extend(own);
                names.push("speed".into());
            }
        }
        names
    }

    /// The dimension of a parameter's `unit` (the string `text` of value `item`).
    fn unit(&self, parameter: &str, text: &str, item: &Item<'_>) -> Result<Dim, ModelError> {
        units::parse_unit(text).map_err(|e| {
            let at = span(item);
            let start = text_offset(at.text(self.src), text).map(|o| at.start + o);
            ModelError::BadUnit {
                file: self.file.clone(),
                parameter: parameter.to_owned(),
                message: e.message,
                span: start.map(|s| Span::new(s + e.at.0, s + e.at.1)).unwrap_or(at),
            }
        })
    }

    /// Check the dimension of every expression recorded in `dim_checks`.
    fn check_dimensions(&self, parameters: &[ParameterInfo]) -> Result<(), ModelError> {
        let velocity = Dim::LENGTH.div(Dim::TIME);
        let coordinates: Vec<(Symbol, Dim)> = self
            .particles
            .iter()
            .flat_map(|p| p.coordinates.iter().enumerate().map(|(i, c)| (*c, coordinate_dim(p.system, i))))
            .collect();
        let particle_vectors = self.particle_names();
        let parameter_dims: BTreeMap<Symbol, Option<Dim>> =
            parameters.iter().map(|p| (p.symbol, p.dimension)).collect();
        let dim_of = |kind: &AstKind| -> Option<Dim> {
            let AstKind::Sym(s) = kind else { return None };
            let base = s.base();
            if let Some((_, d)) = coordinates.iter().find(|(c, _)| *c == base) {
                return (0..s.order()).try_fold(*d, |d, _| Some(d.div(Dim::TIME)));
            }
            if s.order() > 0 {
                return None;
            }
            if let Some(d) = parameter_dims.get(s) {
                return *d;
            }
            let name = s.name();
            if name == "t" {
                Some(Dim::TIME)
            } else if ALL_BASIS_NAMES.contains(&name) {
                Some(Dim::NONE)
            } else if name == "speed"
                || name == "vel"
                || name.starts_with("vel_") && particle_vectors.iter().any(|n| n == name)
            {
                Some(velocity)
            } else if name == "pos" || name.starts_with("pos_") && particle_vectors.iter().any(|n| n == name)
            {
                Some(Dim::LENGTH)
            } else {
                None // an unknown reaction: any dimension
            }
        };
        for (ast, expected, place, what) in &self.dim_checks {
            // a plain `0` fits every place
            if ast.to_expr().is_zero() {
                continue;
            }
            if let Err(m) = units::check(ast, *expected, what, &dim_of) {
                return Err(ModelError::Dimension {
                    file: self.file.clone(),
                    place: place.clone(),
                    found: m.found,
                    expected: m.expected,
                    what: m.what,
                    span: m.span,
                });
            }
        }
        Ok(())
    }

    /// A stop condition `lhs < rhs` (or `<=`, `>`, `>=`) in a string of [simulate] `stop_when`,
    /// over `t`, the parameters, the free coordinates and their rates, and the reactions.
    fn stop_condition(&self, item: &Item<'_>) -> Result<StopCondition, ModelError> {
        let text = self.string("stop_when", item)?;
        let at = span(item);
        let offset = text_offset(at.text(self.src), text).ok_or_else(|| ModelError::Escape {
            file: self.file.clone(),
            key: "stop_when".into(),
            span: at,
        })?;
        let start = at.start + offset;
        let whole = Span::new(start, start + text.len());
        let found: Vec<(usize, &str)> = ["<=", ">=", "<", ">"]
            .iter()
            .flat_map(|op| text.match_indices(op).map(|(i, _)| (i, *op)).collect::<Vec<_>>())
            .collect();
        // one comparison: `<=` also matches `<` at the same place
        let mut places: Vec<usize> = found.iter().map(|(i, _)| *i).collect();
        places.sort_unstable();
        places.dedup();
        let bad = |message: &str| ModelError::BadCondition {
            file: self.file.clone(),
            text: text.to_owned(),
            message: message.to_owned(),
            span: whole,
        };
        let [place] = places.as_slice() else {
            return Err(bad(if places.is_empty() {
                "no comparison: write it as `lhs < rhs` or `lhs > rhs`"
            } else {
                "more than one comparison"
            }));
        };
        let op = if text[*place..].starts_with("<=") || text[*place..].starts_with(">=") {
            &text[*place..*place + 2]
        } else {
            &text[*place..*place + 1]
        };
        let part = |from: usize, to: usize| -> Result<Ast, ModelError> {
            let piece = &text[from..to];
            let mut ast = parse_ast(piece)
                .and_then(|ast| check_divisors(&ast, &self.assumptions).map(|()| ast).map_err(|e| vec![e]))
                .map_err(|errors| ModelError::Parse {
                    file: self.file.clone(),
                    key: "stop_when".into(),
                    errors: errors.into_iter().map(|e| e.shifted(start + from)).collect(),
                })?;
            ast.for_each_node_mut(&mut |n| n.span = n.span.shifted(start + from));
            for (s, span) in ast.symbols_with_spans() {
                let plain = s.order() == 0;
                let ok = (plain
                    && (self.parameter_set.contains(&s) || self.unknowns.contains(&s) || s.name() == "t"))
                    || (s.order() <= 1 && self.all_free().contains(&s.base()));
                if !ok {
                    let mut names: Vec<String> =
                        self.parameters.iter().chain(&self.unknowns).map(|s| s.to_string()).collect();
                    for q in self.all_free() {
                        names.push(q.to_string());
                        names.push(q.derivative().to_string());
                    }
                    names.push("t".into());
                    let hint = match motus_expr::suggest::nearest(&s.to_string(), names) {
                        Some(near) => format!("did you mean `{near}`?"),
                        None => "a stop condition may use `t`, the parameters, the free coordinates and their rates (`y'`), and the unknown reactions".into(),
                    };
                    return Err(ModelError::UnknownSymbol {
                        file: self.file.clone(),
                        name: s.to_string(),
                        place: "the stop condition".into(),
                        span,
                        hint,
                    });
                }
            }
            Ok(ast)
        };
        let lhs = part(0, *place)?;
        let rhs = part(*place + op.len(), text.len())?;
        Ok(StopCondition {
            text: text.to_owned(),
            value: lhs.to_expr() - rhs.to_expr(),
            below: op.starts_with('<'),
            span: whole,
        })
    }

    /// Every symbol of `ast` must be allowed in `scope`.
    fn check_symbols(&self, ast: &Ast, scope: Scope, place: &str) -> Result<(), ModelError> {
        for (s, at) in ast.symbols_with_spans() {
            if self.allowed(s, scope) {
                continue;
            }
            let base = s.base();
            let hint = if s.order() > 0
                && (self.parameter_set.contains(&base) || self.unknowns.contains(&base))
            {
                format!("`{base}` is a constant here: only coordinates have time derivatives")
            } else if s.order() > 0 && self.all_coordinates().any(|c| c == base) {
                format!("`{s}` is a higher derivative than {place} may use")
            } else if let Some(near) = motus_expr::suggest::nearest(&s.to_string(), self.candidates(scope)) {
                format!("did you mean `{near}`?")
            } else {
                match scope {
                    Scope::Force => "declare it in [parameters] (with a value), or in [unknowns] if it is a reaction to solve for".to_owned(),
                    Scope::Fixed => "a fixed coordinate is an expression of `t`, the parameters and the free coordinates".to_owned(),
                    Scope::Curvature => "the curvature is an expression of `s`, `t` and the parameters".to_owned(),
                    Scope::Path => "the path is an expression of the arc length `s` and the parameters".to_owned(),
                    Scope::Frame => "frame vectors are expressions of `t` and the parameters on `i`, `j`, `k`".to_owned(),
                    Scope::Mass => "declare it in [parameters] (with a value)".to_owned(),
                }
            };
            return Err(ModelError::UnknownSymbol {
                file: self.file.clone(),
                name: s.to_string(),
                place: place.to_owned(),
                span: at,
                hint,
            });
        }
        Ok(())
    }
}

/// The parts of one particle as written: its name, and its `coordinates`, `forces` and `mass`
/// entries (at the top level for a one-particle model, in `[particles.NAME]` otherwise).
struct RawParticle<'t, 'i> {
    name: String,
    /// Where the particle is declared (its `[particles.NAME]` key), for messages.
    at: Span,
    /// The place its keys are in, for messages (`in [particles.A]`).
    place: String,
    coordinates: Option<&'t Item<'i>>,
    forces: Option<&'t Item<'i>>,
    mass: Option<&'t Item<'i>>,
}

/// The particles of a model: `[particles.NAME]` tables, or the top-level `coordinates`,
/// `forces` and `mass` of the one particle `P`.
fn raw_particles<'t, 'i>(
    r: &Reader<'_>,
    top: &[(&str, &'t Key<'i>, &'t Item<'i>)],
) -> Result<Vec<RawParticle<'t, 'i>>, ModelError> {
    let get = |name: &str| top.iter().find(|(n, _, _)| *n == name).map(|(_, k, v)| (*k, *v));
    let Some((pk, particles)) = get("particles") else {
        return Ok(vec![RawParticle {
            name: PARTICLE.into(),
            at: Span::new(0, 0),
            place: "in the model".into(),
            coordinates: get("coordinates").map(|(_, v)| v),
            forces: get("forces").map(|(_, v)| v),
            mass: get("mass").map(|(_, v)| v),
        }]);
    };
    for single in ["coordinates", "forces", "mass"] {
        if let Some((k, _)) = get(single) {
            return Err(ModelError::Conflict {
                file: r.file.clone(),
                first: "particles",
                second: single,
                first_span: span(pk),
                span: span(k),
            });
        }
    }
    let table = r.table("particles", particles)?;
    let mut out = Vec::new();
    for (k, v) in entries(table) {
        let name = k.get_ref().to_string();
        if symbol_name(&name, 0).is_none() {
            return Err(ModelError::InvalidName { file: r.file.clone(), name, span: span(k) });
        }
        let place = format!("in [particles.{name}]");
        let mut raw = RawParticle { name, at: span(k), place, coordinates: None, forces: None, mass: None };
        for (pk, pv) in entries(r.table(&format!("particles.{}", raw.name), v)?) {
            match pk.get_ref().as_ref() {
                "coordinates" => raw.coordinates = Some(pv),
                "forces" => raw.forces = Some(pv),
                "mass" => raw.mass = Some(pv),
                _ => return Err(r.unknown_key("key", pk, &raw.place, &PARTICLE_KEYS)),
            }
        }
        out.push(raw);
    }
    if out.is_empty() {
        return Err(ModelError::MissingKey {
            file: r.file.clone(),
            key: "particles",
            place: "in [particles]".into(),
            span: span(particles),
            hint: "declare each particle as a table: `[particles.A]` with its `mass`, `coordinates` and `forces`"
                .into(),
        });
    }
    Ok(out)
}

/// A particle's coordinate system and the names of its coordinates: the system's own names
/// for a one-particle model, `x_A, y_A, z_A` for particle `A` of several, or `names`.
fn coordinate_system(
    r: &Reader<'_>,
    raw: &RawParticle<'_, '_>,
    several: bool,
) -> Result<(SystemKind, Vec<Symbol>), ModelError> {
    let file = r.file.clone();
    let Some(coords_item) = raw.coordinates else {
        let section =
            if several { format!("[particles.{}.coordinates]", raw.name) } else { "[coordinates]".into() };
        return Err(ModelError::MissingKey {
            file,
            key: "coordinates",
            place: raw.place.clone(),
            span: raw.at,
            hint: format!(
                "add a section `{section}` with `system = \"cartesian\"` (or cylindrical, spherical, intrinsic)"
            ),
        });
    };
    let coords = r.table("coordinates", coords_item)?;
    let coords_entries = entries(coords);
    let place =
        if several { format!("in [particles.{}.coordinates]", raw.name) } else { "in [coordinates]".into() };
    for (k, _) in &coords_entries {
        let key = k.get_ref().as_ref();
        if !COORDINATE_KEYS.contains(&key) || (key == "names" && !several) {
            let known: &[&'static str] = if several { &COORDINATE_KEYS } else { &COORDINATE_KEYS[..4] };
            return Err(r.unknown_key("key", k, &place, known));
        }
    }
    let coord = |name: &str| coords_entries.iter().find(|(k, _)| k.get_ref() == name).map(|(_, v)| *v);
    let Some(system_item) = coord("system") else {
        return Err(ModelError::MissingKey {
            file,
            key: "system",
            place,
            span: span(coords_item),
            hint: "say which coordinates: `system = \"cartesian\"`, `\"cylindrical\"`, `\"spherical\"` or `\"intrinsic\"`"
                .into(),
        });
    };
    let system_name = r.string("system", system_item)?;
    let system = SystemKind::from_name(system_name).ok_or_else(|| ModelError::UnknownSystem {
        file: file.clone(),
        name: system_name.to_owned(),
        span: span(system_item),
    })?;
    let defaults = system.coordinate_names();
    let names = match coord("names") {
        None if several => defaults.iter().map(|c| Symbol::new(&format!("{c}_{}", raw.name))).collect(),
        None => defaults.iter().map(|c| Symbol::new(c)).collect(),
        Some(item) => {
            let expected = match defaults.len() {
                1 => "an array of one name",
                _ => "an array of three names",
            };
            let list = match item.get_ref() {
                DeValue::Array(a) if a.len() == defaults.len() => a,
                _ => return Err(r.wrong_type("names", expected, item)),
            };
            let mut names = Vec::with_capacity(list.len());
            for n in list.iter() {
                let text = r.string("names", n)?;
                let symbol = symbol_name(text, 0).ok_or_else(|| ModelError::InvalidName {
                    file: file.clone(),
                    name: text.to_owned(),
                    span: span(n),
                })?;
                names.push((symbol, span(n)));
            }
            return Ok((system, names.into_iter().map(|(s, _)| s).collect()));
        }
    };
    Ok((system, names))
}

/// The dimension of coordinate `index` of `system`: a length, or an angle (dimensionless).
fn coordinate_dim(system: SystemKind, index: usize) -> Dim {
    match (system, index) {
        (SystemKind::Cylindrical, 1) | (SystemKind::Spherical, 1 | 2) => Dim::NONE,
        _ => Dim::LENGTH,
    }
}

/// The spans of a `names` array's entries, to locate a clash with another name.
fn name_spans(raw: &RawParticle<'_, '_>) -> Vec<Span> {
    let Some(table) = raw.coordinates.and_then(|c| c.get_ref().as_table()) else { return Vec::new() };
    match table.get("names").map(|v| v.get_ref()) {
        Some(DeValue::Array(a)) => a.iter().map(span).collect(),
        _ => Vec::new(),
    }
}

/// Read the model in `src` (the text of file `file_name`).
pub(crate) fn read(file_name: &str, src: &str) -> Result<Model, ModelError> {
    let file = SourceFile::new(file_name, src);
    let root = DeTable::parse(src).map_err(|e| ModelError::Toml {
        file: file.clone(),
        message: e.message().trim_end_matches('.').to_owned(),
        span: e.span().map(Span::from).unwrap_or_default(),
    })?;
    let root = root.get_ref();
    let start = Span::new(0, 0);
    let mut r = Reader {
        file: file.clone(),
        src,
        particles: Vec::new(),
        current: 0,
        parameters: Vec::new(),
        parameter_set: BTreeSet::new(),
        unknowns: Vec::new(),
        declared: BTreeMap::new(),
        assumptions: Assumptions::real(),
        dim_checks: Vec::new(),
    };

    // top level
    let mut top: Vec<(&str, &Key<'_>, &Item<'_>)> = Vec::new();
    for (k, v) in entries(root) {
        if !TOP_KEYS.contains(&k.get_ref().as_ref()) {
            let what = if v.get_ref().is_table() { "section" } else { "key" };
            return Err(r.unknown_key(what, k, "at the top level", &TOP_KEYS));
        }
        top.push((k.get_ref().as_ref(), k, v));
    }
    let get = |name: &str| top.iter().find(|(n, _, _)| *n == name).map(|(_, k, v)| (*k, *v));
    let name = match get("name") {
        Some((_, v)) => r.string("name", v)?.to_owned(),
        None => file_name.to_owned(),
    };
    let source = match get("source") {
        Some((_, v)) => r.string("source", v)?.to_owned(),
        None => String::new(),
    };

    // the particles and their coordinate systems first: their names are names a parameter
    // cannot take
    let raw = raw_particles(&r, &top)?;
    let several = get("particles").is_some();
    for p in &raw {
        let (system, coordinates) = coordinate_system(&r, p, several)?;
        r.particles.push(ParticleScope {
            name: p.name.clone(),
            system,
            free: coordinates.clone(),
            coordinates,
        });
    }
    let system = r.particles[0].system;

    // built-in names
    r.declare(Symbol::new("t"), "the time", None)?;
    for (n, what) in [("pos", "the position vector"), ("vel", "the velocity"), ("speed", "the speed")] {
        r.declare(Symbol::new(n), what, None)?;
    }
    for i in 0..r.particles.len() {
        let pname = r.particles[i].name.clone();
        r.declare(Symbol::new(&format!("pos_{pname}")), "a particle's position vector", None)?;
        r.declare(Symbol::new(&format!("vel_{pname}")), "a particle's velocity", None)?;
    }
    for b in ALL_BASIS_NAMES {
        r.declare(Symbol::new(b), "a basis vector", None)?;
    }
    for (i, p) in raw.iter().enumerate() {
        let spans = name_spans(p);
        let (system, coordinates) = (r.particles[i].system, r.particles[i].coordinates.clone());
        for (j, c) in coordinates.into_iter().enumerate() {
            let what = match (several, system) {
                (true, _) => "a coordinate",
                (false, SystemKind::Cartesian) => "a cartesian coordinate",
                (false, SystemKind::Cylindrical) => "a cylindrical coordinate",
                (false, SystemKind::Spherical) => "a spherical coordinate",
                (false, SystemKind::Intrinsic) => "an intrinsic coordinate",
            };
            r.declare(c, what, spans.get(j).copied())?;
        }
    }

    // parameters
    let mut parameters = Vec::new();
    let mut parameter_info = Vec::new();
    let mut positive = Vec::new();
    let mut spans = ModelSpans::default();
    if let Some((_, item)) = get("parameters") {
        spans.parameters = Some(span(item));
        for (k, v) in entries(r.table("parameters", item)?) {
            let symbol = r.name(k, "a parameter")?;
            let key = k.get_ref().to_string();
            let mut info = ParameterInfo {
                symbol,
                value: 0.0,
                unit: None,
                dimension: None,
                about: None,
                positive: true,
            };
            match v.get_ref() {
                DeValue::Table(t) => {
                    let mut value = None;
                    for (pk, pv) in entries(t) {
                        let field = format!("{key}.{}", pk.get_ref());
                        match pk.get_ref().as_ref() {
                            "value" => value = Some(r.number(&field, pv)?),
                            "unit" => {
                                let text = r.string(&field, pv)?;
                                info.dimension = Some(r.unit(&key, text, pv)?);
                                info.unit = Some(text.to_owned());
                            }
                            "about" => info.about = Some(r.string(&field, pv)?.to_owned()),
                            "positive" => {
                                info.positive = pv
                                    .get_ref()
                                    .as_bool()
                                    .ok_or_else(|| r.wrong_type(&field, "a boolean", pv))?;
                            }
                            _ => {
                                return Err(r.unknown_key(
                                    "key",
                                    pk,
                                    &format!("in parameter `{key}`"),
                                    &PARAMETER_KEYS,
                                ));
                            }
                        }
                    }
                    info.value = value.ok_or_else(|| ModelError::MissingKey {
                        file: file.clone(),
                        key: "value",
                        place: format!("in parameter `{key}`"),
                        span: span(v),
                        hint: format!("give the parameter's value: `{key} = {{ value = 1.0 }}`"),
                    })?;
                }
                _ => info.value = r.number(&key, v)?,
            }
            if info.positive {
                positive.push(symbol);
            }
            parameters.push((symbol, info.value));
            r.parameters.push(symbol);
            r.parameter_set.insert(symbol);
            parameter_info.push(info);
        }
    }

    r.assumptions = Assumptions::positive(positive.iter().copied());

    // unknowns
    let mut unknowns = Vec::new();
    if let Some((_, item)) = get("unknowns") {
        for (k, v) in entries(r.table("unknowns", item)?) {
            let symbol = r.name(k, "an unknown")?;
            let about = r.string(k.get_ref().as_ref(), v)?.to_owned();
            unknowns.push((symbol, about));
            spans.unknown_entries.push((symbol, span(k)));
            r.unknowns.push(symbol);
        }
    }

    // each particle's placement: which coordinates are fixed, the path or curvature; all
    // before any force, which may name another particle's coordinates
    let mut placements = Vec::with_capacity(raw.len());
    for (i, p) in raw.iter().enumerate() {
        r.current = i;
        let (placement, particle_spans) = read_placement(&mut r, p, several)?;
        placements.push(placement);
        spans.particles.push(particle_spans);
    }

    // the frame
    let mut frame = Frame::default();
    if let Some((_, item)) = get("frame") {
        spans.frame = Some(span(item));
        frame = read_frame(&mut r, item)?;
    }

    // each particle's forces and mass
    let mut particles = Vec::with_capacity(raw.len());
    for (i, (p, placement)) in raw.iter().zip(placements).enumerate() {
        r.current = i;
        let ps = &mut spans.particles[i];
        let mut forces = Vec::new();
        ps.forces = p.at;
        if let Some(item) = p.forces {
            ps.forces = span(item);
            for (k, v) in entries(r.table("forces", item)?) {
                let name = k.get_ref().to_string();
                let ast = r.expr(&name, v)?;
                r.check_symbols(&ast, Scope::Force, &format!("force `{name}`"))?;
                ps.force_symbols.push(ast.symbols_with_spans());
                r.dim_checks.push((ast.clone(), Dim::force(), format!("force `{name}`"), "a force"));
                forces.push(Force { name, expr: ast });
            }
        }
        let mass_ast = match p.mass {
            Some(v) => {
                let ast = r.expr("mass", v)?;
                r.check_symbols(&ast, Scope::Mass, "the mass")?;
                // each divisor tested with the fixed coordinates in: `(r - l)/(r - l)` with
                // `r = l` is undefined, not the 1 that `to_expr` would cancel it to
                let fixed = fixed_substitution(&placement, &r.all_free());
                check_divisors_where(&ast, &r.assumptions, &fixed).map_err(|e| ModelError::Parse {
                    file: file.clone(),
                    key: "mass".into(),
                    errors: vec![e],
                })?;
                ps.mass_symbols = ast.symbols_with_spans();
                r.dim_checks.push((ast.clone(), Dim::MASS, "the mass".into(), "a mass"));
                ast
            }
            None => {
                let m = Symbol::new("m");
                if !r.parameter_set.contains(&m) {
                    return Err(ModelError::NoMass {
                        file,
                        span: if several { p.at } else { spans.parameters.unwrap_or(start) },
                    });
                }
                Ast { kind: AstKind::Sym(m), span: start }
            }
        };
        // fixed coordinates and `speed` in the mass are resolved by the derivation
        particles.push(Particle { name: p.name.clone(), placement, mass: mass_ast.to_expr(), forces });
    }
    let assumptions = Assumptions::positive(positive);

    // initial values
    let mut initial = Vec::new();
    let free = r.all_free();
    if let Some((_, item)) = get("initial") {
        for (k, v) in entries(r.table("initial", item)?) {
            let name = k.get_ref().as_ref();
            let symbol = symbol_name(name, 1).filter(|s| free.contains(&s.base()));
            let Some(symbol) = symbol else {
                return Err(ModelError::BadInitial {
                    file,
                    name: name.to_owned(),
                    span: span(k),
                    free: free.iter().map(|s| s.name().to_owned()).collect(),
                });
            };
            initial.push((symbol, r.number(name, v)?));
        }
    }

    // simulation settings: checked here (keys, types, stop conditions), kept as written
    let mut stop_when = Vec::new();
    let simulate = match get("simulate") {
        Some((_, item)) => {
            for (k, v) in entries(r.table("simulate", item)?) {
                let key = k.get_ref().as_ref();
                match key {
                    "t0" | "t_end" | "dt" | "rtol" | "atol" | "max_step" => {
                        r.number(key, v)?;
                    }
                    "max_steps" => {
                        if !matches!(v.get_ref(), DeValue::Integer(_)) {
                            return Err(r.wrong_type(key, "an integer", v));
                        }
                    }
                    "method" => {
                        r.string(key, v)?;
                    }
                    "stop_when" => {
                        let items: Vec<&Item<'_>> = match v.get_ref() {
                            DeValue::String(_) => vec![v],
                            DeValue::Array(a) => a.iter().collect(),
                            _ => {
                                return Err(r.wrong_type(
                                    key,
                                    "a condition such as \"y < 0\", or an array of them",
                                    v,
                                ));
                            }
                        };
                        for c in items {
                            stop_when.push(r.stop_condition(c)?);
                        }
                    }
                    _ => return Err(r.unknown_key("key", k, "in [simulate]", &SIMULATE_KEYS)),
                }
            }
            let whole: toml::Table = src.parse().map_err(|e: toml::de::Error| ModelError::Toml {
                file: file.clone(),
                message: e.message().to_owned(),
                span: e.span().map(Span::from).unwrap_or_default(),
            })?;
            match whole.get("simulate") {
                Some(toml::Value::Table(t)) => t.clone(),
                _ => toml::Table::new(),
            }
        }
        None => toml::Table::new(),
    };

    // dimensions, where the parameters' units decide them
    if parameter_info.iter().any(|p| p.dimension.is_some()) {
        r.check_dimensions(&parameter_info)?;
    }

    let problem = Problem {
        particles,
        frame,
        unknowns: unknowns.iter().map(|(s, _)| *s).collect(),
        time: Symbol::new("t"),
        assumptions,
    };
    Ok(Model {
        name,
        source,
        system,
        problem,
        parameters,
        parameter_info,
        unknowns,
        initial,
        simulate,
        stop_when,
        file,
        spans,
    })
}

/// Each fixed coordinate of `placement` and its rate, as values to put in: `r -> l`,
/// `r' -> l'` (a rate that cannot be differentiated is left out).
fn fixed_substitution(placement: &Placement, free: &[Symbol]) -> Substitution {
    let td = TimeDerivative { time: Symbol::new("t"), coordinates: free };
    let mut values = Vec::new();
    for (q, c) in &placement.coordinates {
        if let Coordinate::Fixed(v) = c {
            values.push((*q, v.clone()));
            if let Ok(rate) = v.time_derivative(&td) {
                values.push((q.derivative(), rate));
            }
        }
    }
    Substitution::new(values)
}

/// A particle's placement: its fixed coordinates and, for intrinsic ones, the path or the
/// curvature. Sets the particle's free coordinates in the reader.
fn read_placement(
    r: &mut Reader<'_>,
    p: &RawParticle<'_, '_>,
    several: bool,
) -> Result<(Placement, ParticleSpans), ModelError> {
    let file = r.file.clone();
    let coords_item = p.coordinates.expect("checked by coordinate_system");
    let coords = r.table("coordinates", coords_item)?;
    let coords_entries = entries(coords);
    let coord = |name: &str| coords_entries.iter().find(|(k, _)| k.get_ref() == name).map(|(k, v)| (*k, *v));
    let section =
        if several { format!("[particles.{}.coordinates]", p.name) } else { "[coordinates]".into() };
    let (system, names) = (r.particle().system, r.particle().coordinates.clone());
    let mut spans = ParticleSpans { coordinates: span(coords_item), ..ParticleSpans::default() };
    let mut placement = Placement::free(system);
    for ((s, _), name) in placement.coordinates.iter_mut().zip(&names) {
        *s = *name;
    }
    if let Some((_, item)) = coord("fixed") {
        let table = r.table("fixed", item)?;
        for (k, _) in entries(table) {
            if !names.iter().any(|n| n.name() == k.get_ref().as_ref() as &str) {
                return Err(ModelError::NoSuchCoordinate {
                    file,
                    name: k.get_ref().to_string(),
                    system: system.name(),
                    known: names.iter().map(|n| n.name().to_owned()).collect(),
                    span: span(k),
                });
            }
        }
        r.particles[r.current].free = names
            .iter()
            .filter(|n| !table.iter().any(|(k, _)| k.get_ref().as_ref() as &str == n.name()))
            .copied()
            .collect();
        for (k, v) in entries(table) {
            let key = format!("fixed.{}", k.get_ref());
            let ast = r.expr(&key, v)?;
            r.check_symbols(&ast, Scope::Fixed, &format!("{section} fixed `{}`", k.get_ref()))?;
            let symbol = Symbol::new(k.get_ref());
            spans.fixed.push((symbol, span(k)));
            let index = names.iter().position(|n| *n == symbol).unwrap_or(0);
            let what = if coordinate_dim(system, index) == Dim::LENGTH { "a length" } else { "an angle" };
            r.dim_checks.push((
                ast.clone(),
                coordinate_dim(system, index),
                format!("fixed `{symbol}`"),
                what,
            ));
            placement = placement.fix(k.get_ref(), ast.to_expr());
        }
    }
    let curvature = coord("curvature");
    let path = coord("path");
    if system != SystemKind::Intrinsic {
        if let Some((k, _)) = curvature.or(path) {
            let key = if curvature.is_some() { "curvature" } else { "path" };
            return Err(ModelError::NotForSystem { file, key, system: system.name(), span: span(k) });
        }
    } else {
        let system_item = coord("system").map(|(_, v)| v).unwrap_or(coords_item);
        match (curvature, path) {
            (Some((ck, _)), Some((pk, _))) => {
                return Err(ModelError::Conflict {
                    file,
                    first: "curvature",
                    second: "path",
                    first_span: span(ck),
                    span: span(pk),
                });
            }
            (None, None) => {
                return Err(ModelError::MissingKey {
                    file,
                    key: "curvature",
                    place: "for intrinsic coordinates".into(),
                    span: span(system_item),
                    hint: "give the path's `curvature = \"1/l\"`, or the path itself: `path = [\"x(s)\", \"y(s)\", \"z(s)\"]` on i, j, k".into(),
                });
            }
            (Some((_, v)), None) => {
                let ast = r.expr("curvature", v)?;
                r.check_symbols(&ast, Scope::Curvature, &format!("{section} curvature"))?;
                let per_length = Dim::NONE.div(Dim::LENGTH);
                r.dim_checks.push((ast.clone(), per_length, "the curvature".into(), "a curvature"));
                placement.curvature = Some(ast.to_expr());
            }
            (None, Some((_, v))) => {
                let items = match v.get_ref() {
                    DeValue::Array(a) if a.len() == 3 => a,
                    _ => return Err(r.wrong_type("path", "an array of three expressions (on i, j, k)", v)),
                };
                let mut components = Vec::with_capacity(3);
                for (i, item) in items.iter().enumerate() {
                    let ast = r.expr(&format!("path[{i}]"), item)?;
                    r.check_symbols(&ast, Scope::Path, &format!("{section} path"))?;
                    r.dim_checks.push((ast.clone(), Dim::LENGTH, "the path".into(), "a position"));
                    components.push(ast.to_expr());
                }
                let [x, y, z]: [Expr; 3] = components.try_into().expect("three components");
                placement.path = Some(Vector::new(x, y, z));
            }
        }
    }
    Ok((placement, spans))
}

/// The `[frame]` table.
fn read_frame(r: &mut Reader<'_>, item: &Item<'_>) -> Result<Frame, ModelError> {
    let file = r.file.clone();
    let mut frame = Frame::default();
    let ijk: Vec<(Symbol, Vector)> =
        ["i", "j", "k"].iter().zip(0..).map(|(n, a)| (Symbol::new(n), Vector::unit(a))).collect();
    let no_values = Substitution::default();
    let cx = Context {
        system: "cartesian",
        vectors: &ijk,
        foreign_vectors: &[],
        scalars: &[],
        fixed: &no_values,
        assumptions: &r.assumptions,
    };
    for (k, v) in entries(r.table("frame", item)?) {
        let key = k.get_ref().as_ref();
        match key {
            "angular_velocity" | "origin_acceleration" => {
                let ast = r.expr(key, v)?;
                r.check_symbols(&ast, Scope::Frame, &format!("[frame] {key}"))?;
                let (dim, what) = if key == "angular_velocity" {
                    (Dim::NONE.div(Dim::TIME), "an angular velocity")
                } else {
                    (Dim::LENGTH.div(Dim::TIME).div(Dim::TIME), "an acceleration")
                };
                r.dim_checks.push((ast.clone(), dim, format!("[frame] {key}"), what));
                let frame_error =
                    |error| ModelError::Frame { file: file.clone(), key: key.to_owned(), error };
                let vector = match eval(&ast, &cx).map_err(frame_error)? {
                    Value::Vector(v) => v,
                    Value::Scalar(e) if e.is_zero() => Vector::zero(),
                    Value::Scalar(_) => {
                        return Err(frame_error(ForceError {
                            kind: ForceErrorKind::NotAVector,
                            span: ast.span,
                        }));
                    }
                };
                if key == "angular_velocity" {
                    frame.angular_velocity = vector;
                } else {
                    frame.origin_acceleration = vector;
                }
            }
            "fictitious" => {
                let DeValue::Array(list) = v.get_ref() else {
                    return Err(r.wrong_type("fictitious", "an array of names", v));
                };
                let mut keep =
                    Fictitious { coriolis: false, centripetal: false, euler: false, translation: false };
                for name in list.iter() {
                    let Some(n) = name.get_ref().as_str() else {
                        return Err(r.wrong_type("fictitious", "an array of names (strings)", name));
                    };
                    match n {
                        "coriolis" => keep.coriolis = true,
                        "centripetal" => keep.centripetal = true,
                        "euler" => keep.euler = true,
                        "translation" => keep.translation = true,
                        _ => {
                            return Err(ModelError::UnknownKey {
                                file,
                                what: "fictitious term",
                                name: n.to_owned(),
                                place: "in [frame]".into(),
                                span: span(name),
                                known: FICTITIOUS.to_vec(),
                            });
                        }
                    }
                }
                frame.keep = keep;
            }
            _ => return Err(r.unknown_key("key", k, "in [frame]", &FRAME_KEYS)),
        }
    }
    Ok(frame)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn offsets_of_string_text() {
        assert_eq!(text_offset("\"m*g*i\"", "m*g*i"), Some(1));
        assert_eq!(text_offset("'m*g*i'", "m*g*i"), Some(1));
        assert_eq!(text_offset("\"\"\"m*g\"\"\"", "m*g"), Some(3));
        assert_eq!(text_offset("\"\"\"\nm*g\"\"\"", "m*g"), Some(4));
        assert_eq!(text_offset("'''\r\nm*g'''", "m*g"), Some(5));
        // an escape: the text is not where the decoded value would be
        assert_eq!(text_offset("\"m*\\u0067\"", "m*g"), None);
        assert_eq!(text_offset("\"a\\tb\"", "a\tb"), None);
        assert_eq!(text_offset("\"\"", ""), Some(1));
    }

    #[test]
    fn symbol_names() {
        assert_eq!(symbol_name("phi", 0), Some(Symbol::new("phi")));
        assert_eq!(symbol_name("phi'", 0), None);
        assert_eq!(symbol_name("phi'", 1), Some(Symbol::with_order("phi", 1)));
        assert_eq!(symbol_name(" phi", 0), None);
        assert_eq!(symbol_name("2x", 0), None);
        assert_eq!(symbol_name("sin", 0), None);
    }
}
