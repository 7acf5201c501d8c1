//! `--plot FILE.svg`: what is drawn and the bounded copy of the rows it is drawn from.
//!
//! The curves come from a solve of their own whose grid is set by the plot, not by `--dt`
//! ([`samples`]): at least [`MIN_SAMPLES`] points of the solver's dense output over the run and
//! at least [`SAMPLES_PER_STEP`] per step of the solver, so no oscillation the solver resolves
//! is aliased, whatever the output grid of the file.
//!
//! The rows stream past; what the plot keeps is decimated by time: the run's time is cut into at
//! most [`BUCKETS`] equal intervals (the width doubles, merging neighbours, whenever there would
//! be more), and each interval keeps, per curve, its first and last points and those where the
//! plotted x and y are least and greatest. No peak is lost (every extreme of every interval
//! stays), the memory is bounded whatever the number of rows, and a run with fewer rows than
//! intervals keeps every row.

use super::output::RowSink;
use anyhow::bail;

/// Intervals of time kept: more than the plot's width in pixels, so each pixel column has its
/// extremes.
pub(crate) const BUCKETS: usize = 1024;

/// The fewest dense-output points a plot samples over its run.
pub(crate) const MIN_SAMPLES: u64 = 1 << 15;

/// Dense-output points per accepted step of the solver: the steps follow the fastest motion
/// the solver resolves, so this many points per step leave no oscillation aliased.
pub(crate) const SAMPLES_PER_STEP: u64 = 8;

/// The most points a plot samples (a bound on its cost; the kept points are bounded anyway).
pub(crate) const MAX_SAMPLES: u64 = 1 << 23;

/// The number of dense-output points of the plot of a run that took `steps` accepted steps.
pub(crate) fn samples(steps: usize) -> u64 {
    (steps as u64).saturating_mul(SAMPLES_PER_STEP).clamp(MIN_SAMPLES, MAX_SAMPLES)
}

/// What a column of the trajectory is, for the labels and `--wrap-angles`.
#[derive(Clone, Debug)]
pub(crate) struct Column {
    /// As in the CSV header: `t`, `phi`, `phi'`, `N`.
    pub(crate) name: String,
    /// The unit, when the model gives one (see `labels::units`).
    pub(crate) unit: Option<String>,
    /// A coordinate that is an angle (not its rate): `--wrap-angles` wraps it.
    pub(crate) angle: bool,
}

/// What the plot draws.
#[derive(Clone, Debug, PartialEq)]
pub(crate) enum Layout {
    /// One panel per column, against time, the panels stacked on one time axis.
    Panels(Vec<usize>),
    /// Column `y` against column `x`: `--path x,y`, or `--phase` (`q'` against `q`).
    Plane { x: usize, y: usize, same_scale: bool },
}

/// The plot flags as given.
pub(crate) struct Request<'a> {
    pub(crate) vars: Option<&'a str>,
    pub(crate) path: Option<&'a str>,
    pub(crate) phase: bool,
}

/// The column of `name` (as written on the command line, spaces trimmed), with a hint.
fn column_of(name: &str, columns: &[Column], flag: &str) -> anyhow::Result<usize> {
    let name = name.trim();
    if let Some(i) = columns.iter().skip(1).position(|c| c.name == name) {
        return Ok(i + 1);
    }
    let names: Vec<String> = columns.iter().skip(1).map(|c| c.name.clone()).collect();
    let hint = motus_expr::suggest::nearest(name, names.clone())
        .map(|n| format!("did you mean `{n}`?"))
        .unwrap_or_else(|| format!("the quantities are {}", names.join(", ")));
    bail!("{flag}: `{name}` is not a coordinate, a rate or a reaction of this model; {hint}")
}

