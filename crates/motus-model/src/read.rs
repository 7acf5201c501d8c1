//! Reading a model file: TOML with spans to a [`Model`], checking every name and expression
//! and reporting mistakes at their bytes in the file.
//!
//! Every [`Ast`] read from the file has its spans moved into the file (the string's start,
//! plus its opening quote), so that later errors about a part of an expression — those of
//! [`motus_mechanics::derive`] included — point into the file directly.

mod constraints;
mod dimensions;
mod frame;
mod frames;
mod initial;
mod outputs;
mod particles;
mod settings;
mod simulate;

pub(crate) use constraints::check_at_start;
pub use settings::{Setting, SimulateSettings};

use motus_expr::{Assumptions, Ast, AstKind, Span, Symbol, check_divisors, check_divisors_where, parse_ast};
use motus_mechanics::forces::ALL_BASIS_NAMES;
use motus_mechanics::{Force, Frame, Particle, Problem, SystemKind};
use toml::Spanned;
use toml::de::{DeString, DeTable, DeValue};

use crate::error::{ModelError, SourceFile};
use crate::units::{self, Dim};
use crate::{Model, ModelSpans, Parameter};
use frame::read_frame;
use particles::{
    check_origins, coordinate_dim, coordinate_system, fixed_substitution, name_spans, raw_particles,
    read_placement,
};
use std::collections::{BTreeMap, BTreeSet};

/// The name of the particle of a one-particle model: `pos_P` and `vel_P` name its position
/// and velocity.
pub(crate) const PARTICLE: &str = "P";

