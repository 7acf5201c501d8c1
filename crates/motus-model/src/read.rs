//! Reading a model file: TOML with spans to a [`Model`], checking every name and expression
//! and reporting mistakes at their bytes in the file.
//!
//! Every [`Ast`] read from the file has its spans moved into the file (the string's start,
//! plus its opening quote), so that later errors about a part of an expression — those of
//! [`motus_mechanics::derive`] included — point into the file directly.

use motus_expr::{Assumptions, Ast, AstKind, Expr, Span, Symbol, parse_ast};
use motus_mechanics::forces::{ALL_BASIS_NAMES, Context, ForceErrorKind, Value, eval};
use motus_mechanics::{
    Fictitious, Force, ForceError, Frame, Particle, Placement, Problem, SystemKind, Vector,
};
use toml::Spanned;
use toml::de::{DeString, DeTable, DeValue};

use crate::error::{ModelError, SourceFile};
use crate::{Model, ModelSpans, ParameterInfo};

/// The particle's name (models have one particle): `pos_P` and `vel_P` name its position and
/// velocity.
pub(crate) const PARTICLE: &str = "P";

const TOP_KEYS: [&str; 10] = [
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
];
const COORDINATE_KEYS: [&str; 4] = ["system", "fixed", "curvature", "path"];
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
    symbol: Symbol,
    what: &'static str,
    span: Option<Span>,
}

struct Reader<'s> {
    file: SourceFile,
    src: &'s str,
    system: SystemKind,
    parameters: Vec<Symbol>,
    unknowns: Vec<Symbol>,
    free: Vec<Symbol>,
    declared: Vec<Declared>,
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

/// Call `f` on every node of `ast`.
fn walk_mut(ast: &mut Ast, f: &mut dyn FnMut(&mut Ast)) {
    f(ast);
    match &mut ast.kind {
        AstKind::Num(_) | AstKind::Pi | AstKind::Sym(_) => {}
        AstKind::Neg(a) => walk_mut(a, f),
        AstKind::Binary(_, l, r) => {
            walk_mut(l, f);
            walk_mut(r, f);
        }
        AstKind::Call { args, .. } => {
            for a in args {
                walk_mut(a, f);
            }
        }
    }
}