/// The layout the flags ask for, the names checked against the columns `t, states…,
/// reactions…` of a model with `n_states` states.
pub(crate) fn layout(request: &Request, columns: &[Column], n_states: usize) -> anyhow::Result<Layout> {
    if let Some(path) = request.path {
        let names: Vec<&str> = path.split(',').collect();
        let [x, y] = names[..] else {
            bail!("--path {path}: expected two quantities X,Y, e.g. --path x,y");
        };
        let (x, y) = (column_of(x, columns, "--path")?, column_of(y, columns, "--path")?);
        // a trajectory in the plane keeps its shape when both axes are lengths (or both angles)
        let same_scale = columns[x].unit.is_some() && columns[x].unit == columns[y].unit;
        return Ok(Layout::Plane { x, y, same_scale });
    }
    if request.phase {
        let coordinates = n_states / 2;
        if coordinates != 1 {
            bail!("--phase needs a model with one free coordinate; this one has {coordinates}");
        }
        return Ok(Layout::Plane { x: 1, y: 2, same_scale: false });
    }
    let panels = match request.vars {
        Some(list) => {
            let panels = list
                .split(',')
                .filter(|n| !n.trim().is_empty())
                .map(|n| column_of(n, columns, "--plot-vars"))
                .collect::<anyhow::Result<Vec<usize>>>()?;
            if panels.is_empty() {
                bail!("--plot-vars {list}: name at least one quantity, e.g. --plot-vars \"x,y'\"");
            }
            panels
        }
        // the coordinates; a prescribed motion has none, and its reactions are what it computes
        None if n_states > 0 => (1..=n_states).step_by(2).collect(),
        None => (1..columns.len()).collect(),
    };
    if panels.is_empty() {
        bail!("--plot: this model has neither free coordinates nor reactions: there is nothing to plot");
    }
    Ok(Layout::Panels(panels))
}

/// `v` wrapped to (-pi, pi].
pub(crate) fn wrap_angle(v: f64) -> f64 {
    let tau = std::f64::consts::TAU;
    let r = v.rem_euclid(tau);
    if r > std::f64::consts::PI { r - tau } else { r }
}

#[derive(Clone, Copy, Debug, PartialEq)]
struct Point {
    t: f64,
    x: f64,
    y: f64,
}

/// One interval of time of a curve: the points to draw for it.
#[derive(Clone, Copy, Debug)]
struct Bucket {
    index: u64,
    first: Point,
    last: Point,
    min_x: Point,
    max_x: Point,
    min_y: Point,
    max_y: Point,
}

impl Bucket {
    fn new(index: u64, p: Point) -> Self {
        Self { index, first: p, last: p, min_x: p, max_x: p, min_y: p, max_y: p }
    }

    /// Adds the later bucket or point `b` (its first point is after this one's last).
    fn absorb(&mut self, b: &Bucket) {
        self.last = b.last;
        if b.min_x.x < self.min_x.x {
            self.min_x = b.min_x;
        }
        if b.max_x.x > self.max_x.x {
            self.max_x = b.max_x;
        }
        if b.min_y.y < self.min_y.y {
            self.min_y = b.min_y;
        }
        if b.max_y.y > self.max_y.y {
            self.max_y = b.max_y;
        }
    }

    /// The distinct points in time order.
    fn points(&self, into: &mut Vec<(f64, f64)>) {
        let mut ps = [self.first, self.min_x, self.max_x, self.min_y, self.max_y, self.last];
        ps.sort_by(|a, b| a.t.total_cmp(&b.t));
        let mut previous: Option<Point> = None;
        for p in ps {
            if previous.is_none_or(|q| q.t != p.t) {
                into.push((p.x, p.y));
            }
            previous = Some(p);
        }
    }
}

/// A curve decimated by time (see the module's comment): column `y` against column `x`, or
/// against `t` when `x` is `None`.
#[derive(Debug)]
struct Curve {
    x: Option<usize>,
    y: usize,
    buckets: Vec<Bucket>,
}

