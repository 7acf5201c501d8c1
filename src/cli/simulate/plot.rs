//! `--plot FILE.svg`: the coordinates against time, or the phase plane, from a bounded copy of
//! the trajectory, with every model string made safe for XML.
//!
//! The rows stream past; what the plot keeps is decimated by time: the run's time is cut into at
//! most [`BUCKETS`] equal intervals (the width doubles, merging neighbours, whenever there would
//! be more), and each interval keeps, per curve, its first and last points and those where the
//! plotted x and y are least and greatest. No peak is lost (every extreme of every interval
//! stays), the memory is bounded whatever the number of rows, and a run with fewer rows than
//! intervals keeps every row.

use super::output::RowSink;
use anyhow::bail;
use plotters::prelude::*;

/// Intervals of time kept: more than the plot's width in pixels, so each pixel column has its
/// extremes.
const BUCKETS: usize = 1024;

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

/// A curve decimated by time (see the module's comment).
#[derive(Debug)]
struct Curve {
    buckets: Vec<Bucket>,
}

/// The decimated curves of a plot, fed the rows `t, y…, reactions…`.
#[derive(Debug)]
pub(crate) struct PlotData {
    phase: bool,
    /// Columns of the plotted coordinates (time plot) or of `q` and `q'` (phase plane).
    columns: Vec<usize>,
    curves: Vec<Curve>,
    t0: f64,
    /// Width of an interval: a power-of-two fraction of the run's span, so merging is exact.
    width: f64,
}

impl PlotData {
    /// For a run from `t0` to at most `t_end` of `n_states` states.
    pub(crate) fn new(n_states: usize, phase: bool, (t0, t_end): (f64, f64)) -> anyhow::Result<Self> {
        let coordinates: Vec<usize> = (0..n_states).step_by(2).map(|i| i + 1).collect();
        if phase && coordinates.len() != 1 {
            bail!("--phase needs a model with one free coordinate; this one has {}", coordinates.len());
        }
        let (columns, n_curves) =
            if phase { (vec![1, 2], 1) } else { (coordinates.clone(), coordinates.len()) };
        let span = (t_end - t0).max(f64::MIN_POSITIVE);
        Ok(Self {
            phase,
            columns,
            curves: (0..n_curves).map(|_| Curve { buckets: Vec::new() }).collect(),
            t0,
            // fine enough that distinct rows of any real run start in distinct intervals
            width: span * (-40f64).exp2(),
        })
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

    /// The curves to draw, each as its points in time order.
    fn series(&self) -> Vec<Vec<(f64, f64)>> {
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
        let mut grew = false;
        for (k, curve) in self.curves.iter_mut().enumerate() {
            let p = if self.phase {
                Point { t, x: row[self.columns[0]], y: row[self.columns[1]] }
            } else {
                Point { t, x: t, y: row[self.columns[k]] }
            };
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

/// `text` as it may appear in an XML 1.0 document: the characters XML forbids (NUL and the
/// other C0 controls but tab, newline and carriage return; U+FFFE, U+FFFF) written as `\u{..}`.
/// plotters escapes `& < > " '` itself.
pub(crate) fn xml_safe(text: &str) -> String {
    let mut out = String::with_capacity(text.len());
    for c in text.chars() {
        let forbidden = (c < ' ' && !matches!(c, '\t' | '\n' | '\r')) || matches!(c, '\u{FFFE}' | '\u{FFFF}');
        if forbidden {
            out.push_str(&c.escape_unicode().to_string());
        } else {
            out.push(c);
        }
    }
    out
}

/// The SVG text of the plot; `title` is the model's name, `columns` the trajectory's.
pub(crate) fn svg(data: &PlotData, title: &str, columns: &[String]) -> anyhow::Result<String> {
    let names: Vec<String> = if data.phase {
        vec![xml_safe(&format!("{}' against {}", columns[1], columns[1]))]
    } else {
        data.columns.iter().map(|&c| xml_safe(&columns[c])).collect()
    };
    let series = data.series();
    let bounds = |f: &dyn Fn(&(f64, f64)) -> f64| {
        let values = series.iter().flat_map(|s| s.iter().map(f));
        let (lo, hi) = values.fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), v| (lo.min(v), hi.max(v)));
        if !lo.is_finite() || !hi.is_finite() {
            (0.0, 1.0)
        } else if hi - lo < 1e-12 * hi.abs().max(1.0) {
            (lo - 0.5, hi + 0.5)
        } else {
            (lo, hi)
        }
    };
    let (x0, x1) = bounds(&|p| p.0);
    let (y0, y1) = bounds(&|p| p.1);
    let mut text = String::new();
    {
        let root = SVGBackend::with_string(&mut text, (800, 500)).into_drawing_area();
        let err = |e: &dyn std::fmt::Display| anyhow::anyhow!("cannot plot: {e}");
        root.fill(&WHITE).map_err(|e| err(&e))?;
        let mut chart = ChartBuilder::on(&root)
            .caption(xml_safe(title), ("sans-serif", 18))
            .margin(12)
            .x_label_area_size(36)
            .y_label_area_size(56)
            .build_cartesian_2d(x0..x1, y0..y1)
            .map_err(|e| err(&e))?;
        let (xl, yl) = if data.phase {
            (xml_safe(&columns[1]), xml_safe(&columns[2]))
        } else {
            ("t".to_owned(), String::new())
        };
        chart.configure_mesh().x_desc(xl).y_desc(yl).draw().map_err(|e| err(&e))?;
        for (i, (name, points)) in names.into_iter().zip(series).enumerate() {
            let color = Palette99::pick(i).to_rgba();
            chart
                .draw_series(LineSeries::new(points, color.stroke_width(2)))
                .map_err(|e| err(&e))?
                .label(name)
                .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 18, y)], color.stroke_width(2)));
        }
        chart
            .configure_series_labels()
            .background_style(WHITE.mix(0.8))
            .border_style(BLACK)
            .draw()
            .map_err(|e| err(&e))?;
        root.present().map_err(|e| err(&e))?;
    }
    Ok(text)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Many more rows than intervals: the kept points are bounded, and the extremes of a
    /// spike one row wide survive.
    #[test]
    fn decimation_keeps_the_extremes_in_bounded_memory() {
        let mut data = PlotData::new(2, false, (0.0, 1.0)).unwrap();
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
        let mut data = PlotData::new(2, false, (0.0, 10.0)).unwrap();
        for k in 0..=200 {
            data.row(&[k as f64 * 0.05, k as f64, 0.0]).unwrap();
        }
        let series = data.series();
        assert_eq!(series[0].len(), 201);
        assert!(series[0].iter().enumerate().all(|(k, p)| *p == (k as f64 * 0.05, k as f64)));
    }
}
