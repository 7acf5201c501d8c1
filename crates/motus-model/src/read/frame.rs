//! A frame's table, `[frame]` or one `[frames.NAME]`: the frame's angular velocity, its
//! origin's acceleration (and, in a chain, velocity), its orientation and the fictitious terms
//! to keep.

use std::ops::Div;

use motus_expr::{Substitution, Symbol};
use motus_mechanics::forces::{Context, ForceErrorKind, Value, eval};
use motus_mechanics::{Fictitious, ForceError, Frame, Vector};
use toml::de::DeValue;

use super::{FICTITIOUS, FRAME_KEYS, Item, Reader, Scope, entries, span};
use crate::error::ModelError;
use crate::units::Dim;

/// The `[frame]` table.
pub(super) fn read_frame(r: &mut Reader<'_>, item: &Item<'_>) -> Result<Frame, ModelError> {
    read_frame_table(r, item, None)
}

/// A frame's table: `[frame]` (`name` None), or `[frames.NAME]`, with the keys of a frame
/// of a chain (`origin_velocity`, `orientation`; `parent` is resolved by read/frames.rs, which
/// also checks what a frame within another may be).
pub(super) fn read_frame_table(
    r: &mut Reader<'_>,
    item: &Item<'_>,
    name: Option<&str>,
) -> Result<Frame, ModelError> {
    let file = r.file.clone();
    let section = match name {
        None => "[frame]".to_owned(),
        Some(n) => format!("[frames.{n}]"),
    };
    let table_key = match name {
        None => "frame".to_owned(),
        Some(n) => format!("frames.{n}"),
    };
    let mut frame = Frame::default();
    let ijk: Vec<(Symbol, Vector)> =
        ["i", "j", "k"].iter().zip(0..).map(|(n, a)| (Symbol::new(n), Vector::unit(a))).collect();
    let no_values = Substitution::default();
    let assumptions = r.assumptions.clone();
    let cx = Context {
        system: "cartesian",
        vectors: &ijk,
        foreign_vectors: &[],
        scalars: &[],
        fixed: &no_values,
        assumptions: &assumptions,
    };
    for (k, v) in entries(r.table(&table_key, item)?) {
        let key = k.get_ref().as_ref();
        match key {
            "parent" if name.is_some() => {}
            "orientation" if name.is_some() => frame.orientation = Some(r.orientation(&section, v, &cx)?),
            "angular_velocity" | "origin_acceleration" | "origin_velocity"
                if key != "origin_velocity" || name.is_some() =>
            {
                let ast = r.expr(key, v)?;
                r.check_symbols(&ast, Scope::Frame, &format!("{section} {key}"))?;
                let (dim, what) = match key {
                    "angular_velocity" => (Dim::NONE.div(Dim::TIME), "an angular velocity"),
                    "origin_velocity" => (Dim::LENGTH.div(Dim::TIME), "a velocity"),
                    _ => (Dim::LENGTH.div(Dim::TIME).div(Dim::TIME), "an acceleration"),
                };
                r.dim_checks.push((ast.clone(), dim, format!("{section} {key}"), what));
                let key_name = match name {
                    None => key.to_owned(),
                    Some(n) => format!("frames.{n}.{key}"),
                };
                let vector = frame_vector(&ast, &cx, &file, &key_name)?;
                match key {
                    "angular_velocity" => frame.angular_velocity = vector,
                    "origin_velocity" => frame.origin_velocity = vector,
                    _ => frame.origin_acceleration = vector,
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
                                place: format!("in {section}"),
                                span: span(name),
                                known: FICTITIOUS.to_vec(),
                            });
                        }
                    }
                }
                frame.keep = keep;
            }
            _ if name.is_some() => {
                return Err(r.unknown_key("key", k, &format!("in {section}"), &super::frames::FRAMES_KEYS));
            }
            _ => return Err(r.unknown_key("key", k, "in [frame]", &FRAME_KEYS)),
        }
    }
    Ok(frame)
}

/// The vector value of a frame's vector expression `ast` (`0` is the zero vector).
pub(super) fn frame_vector(
    ast: &motus_expr::Ast,
    cx: &Context<'_>,
    file: &crate::error::SourceFile,
    key: &str,
) -> Result<Vector, ModelError> {
    let frame_error = |error| ModelError::Frame { file: file.clone(), key: key.to_owned(), error };
    match eval(ast, cx).map_err(frame_error)? {
        Value::Vector(v) => Ok(v),
        Value::Scalar(e) if e.is_zero() => Ok(Vector::zero()),
        Value::Scalar(_) => Err(frame_error(ForceError { kind: ForceErrorKind::NotAVector, span: ast.span })),
    }
}