/// The decimated curves of a plot, fed the rows `t, y…, reactions…`.
#[derive(Debug)]
pub(crate) struct PlotData {
    pub(crate) layout: Layout,
    curves: Vec<Curve>,
    /// Per column: whether its values are wrapped to (-pi, pi] before they are kept.
    wrapped: Vec<bool>,
    t0: f64,
    /// Width of an interval: a power-of-two fraction of the run's span, so merging is exact.
    width: f64,
}

impl PlotData {
    /// For a run from `t0` to at most `t_end` of the columns `columns`; with `wrap`, the angles
    /// are wrapped to (-pi, pi].
    pub(crate) fn new(layout: Layout, columns: &[Column], wrap: bool, (t0, t_end): (f64, f64)) -> Self {
        let curves: Vec<(Option<usize>, usize)> = match &layout {
            Layout::Panels(panels) => panels.iter().map(|&c| (None, c)).collect(),
            Layout::Plane { x, y, .. } => vec![(Some(*x), *y)],
        };
        let span = (t_end - t0).max(f64::MIN_POSITIVE);
        Self {
            layout,
            curves: curves.into_iter().map(|(x, y)| Curve { x, y, buckets: Vec::new() }).collect(),
            wrapped: columns.iter().map(|c| wrap && c.angle).collect(),
            t0,
            // fine enough that distinct rows of any real run start in distinct intervals
            width: span * (-40f64).exp2(),
        }
    }

    /// Whether column `c` is drawn wrapped (a jump of 2 pi is then not joined).
    pub(crate) fn is_wrapped(&self, c: usize) -> bool {
        self.wrapped.get(c).copied().unwrap_or(false)
    }

    /// Doubles the width of the intervals, merging neighbours.
    fn coarsen(&mut self) {
        self.width *= 2.0;
        for curve in &mut self.curves {
            let mut merged: Vec<Bucket> = Vec::with_capacity(curve.buckets.len() / 2 + 1);
            for b in &curve.buckets {
                let index = b.index / 2;
                match merged.last_mut() {
                    Some(m) if m.index == index => m.absorb(b),
                    _ => merged.push(Bucket { index, ..*b }),
                }
            }
            curve.buckets = merged;
        }
    }

    /// The curves to draw, each as its points in time order, in the order of the layout.
    pub(crate) fn series(&self) -> Vec<Vec<(f64, f64)>> {
        self.curves
            .iter()
            .map(|c| {
                let mut points = Vec::with_capacity(c.buckets.len() * 2);
                for b in &c.buckets {
                    b.points(&mut points);
                }
                points
            })
            .collect()
    }
}