const TOP_KEYS: [&str; 14] = [
    "name",
    "source",
    "mass",
    "parameters",
    "coordinates",
    "unknowns",
    "forces",
    "frame",
    "frames",
    "initial",
    "simulate",
    "particles",
    "constraints",
    "outputs",
];
/// The keys of a particle's coordinates (`frame`: the frame they are measured in,
/// read/frames.rs); the last two, `names` and `origin`, only for a particle of several.
const COORDINATE_KEYS: [&str; 7] = ["system", "fixed", "curvature", "path", "frame", "names", "origin"];
const PARTICLE_KEYS: [&str; 3] = ["mass", "coordinates", "forces"];
const SIMULATE_KEYS: [&str; 10] =
    ["t0", "t_end", "dt", "method", "rtol", "atol", "max_steps", "max_step", "stop_when", "record_when"];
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
    Initial,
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
    /// The frames whose axes a force may name (`i_earth`): the particles' frame and those it
    /// moves in (read/frames.rs).
    frame_names: Vec<String>,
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
                    || (plain && self.is_frame_axis(s))
            }
            Scope::Fixed => param || time || (plain && self.particle().free.contains(&s)),
            Scope::Curvature => param || time || arc_length,
            Scope::Path => param || arc_length,
            Scope::Frame => param || time || (plain && ["i", "j", "k"].contains(&s.name())),
            Scope::Mass => {
                param || time || (order <= 1 && own.contains(&base)) || (plain && s == Symbol::new("speed"))
            }
            Scope::Initial => param,
        }
    }

    /// Whether `s` is `i_F`, `j_F` or `k_F` of a frame `F` of the particles' chain.
    fn is_frame_axis(&self, s: Symbol) -> bool {
        let name = s.name();
        ["i_", "j_", "k_"]
            .iter()
            .filter_map(|p| name.strip_prefix(p))
            .any(|rest| self.frame_names.iter().any(|f| f == rest))
    }

    /// `pos`, `vel`, `speed` (of the particle itself) and `pos_X`, `vel_X` and the basis
    /// vectors `e_r_X`, … of every particle.
    fn particle_names(&self) -> Vec<String> {
        let mut names: Vec<String> = vec!["pos".into(), "vel".into(), "speed".into()];
        for p in &self.particles {
            names.push(format!("pos_{}", p.name));
            names.push(format!("vel_{}", p.name));
            names.extend(p.system.basis_names().map(|b| format!("{b}_{}", p.name)));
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
                for f in &self.frame_names {
                    names.extend(["i", "j", "k"].map(|a| format!("{a}_{f}")));
                }
            }
            Scope::Fixed => names.extend(self.particle().free.iter().map(|s| s.name().to_owned())),
            Scope::Curvature | Scope::Path => names.extend(own.into_iter().take(1)),
            Scope::Frame => names.extend(["i", "j", "k"].map(String::from)),
            Scope::Mass => {
                names.extend(own);
                names.push("speed".into());
            }
            Scope::Initial => names.retain(|n| n != "t"),
        }
        names
    }

    /// The dimension of the `unit` of `what` `name` (a parameter, an output): the string
    /// `text` of value `item`.
    fn unit(&self, what: &'static str, name: &str, text: &str, item: &Item<'_>) -> Result<Dim, ModelError> {
        units::parse_unit(text).map_err(|e| {
            let at = span(item);
            let start = text_offset(at.text(self.src), text).map(|o| at.start + o);
            ModelError::BadUnit {
                file: self.file.clone(),
                what,
                name: name.to_owned(),
                message: e.message,
                span: start.map(|s| Span::new(s + e.at.0, s + e.at.1)).unwrap_or(at),
            }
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
            } else if scope == Scope::Initial
                && (s == Symbol::new("t") || self.all_coordinates().any(|c| c == base))
            {
                format!(
                    "an initial value is a number or an expression of the parameters only; `{s}` is not a parameter"
                )
            } else if s.order() > 0 && self.all_coordinates().any(|c| c == base) {
                format!("`{s}` is a higher derivative than {place} may use")
            } else if let Some(hint) = (scope == Scope::Force).then(|| self.frame_axis_hint(s)).flatten() {
                hint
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
                    Scope::Initial => "an initial value is a number or an expression of the parameters: declare it in [parameters] (with a value)".to_owned(),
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
        frame_names: Vec::new(),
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
        for b in r.particles[i].system.basis_names() {
            r.declare(Symbol::new(&format!("{b}_{pname}")), "a particle's basis vector", None)?;
        }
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
    let mut parameters: Vec<Parameter> = Vec::new();
    let mut positive = Vec::new();
    let mut spans = ModelSpans::default();
    if let Some((_, item)) = get("parameters") {
        spans.parameters = Some(span(item));
        for (k, v) in entries(r.table("parameters", item)?) {
            let symbol = r.name(k, "a parameter")?;
            let key = k.get_ref().to_string();
            let mut info = Parameter {
                symbol,
                value: 0.0,
                unit: None,
                dimension: None,
                about: None,
                positive: true,
                span: span(k),
            };
            match v.get_ref() {
                DeValue::Table(t) => {
                    let mut given = None;
                    for (pk, pv) in entries(t) {
                        let field = format!("{key}.{}", pk.get_ref());
                        match pk.get_ref().as_ref() {
                            "value" => given = Some(r.number(&field, pv)?),
                            "unit" => {
                                let text = r.string(&field, pv)?;
                                info.dimension = Some(r.unit("parameter", &key, text, pv)?);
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
                    info.value = given.ok_or_else(|| ModelError::MissingKey {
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
            r.parameters.push(symbol);
            r.parameter_set.insert(symbol);
            parameters.push(info);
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
    check_origins(&r, &raw, &placements)?;

    // implicit constraints: their multipliers join the unknowns (read/constraints.rs)
    let constraints = match get("constraints") {
        Some((_, item)) => r.read_constraints(item, &placements, &mut unknowns, &mut spans)?,
        None => Vec::new(),
    };

    // derived quantities the user names (read/outputs.rs)
    let outputs = match get("outputs") {
        Some((_, item)) => r.read_outputs(item, &placements)?,
        None => Vec::new(),
    };

    // the frame
    let mut frame = Frame::default();
    if let Some((_, item)) = get("frame") {
        spans.frame = Some(span(item));
        frame = read_frame(&mut r, item)?;
    }
    // frames within frames (read/frames.rs)
    let frames_item = get("frames").map(|(_, v)| v);
    if let Some(chain) = r.read_frames(frames_item, get("frame").map(|(_, v)| v), &raw)? {
        spans.frame = frames_item.map(span);
        frame = chain;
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
    let initial = match get("initial") {
        Some((_, item)) => r.read_initial(item, &parameters)?,
        None => Vec::new(),
    };

    // simulation settings: typed, with their spans (ranges are the simulator's to check)
    let (simulate, stop_when, record_when) = match get("simulate") {
        Some((_, item)) => r.simulate_settings(r.table("simulate", item)?)?,
        None => Default::default(),
    };

    // dimensions, where the parameters' units decide them
    if parameters.iter().any(|p| p.dimension.is_some()) {
        r.check_dimensions(&parameters)?;
    }

    let problem = Problem {
        particles,
        frame,
        unknowns: unknowns.iter().map(|(s, _)| *s).collect(),
        time: Symbol::new("t"),
        assumptions,
        constraints,
    };
    let mut outputs = outputs;
    r.put_in_builtin_quantities(&mut outputs, &problem)?;
    Ok(Model {
        name,
        source,
        system,
        problem,
        parameters,
        unknowns,
        initial,
        simulate,
        stop_when,
        record_when,
        outputs,
        file,
        spans,
    })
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
