//! The progress indicator of a long `simulate` run: a bar of the simulated time on standard
//! error, shown once a run has taken [`SHOW_AFTER`], only when standard error is a terminal
//! and `--quiet` is not given (a piped or redirected standard error gets nothing, so scripts
//! and the tests that read it see only the notes). Cleared when the run ends.

use indicatif::{ProgressBar, ProgressDrawTarget, ProgressStyle};
use std::io::IsTerminal;
use std::time::{Duration, Instant};

/// A run shorter than this shows no indicator.
pub(crate) const SHOW_AFTER: Duration = Duration::from_secs(1);

/// Rows between two looks at the clock (and updates of the bar), at most: rows cost tens of
/// nanoseconds, so a look per row would be a visible share of a fast run. A row a thousandth
/// of the span or more after the last look is looked at anyway (a coarse grid of slow steps).
const ROWS_PER_LOOK: u32 = 256;

pub(crate) struct Progress {
    /// `None`: never shown (not a terminal, or --quiet).
    started: Option<Instant>,
    t0: f64,
    span: f64,
    rows: u32,
    /// The time of the row last looked at.
    looked: f64,
    bar: Option<ProgressBar>,
}

impl Progress {
    /// The indicator of a run over `[t0, t_end]`, silent when `quiet` or when standard error
    /// is not a terminal.
    pub(crate) fn new(t0: f64, t_end: f64, quiet: bool) -> Self {
        let shown = !quiet && std::io::stderr().is_terminal();
        Self { started: shown.then(Instant::now), t0, span: t_end - t0, rows: 0, looked: t0, bar: None }
    }

    /// A row at time `t` was computed.
    pub(crate) fn at(&mut self, t: f64) {
        let Some(started) = self.started else { return };
        self.rows += 1;
        if self.rows < ROWS_PER_LOOK && t - self.looked < 1e-3 * self.span {
            return;
        }
        (self.rows, self.looked) = (0, t);
        // thousandths of the simulated span
        let position = (((t - self.t0) / self.span).clamp(0.0, 1.0) * 1000.0) as u64;
        match &self.bar {
            Some(bar) => bar.set_position(position),
            None if started.elapsed() >= SHOW_AFTER => {
                let bar = ProgressBar::with_draw_target(Some(1000), ProgressDrawTarget::stderr());
                if let Ok(style) = ProgressStyle::with_template("{bar:40} t = {msg} ({elapsed}, {eta} left)")
                {
                    bar.set_style(style);
                }
                bar.set_position(position);
                self.bar = Some(bar);
            }
            None => {}
        }
        if let Some(bar) = &self.bar {
            bar.set_message(format!("{t:.4}"));
        }
    }

    /// The run ended: the bar is cleared (the notes follow on a clean line).
    pub(crate) fn finish(&mut self) {
        if let Some(bar) = self.bar.take() {
            bar.finish_and_clear();
        }
    }
}