impl RowSink for PlotData {
    fn row(&mut self, row: &[f64]) -> anyhow::Result<()> {
        let t = row[0];
        let index = ((t - self.t0) / self.width).max(0.0) as u64;
        let value = |c: usize| if self.wrapped[c] { wrap_angle(row[c]) } else { row[c] };
        let mut grew = false;
        for curve in &mut self.curves {
            let p = Point { t, x: curve.x.map_or(t, value), y: value(curve.y) };
            match curve.buckets.last_mut() {
                Some(b) if b.index == index => b.absorb(&Bucket::new(index, p)),
                _ => {
                    curve.buckets.push(Bucket::new(index, p));
                    grew = curve.buckets.len() > BUCKETS;
                }
            }
        }
        if grew {
            self.coarsen();
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn columns(names: &[&str]) -> Vec<Column> {
        names
            .iter()
            .map(|n| Column {
                name: n.to_string(),
                unit: None,
                angle: n.starts_with("phi") && !n.ends_with('\''),
            })
            .collect()
    }

    /// Many more rows than intervals: the kept points are bounded, and the extremes of a
    /// spike one row wide survive.
    #[test]
    fn decimation_keeps_the_extremes_in_bounded_memory() {
        let mut data = PlotData::new(Layout::Panels(vec![1]), &columns(&["t", "x", "x'"]), false, (0.0, 1.0));
        let n = 1_000_000;
        for k in 0..=n {
            let t = k as f64 / n as f64;
            let y = if k == 123_457 {
                50.0
            } else if k == 654_321 {
                -7.0
            } else {
                (t * 40.0).sin()
            };
            data.row(&[t, y, 0.0]).unwrap();
        }
        let series = data.series();
        assert!(data.curves[0].buckets.len() <= BUCKETS);
        assert!(series[0].len() <= 6 * BUCKETS, "{}", series[0].len());
        let max = series[0].iter().map(|p| p.1).fold(f64::NEG_INFINITY, f64::max);
        let min = series[0].iter().map(|p| p.1).fold(f64::INFINITY, f64::min);
        assert_eq!((max, min), (50.0, -7.0));
        assert_eq!(series[0].first(), Some(&(0.0, 0.0)));
        assert_eq!(series[0].last().map(|p| p.0), Some(1.0));
        assert!(series[0].windows(2).all(|w| w[0].0 < w[1].0), "time order, no repeats");
    }

    /// Fewer rows than intervals: every row is kept.
    #[test]
    fn a_short_run_keeps_every_row() {
        let mut data =
            PlotData::new(Layout::Panels(vec![1]), &columns(&["t", "x", "x'"]), false, (0.0, 10.0));
        for k in 0..=200 {
            data.row(&[k as f64 * 0.05, k as f64, 0.0]).unwrap();
        }
        let series = data.series();
        assert_eq!(series[0].len(), 201);
        assert!(series[0].iter().enumerate().all(|(k, p)| *p == (k as f64 * 0.05, k as f64)));
    }

    /// `--wrap-angles` wraps the angles only, to (-pi, pi]; the rates and the rest as given.
    #[test]
    fn wrapping_applies_to_angles_only() {
        use std::f64::consts::PI;
        assert_eq!(wrap_angle(PI), PI);
        assert_eq!(wrap_angle(-PI), PI);
        assert!((wrap_angle(3.0 * PI + 0.5) - (-PI + 0.5)).abs() < 1e-12);
        assert_eq!(wrap_angle(0.25), 0.25);
        let cols = columns(&["t", "phi", "phi'"]);
        let mut data = PlotData::new(Layout::Panels(vec![1, 2]), &cols, true, (0.0, 1.0));
        data.row(&[0.0, 7.0, 7.0]).unwrap();
        let series = data.series();
        assert!((series[0][0].1 - (7.0 - 2.0 * PI)).abs() < 1e-12);
        assert_eq!(series[1][0].1, 7.0);
    }

    /// The names of `--plot-vars` and `--path` are the CSV's, checked with a hint.
    #[test]
    fn layouts_from_the_flags() {
        let cols = columns(&["t", "x", "x'", "y", "y'", "N"]);
        let ask = |vars, path, phase| layout(&Request { vars, path, phase }, &cols, 4);
        assert_eq!(ask(None, None, false).unwrap(), Layout::Panels(vec![1, 3]));
        assert_eq!(ask(Some("x, y',N"), None, false).unwrap(), Layout::Panels(vec![1, 4, 5]));
        assert_eq!(ask(None, Some("x,y"), false).unwrap(), Layout::Plane { x: 1, y: 3, same_scale: false });
        let e = ask(Some("x,yy"), None, false).unwrap_err().to_string();
        assert!(e.contains("`yy` is not a coordinate") && e.contains("did you mean `y`?"), "{e}");
        assert!(ask(None, Some("x"), false).unwrap_err().to_string().contains("expected two quantities"));
        assert!(
            ask(None, None, true).unwrap_err().to_string().contains("one free coordinate; this one has 2")
        );
        // a prescribed motion: its reactions
        assert_eq!(
            layout(&Request { vars: None, path: None, phase: false }, &columns(&["t", "N", "f"]), 0).unwrap(),
            Layout::Panels(vec![1, 2])
        );
    }
}