/// The symbol a name is, if it is one (`phi`, or with `primes` allowed `phi'`).
fn symbol_name(name: &str, max_order: u8) -> Option<Symbol> {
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
        if let Some(first) = self.declared.iter().find(|d| d.symbol == symbol) {
            return Err(ModelError::DuplicateName {
                file: self.file.clone(),
                name: symbol.name().to_owned(),
                first: first.what,
                first_span: first.span,
                second: what,
                span: at.unwrap_or_default(),
            });
        }
        self.declared.push(Declared { symbol, what, span: at });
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
        let mut ast = parse_ast(text).map_err(|errors| ModelError::Parse {
            file: self.file.clone(),
            key: key.to_owned(),
            errors: errors.into_iter().map(|e| e.shifted(offset)).collect(),
        })?;
        if matches!(item.get_ref(), DeValue::String(_)) {
            walk_mut(&mut ast, &mut |n| n.span = n.span.shifted(offset));
        } else {
            // a number's text may differ from the file's (`1_000`): point at the whole number
            walk_mut(&mut ast, &mut |n| n.span = at);
        }
        Ok(ast)
    }

    fn coordinate_names(&self) -> Vec<Symbol> {
        self.system.coordinate_names().iter().map(|n| Symbol::new(n)).collect()
    }

    /// Whether `s` may be written in an expression of `scope`.
    fn allowed(&self, s: Symbol, scope: Scope) -> bool {
        let base = s.base();
        let order = s.order();
        let plain = order == 0;
        let param = plain && self.parameters.contains(&s);
        let time = s == Symbol::new("t");
        let coordinate = |max: u8| order <= max && self.coordinate_names().contains(&base);
        let basis = plain && ALL_BASIS_NAMES.contains(&s.name());
        match scope {
            Scope::Force => {
                param
                    || time
                    || (plain && self.unknowns.contains(&s))
                    || coordinate(2)
                    || basis
                    || (plain && self.particle_names().contains(&s.name().to_owned()))
            }
            Scope::Fixed => param || time || (plain && self.free.contains(&s)),
            Scope::Curvature => param || time || (plain && s == Symbol::new("s")),
            Scope::Path => param || (plain && s == Symbol::new("s")),
            Scope::Frame => param || time || (plain && ["i", "j", "k"].contains(&s.name())),
            Scope::Mass => param || time || coordinate(1) || (plain && s == Symbol::new("speed")),
        }
    }

    fn particle_names(&self) -> Vec<String> {
        vec!["pos".into(), "vel".into(), "speed".into(), format!("pos_{PARTICLE}"), format!("vel_{PARTICLE}")]
    }

    /// The names `scope` allows, for "did you mean".
    fn candidates(&self, scope: Scope) -> Vec<String> {
        let mut names: Vec<String> = self.parameters.iter().map(|s| s.name().to_owned()).collect();
        names.push("t".into());
        match scope {
            Scope::Force => {
                names.extend(self.unknowns.iter().map(|s| s.name().to_owned()));
                names.extend(self.system.coordinate_names().iter().map(|s| (*s).to_owned()));
                names.extend(ALL_BASIS_NAMES.iter().map(|s| (*s).to_owned()));
                names.extend(self.particle_names());
            }
            Scope::Fixed => names.extend(self.free.iter().map(|s| s.name().to_owned())),
            Scope::Curvature | Scope::Path => names.push("s".into()),
            Scope::Frame => names.extend(["i", "j", "k"].map(String::from)),
            Scope::Mass => {
                names.extend(self.system.coordinate_names().iter().map(|s| (*s).to_owned()));
                names.push("speed".into());
            }
        }
        names
    }

    /// Every symbol of `ast` must be allowed in `scope`.
    fn check_symbols(&self, ast: &Ast, scope: Scope, place: &str) -> Result<(), ModelError> {
        for (s, at) in ast.symbols_with_spans() {
            if self.allowed(s, scope) {
                continue;
            }
            let base = s.base();
            let hint = if s.order() > 0 && (self.parameters.contains(&base) || self.unknowns.contains(&base))
            {
                format!("`{base}` is a constant here: only coordinates have time derivatives")
            } else if s.order() > 0 && self.coordinate_names().contains(&base) {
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
        system: SystemKind::Cartesian,
        parameters: Vec::new(),
        unknowns: Vec::new(),
        free: Vec::new(),
        declared: Vec::new(),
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

    // the coordinate system first: its coordinates are names a parameter cannot take
    let Some((_, coords_item)) = get("coordinates") else {
        return Err(ModelError::MissingKey {
            file,
            key: "coordinates",
            place: "in the model".into(),
            span: start,
            hint: "add a section `[coordinates]` with `system = \"cartesian\"` (or cylindrical, spherical, intrinsic)".into(),
        });
    };
    let coords = r.table("coordinates", coords_item)?;
    let coords_entries = entries(coords);
    for (k, _) in &coords_entries {
        if !COORDINATE_KEYS.contains(&k.get_ref().as_ref()) {
            return Err(r.unknown_key("key", k, "in [coordinates]", &COORDINATE_KEYS));
        }
    }
    let coord = |name: &str| coords_entries.iter().find(|(k, _)| k.get_ref() == name).map(|(k, v)| (*k, *v));
    let Some((_, system_item)) = coord("system") else {
        return Err(ModelError::MissingKey {
            file,
            key: "system",
            place: "in [coordinates]".into(),
            span: span(coords_item),
            hint: "say which coordinates: `system = \"cartesian\"`, `\"cylindrical\"`, `\"spherical\"` or `\"intrinsic\"`"
                .into(),
        });
    };
    let system_name = r.string("system", system_item)?;
    r.system = SystemKind::from_name(system_name).ok_or_else(|| ModelError::UnknownSystem {
        file: file.clone(),
        name: system_name.to_owned(),
        span: span(system_item),
    })?;
    let system = r.system;

    // built-in names
    r.declare(Symbol::new("t"), "the time", None)?;
    for (n, what) in [("pos", "the position vector"), ("vel", "the velocity"), ("speed", "the speed")] {
        r.declare(Symbol::new(n), what, None)?;
    }
    r.declare(Symbol::new(&format!("pos_{PARTICLE}")), "the particle's position vector", None)?;
    r.declare(Symbol::new(&format!("vel_{PARTICLE}")), "the particle's velocity", None)?;
    for b in ALL_BASIS_NAMES {
        r.declare(Symbol::new(b), "a basis vector", None)?;
    }
    for c in system.coordinate_names() {
        let what = match system {
            SystemKind::Cartesian => "a cartesian coordinate",
            SystemKind::Cylindrical => "a cylindrical coordinate",
            SystemKind::Spherical => "a spherical coordinate",
            SystemKind::Intrinsic => "an intrinsic coordinate",
        };
        r.declare(Symbol::new(c), what, None)?;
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
            let mut info = ParameterInfo { symbol, value: 0.0, unit: None, about: None, positive: true };
            match v.get_ref() {
                DeValue::Table(t) => {
                    let mut value = None;
                    for (pk, pv) in entries(t) {
                        let field = format!("{key}.{}", pk.get_ref());
                        match pk.get_ref().as_ref() {
                            "value" => value = Some(r.number(&field, pv)?),
                            "unit" => info.unit = Some(r.string(&field, pv)?.to_owned()),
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
            parameter_info.push(info);
        }
    }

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

    // coordinates: fixed ones, the path or curvature
    spans.coordinates = span(coords_item);
    let mut placement = Placement::free(system);
    let mut fixed: Vec<(Symbol, Ast)> = Vec::new();
    if let Some((_, item)) = coord("fixed") {
        let table = r.table("fixed", item)?;
        let names = system.coordinate_names();
        for (k, _) in entries(table) {
            if !names.contains(&k.get_ref().as_ref()) {
                return Err(ModelError::NoSuchCoordinate {
                    file,
                    name: k.get_ref().to_string(),
                    system: system.name(),
                    span: span(k),
                });
            }
        }
        r.free = names
            .iter()
            .filter(|n| !table.iter().any(|(k, _)| k.get_ref() == **n))
            .map(|n| Symbol::new(n))
            .collect();
        for (k, v) in entries(table) {
            let key = format!("fixed.{}", k.get_ref());
            let ast = r.expr(&key, v)?;
            r.check_symbols(&ast, Scope::Fixed, &format!("[coordinates] fixed `{}`", k.get_ref()))?;
            let symbol = Symbol::new(k.get_ref());
            spans.fixed.push((symbol, span(k)));
            placement = placement.fix(k.get_ref(), ast.to_expr());
            fixed.push((symbol, ast));
        }
    } else {
        r.free = r.coordinate_names();
    }
    let curvature = coord("curvature");
    let path = coord("path");
    if system != SystemKind::Intrinsic {
        if let Some((k, _)) = curvature.or(path) {
            let key = if curvature.is_some() { "curvature" } else { "path" };
            return Err(ModelError::NotForSystem { file, key, system: system.name(), span: span(k) });
        }
    } else {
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
                r.check_symbols(&ast, Scope::Curvature, "[coordinates] curvature")?;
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
                    r.check_symbols(&ast, Scope::Path, "[coordinates] path")?;
                    components.push(ast.to_expr());
                }
                let [x, y, z]: [Expr; 3] = components.try_into().expect("three components");
                placement.path = Some(Vector::new(x, y, z));
            }
        }
    }

    // the frame
    let mut frame = Frame::default();
    if let Some((_, item)) = get("frame") {
        spans.frame = Some(span(item));
        let ijk: Vec<(Symbol, Vector)> =
            ["i", "j", "k"].iter().zip(0..).map(|(n, a)| (Symbol::new(n), Vector::unit(a))).collect();
        let cx = Context { system: "cartesian", vectors: &ijk, foreign_vectors: &[], scalars: &[] };
        for (k, v) in entries(r.table("frame", item)?) {
            let key = k.get_ref().as_ref();
            match key {
                "angular_velocity" | "origin_acceleration" => {
                    let ast = r.expr(key, v)?;
                    r.check_symbols(&ast, Scope::Frame, &format!("[frame] {key}"))?;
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
    }

    // forces
    let mut forces = Vec::new();
    spans.forces = start;
    if let Some((_, item)) = get("forces") {
        spans.forces = span(item);
        for (k, v) in entries(r.table("forces", item)?) {
            let name = k.get_ref().to_string();
            let ast = r.expr(&name, v)?;
            r.check_symbols(&ast, Scope::Force, &format!("force `{name}`"))?;
            spans.force_symbols.push(ast.symbols_with_spans());
            forces.push(Force { name, expr: ast });
        }
    }

    // the mass
    let mass_ast = match get("mass") {
        Some((_, v)) => {
            let ast = r.expr("mass", v)?;
            r.check_symbols(&ast, Scope::Mass, "the mass")?;
            spans.mass_symbols = ast.symbols_with_spans();
            ast
        }
        None => {
            let m = Symbol::new("m");
            if !r.parameters.contains(&m) {
                return Err(ModelError::NoMass { file, span: spans.parameters.unwrap_or(start) });
            }
            Ast { kind: AstKind::Sym(m), span: start }
        }
    };
    // fixed coordinates and `speed` in the mass are resolved by the derivation
    let mass = mass_ast.to_expr();
    let assumptions = Assumptions::positive(positive);

    // initial values
    let mut initial = Vec::new();
    if let Some((_, item)) = get("initial") {
        for (k, v) in entries(r.table("initial", item)?) {
            let name = k.get_ref().as_ref();
            let symbol = symbol_name(name, 1).filter(|s| r.free.contains(&s.base()));
            let Some(symbol) = symbol else {
                return Err(ModelError::BadInitial {
                    file,
                    name: name.to_owned(),
                    span: span(k),
                    free: r.free.iter().map(|s| s.name().to_owned()).collect(),
                });
            };
            initial.push((symbol, r.number(name, v)?));
        }
    }

    // simulation settings, kept as written
    let simulate = match get("simulate") {
        Some((_, item)) => {
            r.table("simulate", item)?;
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

    let problem = Problem {
        particles: vec![Particle { name: PARTICLE.into(), placement, mass, forces }],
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
