//! The particles of a model: their tables, coordinate systems and placements (fixed
//! coordinates, path or curvature).

use std::ops::Div;

use motus_expr::{Expr, Span, Substitution, Symbol, TimeDerivative};
use motus_mechanics::{Coordinate, Placement, SystemKind, Vector};
use toml::de::DeValue;

use super::{COORDINATE_KEYS, Item, Key, PARTICLE, PARTICLE_KEYS, Reader, Scope, entries, span, symbol_name};
use crate::ParticleSpans;
use crate::error::ModelError;
use crate::units::Dim;

/// The parts of one particle as written: its name, and its `coordinates`, `forces` and `mass`
/// entries (at the top level for a one-particle model, in `[particles.NAME]` otherwise).
pub(super) struct RawParticle<'t, 'i> {
    pub(super) name: String,
    /// Where the particle is declared (its `[particles.NAME]` key), for messages.
    pub(super) at: Span,
    /// The place its keys are in, for messages (`in [particles.A]`).
    pub(super) place: String,
    pub(super) coordinates: Option<&'t Item<'i>>,
    pub(super) forces: Option<&'t Item<'i>>,
    pub(super) mass: Option<&'t Item<'i>>,
}

/// The particles of a model: `[particles.NAME]` tables, or the top-level `coordinates`,
/// `forces` and `mass` of the one particle `P`.
pub(super) fn raw_particles<'t, 'i>(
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
pub(super) fn coordinate_system(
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
        if key == "origin" && !several {
            return Err(ModelError::OriginAlone { file, span: span(k) });
        }
        if !COORDINATE_KEYS.contains(&key) || (key == "names" && !several) {
            let known: &[&'static str] = if several { &COORDINATE_KEYS } else { &COORDINATE_KEYS[..5] };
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
pub(super) fn coordinate_dim(system: SystemKind, index: usize) -> Dim {
    match (system, index) {
        (SystemKind::Cylindrical, 1) | (SystemKind::Spherical, 1 | 2) => Dim::NONE,
        _ => Dim::LENGTH,
    }
}

/// The spans of a `names` array's entries, to locate a clash with another name.
pub(super) fn name_spans(raw: &RawParticle<'_, '_>) -> Vec<Span> {
    let Some(table) = raw.coordinates.and_then(|c| c.get_ref().as_table()) else { return Vec::new() };
    match table.get("names").map(|v| v.get_ref()) {
        Some(DeValue::Array(a)) => a.iter().map(span).collect(),
        _ => Vec::new(),
    }
}

/// Each fixed coordinate of `placement` and its rate, as values to put in: `r -> l`,
/// `r' -> l'` (a rate that cannot be differentiated is left out).
pub(super) fn fixed_substitution(placement: &Placement, free: &[Symbol]) -> Substitution {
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
pub(super) fn read_placement(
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
    if let Some((_, item)) = coord("origin") {
        let name = r.string("origin", item)?;
        if !r.particles.iter().any(|q| q.name == name) {
            return Err(ModelError::UnknownOrigin {
                file,
                name: name.to_owned(),
                particle: p.name.clone(),
                span: span(item),
                particles: r.particles.iter().map(|q| q.name.clone()).filter(|n| *n != p.name).collect(),
            });
        }
        placement.origin = Some(name.to_owned());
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

/// The span of particle `p`'s `origin` value (the file's start if it has none).
fn origin_span(p: &RawParticle<'_, '_>) -> Span {
    let table = p.coordinates.and_then(|c| c.get_ref().as_table());
    table.and_then(|t| t.get("origin")).map(span).unwrap_or_default()
}

/// The particles placed relative to others (`origin`, each naming a particle: checked by
/// [`read_placement`]) form chains that start at the frame's origin (no cycle), and every
/// origin and every particle placed from one has a position on `i, j, k`.
pub(super) fn check_origins(
    r: &Reader<'_>,
    raw: &[RawParticle<'_, '_>],
    placements: &[Placement],
) -> Result<(), ModelError> {
    let index = |name: &str| raw.iter().position(|p| p.name == name);
    let origin_of = |i: usize| placements[i].origin.as_deref().and_then(index);
    for (i, p) in raw.iter().enumerate() {
        let Some(o) = origin_of(i) else { continue };
        // only the curvature: no position to add to, or to add
        let no_position = |q: &Placement| q.system == SystemKind::Intrinsic && q.path.is_none();
        for (who, role) in [(i, "placed relative to another particle"), (o, "the origin of another particle")]
        {
            if no_position(&placements[who]) {
                return Err(ModelError::OriginWithoutPosition {
                    file: r.file.clone(),
                    particle: raw[who].name.clone(),
                    role,
                    span: if who == i {
                        origin_span(p)
                    } else {
                        raw[who].coordinates.map(span).unwrap_or(raw[who].at)
                    },
                });
            }
        }
        // follow the chain from `i`: it must end at a particle with no origin
        let mut seen = vec![i];
        let mut at = o;
        loop {
            if let Some(start) = seen.iter().position(|s| *s == at) {
                let members = &seen[start..];
                let mut cycle: Vec<String> = members.iter().map(|m| raw[*m].name.clone()).collect();
                cycle.push(raw[at].name.clone());
                return Err(ModelError::OriginCycle {
                    file: r.file.clone(),
                    cycle,
                    span: origin_span(&raw[members[0]]),
                    more: members[1..].iter().map(|m| origin_span(&raw[*m])).collect(),
                });
            }
            seen.push(at);
            match origin_of(at) {
                Some(next) => at = next,
                None => break,
            }
        }
    }
    Ok(())
}
