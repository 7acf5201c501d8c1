//! `[frames.NAME]`: frames within frames. Each table is a frame (read by
//! `frame::read_frame_table`, as `[frame]` is, with the orientation read here; what a frame
//! within another may be is checked here);
//! `parent` names the frame it moves in (none: an inertial one). The particles name the frame
//! their coordinates are measured in (`frame = "NAME"` in their coordinates table), all the
//! same one; that frame and its ancestors become the problem's [`Frame`] chain.

use motus_expr::{Span, Symbol};
use motus_mechanics::forces::Context;
use motus_mechanics::frames::{antiderivative, rotation, turning_of};
use motus_mechanics::{Frame, Vector};

use super::frame::{frame_vector, read_frame_table};
use super::particles::RawParticle;
use super::{Item, Reader, Scope, entries, span, symbol_name};
use crate::error::ModelError;

/// The keys of a `[frames.NAME]` table.
pub(super) const FRAMES_KEYS: [&str; 6] =
    ["parent", "angular_velocity", "origin_acceleration", "origin_velocity", "orientation", "fictitious"];

/// One `[frames.NAME]` as read, before the chain is resolved.
struct NamedFrame {
    name: String,
    at: Span,
    frame: Frame,
    parent: Option<(String, Span)>,
}

impl Reader<'_> {
    fn frame_error(&self, message: String, span: Span, hint: Option<String>) -> ModelError {
        ModelError::Mechanics { file: self.file.clone(), message, span, hint }
    }

    /// The frames of `[frames]` and the one the particles are measured in, as the chain from
    /// it to its root (`Frame::parent`); `None` without `[frames]` (and then no particle may
    /// name a frame). Sets the reader's frame names (`i_NAME` in forces).
    pub(super) fn read_frames(
        &mut self,
        item: Option<&Item<'_>>,
        one_frame: Option<&Item<'_>>,
        raw: &[RawParticle<'_, '_>],
    ) -> Result<Option<Frame>, ModelError> {
        // each particle's `frame = "NAME"`
        let mut named: Vec<(String, Span, &str)> = Vec::new();
        for p in raw {
            let Some(table) = p.coordinates.and_then(|c| c.get_ref().as_table()) else { continue };
            if let Some((_, v)) = entries(table).into_iter().find(|(k, _)| k.get_ref() == "frame") {
                named.push((self.string("frame", v)?.to_owned(), span(v), p.name.as_str()));
            }
        }
        let Some(item) = item else {
            if let Some((name, at, _)) = named.first() {
                return Err(self.frame_error(
                    format!("no frame `{name}`: the model has no [frames]"),
                    *at,
                    Some(format!("declare it: `[frames.{name}]` with its `angular_velocity`")),
                ));
            }
            return Ok(None);
        };
        if let Some(one) = one_frame {
            return Err(ModelError::Conflict {
                file: self.file.clone(),
                first: "[frame]",
                second: "[frames]",
                first_span: span(one),
                span: span(item),
            });
        }
        let mut frames = Vec::new();
        for (k, v) in entries(self.table("frames", item)?) {
            let name = k.get_ref().to_string();
            if symbol_name(&name, 0).is_none() {
                return Err(ModelError::InvalidName { file: self.file.clone(), name, span: span(k) });
            }
            // the axes `i_NAME`, … are names no parameter or particle basis may take
            for axis in ["i", "j", "k"] {
                self.declare(Symbol::new(&format!("{axis}_{name}")), "a frame's axis", Some(span(k)))?;
            }
            frames.push(self.named_frame(&name, span(k), v)?);
        }
        let names: Vec<String> = frames.iter().map(|f| f.name.clone()).collect();
        let index = |n: &str| names.iter().position(|m| m == n);
        let known = names.join(", ");
        let mut parents = Vec::with_capacity(frames.len());
        for f in &frames {
            parents.push(match &f.parent {
                None => None,
                Some((p, at)) => Some(index(p).ok_or_else(|| {
                    let near = motus_expr::suggest::nearest(p, names.clone())
                        .map(|n| format!("did you mean `{n}`? "))
                        .unwrap_or_default();
                    self.frame_error(
                        format!("no frame `{p}` for the parent of [frames.{}]", f.name),
                        *at,
                        Some(format!("{near}the frames are: {known}")),
                    )
                })?),
            });
        }
        // a cycle: following the parents from a frame comes back to it
        for start in 0..frames.len() {
            let (mut at, mut seen) = (start, vec![start]);
            while let Some(p) = parents[at] {
                if p == start {
                    let mut cycle: Vec<&str> = seen.iter().map(|i| names[*i].as_str()).collect();
                    cycle.push(&names[start]);
                    return Err(self.frame_error(
                        format!("the frames' parents make a cycle: {}", cycle.join(" -> ")),
                        frames[start].parent.as_ref().map(|(_, s)| *s).unwrap_or(frames[start].at),
                        Some(
                            "the first frame of a chain has no `parent` (it moves in an inertial frame)"
                                .into(),
                        ),
                    ));
                }
                if seen.contains(&p) {
                    break; // a cycle that does not pass through `start`: found from its own start
                }
                seen.push(p);
                at = p;
            }
        }
        // the particles' frame: one, named by each
        let Some((first, first_at, _)) = named.first() else {
            return Err(self.frame_error(
                "the model has [frames] but no particle names the frame its coordinates are measured in"
                    .into(),
                span(item),
                Some(format!("add `frame = \"NAME\"` to the coordinates (the frames are: {known})")),
            ));
        };
        for (name, at, _) in &named {
            if index(name).is_none() {
                let near = motus_expr::suggest::nearest(name, names.clone())
                    .map(|n| format!("did you mean `{n}`? "))
                    .unwrap_or_default();
                return Err(self.frame_error(
                    format!("no frame `{name}` in [frames]"),
                    *at,
                    Some(format!("{near}the frames are: {known}")),
                ));
            }
            if name != first {
                return Err(self.frame_error(
                    format!("the particles are measured in two frames, `{first}` and `{name}`"),
                    *at,
                    Some("measure every particle in one frame".into()),
                ));
            }
        }
        if named.len() < raw.len() {
            let p = raw.iter().find(|p| !named.iter().any(|(_, _, q)| *q == p.name)).expect("one without");
            return Err(self.frame_error(
                format!("particle `{}` names no frame, and the others `{first}`", p.name),
                p.coordinates.map(span).unwrap_or(*first_at),
                Some(format!("add `frame = \"{first}\"` to its coordinates")),
            ));
        }
        // the chain from the particles' frame to its root
        let mut chain = Vec::new();
        let mut at = index(first);
        while let Some(i) = at {
            chain.push(i);
            at = parents[i];
        }
        self.frame_names = chain.iter().map(|i| names[*i].clone()).collect();
        let mut frame: Option<Frame> = None;
        for i in chain.into_iter().rev() {
            let mut f = frames[i].frame.clone();
            f.parent = frame.map(Box::new);
            frame = Some(f);
        }
        Ok(frame)
    }

    /// One `[frames.NAME]` table.
    fn named_frame(&mut self, name: &str, at: Span, item: &Item<'_>) -> Result<NamedFrame, ModelError> {
        let mut frame = read_frame_table(self, item, Some(name))?;
        frame.name = Some(name.to_owned());
        let section = format!("[frames.{name}]");
        let table = self.table(&format!("frames.{name}"), item)?;
        let get = |key: &str| entries(table).into_iter().find(|(k, _)| k.get_ref() == key).map(|(_, v)| v);
        let parent = match get("parent") {
            Some(v) => Some((self.string("parent", v)?.to_owned(), span(v))),
            None => None,
        };
        let t = Symbol::new("t");
        if parent.is_none() && frame.origin_velocity.0.iter().any(|c| c.contains(t)) {
            return Err(self.frame_error(
                format!("the `origin_velocity` of {section} depends on `t`"),
                get("origin_velocity").map(span).unwrap_or(at),
                Some("the first frame of a chain moves at a constant velocity: give its `origin_acceleration` (on its own i, j, k)".into()),
            ));
        }
        if parent.is_some() {
            // the orientation and the origin's position in the parent are integrals over t
            let value = |key: &str| get(key).map(span).unwrap_or(at);
            if turning_of(&frame.angular_velocity, t).is_none() {
                return Err(self.frame_error(
                    format!("the angular velocity of {section} turns its direction or its rate is not a polynomial in `t`"),
                    value("angular_velocity"),
                    Some("a frame within another turns about one axis of its own, at a rate polynomial in t, as in `(w0 + alpha*t)*k` (its axes turn by the rate's integral)".into()),
                ));
            }
            for key in ["origin_velocity", "origin_acceleration"] {
                let vector = if key == "origin_velocity" {
                    &frame.origin_velocity
                } else {
                    &frame.origin_acceleration
                };
                let twice =
                    |e: &motus_expr::Expr| antiderivative(e, t).and_then(|once| antiderivative(&once, t));
                if vector.0.iter().any(|c| twice(c).is_none()) {
                    return Err(self.frame_error(
                        format!("the `{key}` of {section} is not a polynomial in `t`"),
                        value(key),
                        Some("the origin of a frame within another moves by polynomials in t, on its parent's i, j, k (its position there is their integral)".into()),
                    ));
                }
            }
        }
        Ok(NamedFrame { name: name.to_owned(), at, frame, parent })
    }

    /// `orientation = { axis = "VECTOR", angle = "ANGLE" }`: the frame's axes at `t = 0` are
    /// the parent's turned by `angle` about `axis` (on the parent's axes), both constant.
    pub(super) fn orientation(
        &mut self,
        section: &str,
        v: &Item<'_>,
        cx: &Context<'_>,
    ) -> Result<[Vector; 3], ModelError> {
        let table = self.table("orientation", v)?;
        let (mut axis, mut angle) = (None, None);
        for (k, item) in entries(table) {
            let key = k.get_ref().as_ref();
            match key {
                "axis" | "angle" => {
                    let ast = self.expr(key, item)?;
                    self.check_symbols(&ast, Scope::Frame, &format!("{section} orientation.{key}"))?;
                    if ast.to_expr().contains(Symbol::new("t")) {
                        return Err(self.frame_error(
                            format!("the orientation of {section} depends on `t`"),
                            span(item),
                            Some("the orientation is the constant rotation at t = 0; the axes then turn with the angular velocity".into()),
                        ));
                    }
                    if key == "axis" {
                        let a = frame_vector(&ast, cx, &self.file, "orientation.axis")?;
                        if a.is_zero() {
                            return Err(self.frame_error(
                                "the orientation's axis is the zero vector".into(),
                                span(item),
                                Some("give the axis of the rotation, as in `k`".into()),
                            ));
                        }
                        axis = Some(a);
                    } else {
                        angle = Some(ast.to_expr());
                    }
                }
                _ => {
                    return Err(self.unknown_key(
                        "key",
                        k,
                        &format!("in {section} orientation"),
                        &["axis", "angle"],
                    ));
                }
            }
        }
        match (axis, angle) {
            (Some(axis), Some(angle)) => Ok(rotation(&axis, &angle)),
            _ => Err(ModelError::MissingKey {
                file: self.file.clone(),
                key: "axis",
                place: format!("in {section} orientation"),
                span: span(v),
                hint: "write the rotation as `orientation = { axis = \"k\", angle = \"psi\" }`".into(),
            }),
        }
    }

    /// The hint for a symbol `i_X`, `j_X`, `k_X` where `X` is no frame of the chain and no
    /// particle: a force on a frame the model lacks.
    pub(super) fn frame_axis_hint(&self, s: Symbol) -> Option<String> {
        let name = s.name();
        let rest = ["i_", "j_", "k_"].iter().find_map(|p| name.strip_prefix(p))?;
        if self.particles.iter().any(|p| p.name == rest) || rest.is_empty() {
            return None;
        }
        Some(if self.frame_names.is_empty() {
            format!(
                "`{name}` is an axis of a frame `{rest}`, and the model has no [frames]: declare `[frames.{rest}]`"
            )
        } else {
            format!(
                "no frame `{rest}` that the particles' frame moves in: the frames are {}",
                self.frame_names.join(", ")
            )
        })
    }
}
