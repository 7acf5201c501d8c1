//! The axes of a sweep as written on the command line: `--grid "name=a:b:n"` (n values from a
//! to b, both included), `--grid "name=v1,v2,…"`, `--random "name=a:b:N"` (N uniform draws in
//! [a, b)). A mistake is a [`SpecError`] pointing at its column in the text.

use std::fmt;

/// One grid axis: a parameter or initial value and the values it takes, in order.
#[derive(Clone, Debug, PartialEq)]
pub struct Grid {
    pub name: String,
    pub values: Vec<f64>,
}

/// Uniform draws of a parameter or initial value in `[low, high)`, `count` of them.
#[derive(Clone, Debug, PartialEq)]
pub struct Random {
    pub name: String,
    pub low: f64,
    pub high: f64,
    pub count: usize,
    /// Where the count is written in the text (for the message when counts disagree).
    pub(crate) count_at: (String, usize),
}

/// A mistake in an axis' text: the text, the byte column (0-based) it starts at, what is wrong.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct SpecError {
    /// `--grid` or `--random`.
    pub flag: &'static str,
    pub text: String,
    pub column: usize,
    pub message: String,
}

impl fmt::Display for SpecError {
    /// `--grid phi=0.1:x:3: column 9: ...`, then the text with a caret under the column.
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let caret = " ".repeat(self.text[..self.column.min(self.text.len())].chars().count());
        write!(
            f,
            "{} {}: column {}: {}\n  {}\n  {caret}^",
            self.flag,
            self.text,
            self.column + 1,
            self.message,
            self.text
        )
    }
}

impl std::error::Error for SpecError {}

/// The pieces of `text` split at `sep`, each with its byte offset.
fn pieces(text: &str, start: usize, sep: char) -> Vec<(usize, &str)> {
    let mut out = Vec::new();
    let mut at = start;
    for piece in text.split(sep) {
        out.push((at, piece));
        at += piece.len() + sep.len_utf8();
    }
    out
}

struct Parser<'a> {
    flag: &'static str,
    text: &'a str,
}

impl Parser<'_> {
    fn error(&self, column: usize, message: impl Into<String>) -> SpecError {
        SpecError { flag: self.flag, text: self.text.to_owned(), column, message: message.into() }
    }

    /// `name=rest`: the name (trimmed, not empty) and where the rest starts.
    fn name(&self, example: &str) -> Result<(String, usize), SpecError> {
        let Some(eq) = self.text.find('=') else {
            return Err(self.error(0, format!("expected NAME=…, e.g. {} \"{example}\"", self.flag)));
        };
        let name = self.text[..eq].trim();
        if name.is_empty() {
            return Err(self.error(0, "no name before `=`"));
        }
        Ok((name.to_owned(), eq + 1))
    }

    fn number(&self, (at, piece): (usize, &str), what: &str) -> Result<f64, SpecError> {
        let trimmed = piece.trim();
        let column = at + piece.len() - piece.trim_start().len();
        if trimmed.is_empty() {
            return Err(self.error(column, format!("no {what}")));
        }
        match trimmed.parse::<f64>() {
            Ok(v) if v.is_finite() => Ok(v),
            _ => Err(self.error(column, format!("`{trimmed}` is not a finite number ({what})"))),
        }
    }

    fn count(&self, (at, piece): (usize, &str)) -> Result<usize, SpecError> {
        let trimmed = piece.trim();
        let column = at + piece.len() - piece.trim_start().len();
        match trimmed.parse::<usize>() {
            Ok(0) => Err(self.error(column, "the number of values must be at least 1")),
            Ok(n) => Ok(n),
            Err(_) => {
                Err(self
                    .error(column, format!("`{trimmed}` is not a positive integer (the number of values)")))
            }
        }
    }
}

impl Grid {
    /// `name=a:b:n` (n values evenly spaced from a to b, both included; n = 1 is a alone) or
    /// `name=v1,v2,…`.
    ///
    /// ```
    /// use motus::sweep::Grid;
    /// assert_eq!(Grid::parse("l=1,2,4")?.values, [1.0, 2.0, 4.0]);
    /// assert_eq!(Grid::parse("phi=0:1:5")?.values, [0.0, 0.25, 0.5, 0.75, 1.0]);
    /// let e = Grid::parse("phi=0:x:5").unwrap_err();
    /// assert_eq!(e.column, 6);
    /// # Ok::<(), motus::sweep::SpecError>(())
    /// ```
    pub fn parse(text: &str) -> Result<Grid, SpecError> {
        let p = Parser { flag: "--grid", text };
        let (name, start) = p.name("phi=0.1:3.0:30")?;
        let rest = &text[start..];
        let values = if rest.contains(':') {
            let parts = pieces(rest, start, ':');
            if parts.len() != 3 {
                return Err(p.error(start, "expected FROM:TO:COUNT (e.g. 0.1:3.0:30) or a list V1,V2,…"));
            }
            let (a, b) = (p.number(parts[0], "the first value")?, p.number(parts[1], "the last value")?);
            let n = p.count(parts[2])?;
            linspace(a, b, n)
        } else {
            pieces(rest, start, ',')
                .into_iter()
                .map(|piece| p.number(piece, "a value"))
                .collect::<Result<_, _>>()?
        };
        Ok(Grid { name, values })
    }

    /// `n` values from `a` to `b`, both included.
    pub fn linspace(name: impl Into<String>, a: f64, b: f64, n: usize) -> Grid {
        Grid { name: name.into(), values: linspace(a, b, n) }
    }
}

/// `a + (b - a) * i / (n - 1)` for `i` in `0..n`; the last is `b` exactly.
fn linspace(a: f64, b: f64, n: usize) -> Vec<f64> {
    if n == 1 {
        return vec![a];
    }
    (0..n).map(|i| if i + 1 == n { b } else { a + (b - a) * (i as f64) / ((n - 1) as f64) }).collect()
}

impl Random {
    /// `name=a:b:N`: N draws, uniform in `[a, b)`.
    ///
    /// ```
    /// let r = motus::sweep::Random::parse("c=0.1:1:1000")?;
    /// assert_eq!((r.low, r.high, r.count), (0.1, 1.0, 1000));
    /// # Ok::<(), motus::sweep::SpecError>(())
    /// ```
    pub fn parse(text: &str) -> Result<Random, SpecError> {
        let p = Parser { flag: "--random", text };
        let (name, start) = p.name("c=0.1:1:1000")?;
        let parts = pieces(&text[start..], start, ':');
        if parts.len() != 3 {
            return Err(p.error(start, "expected LOW:HIGH:COUNT (e.g. 0.1:1:1000)"));
        }
        let (low, high) = (p.number(parts[0], "the low end")?, p.number(parts[1], "the high end")?);
        if high < low {
            return Err(p.error(parts[1].0, format!("the high end {high} is below the low end {low}")));
        }
        let count = p.count(parts[2])?;
        Ok(Random { name, low, high, count, count_at: (text.to_owned(), parts[2].0) })
    }

    /// `count` draws of `name`, uniform in `[low, high)`.
    pub fn new(name: impl Into<String>, low: f64, high: f64, count: usize) -> Random {
        Random { name: name.into(), low, high, count, count_at: (String::new(), 0) }
    }

    /// The error for a count that differs from the first `--random`'s.
    pub(crate) fn count_mismatch(&self, first: usize) -> SpecError {
        let (text, column) = self.count_at.clone();
        SpecError {
            flag: "--random",
            text,
            column,
            message: format!(
                "{} draws, but the first --random has {first}: every --random draws the same number of samples \
                 (one value of each per sample)",
                self.count
            ),
        }
    }
}
