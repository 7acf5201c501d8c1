//! "Did you mean" suggestions: the known name nearest to a misspelt one (used by the
//! parser for function names and by the model reader for keys and symbols).

/// Optimal-string-alignment distance: insertions, deletions, substitutions and swaps of
/// neighbours each cost one.
pub fn distance(a: &str, b: &str) -> usize {
    let a: Vec<char> = a.chars().collect();
    let b: Vec<char> = b.chars().collect();
    let mut d = vec![vec![0usize; b.len() + 1]; a.len() + 1];
    for (i, row) in d.iter_mut().enumerate() {
        row[0] = i;
    }
    for (j, cell) in d[0].iter_mut().enumerate() {
        *cell = j;
    }
    for i in 1..=a.len() {
        for j in 1..=b.len() {
            let cost = usize::from(a[i - 1] != b[j - 1]);
            let mut best = (d[i - 1][j] + 1).min(d[i][j - 1] + 1).min(d[i - 1][j - 1] + cost);
            if i > 1 && j > 1 && a[i - 1] == b[j - 2] && a[i - 2] == b[j - 1] {
                best = best.min(d[i - 2][j - 2] + 1);
            }
            d[i][j] = best;
        }
    }
    d[a.len()][b.len()]
}

/// The candidate nearest to `name`, if it is within a third of the name's length in edits
/// (at least one); the first of equally near ones.
pub fn nearest<I, S>(name: &str, candidates: I) -> Option<S>
where
    I: IntoIterator<Item = S>,
    S: AsRef<str>,
{
    within(name, candidates, (name.chars().count() / 3).max(1))
}

/// The candidate nearest to `name` among a few known keys: within half the name's length
/// (at least two edits), as a key is a longer word from a short list.
pub fn nearest_key<I, S>(name: &str, candidates: I) -> Option<S>
where
    I: IntoIterator<Item = S>,
    S: AsRef<str>,
{
    within(name, candidates, (name.chars().count() / 2).max(2))
}

fn within<I, S>(name: &str, candidates: I, allowed: usize) -> Option<S>
where
    I: IntoIterator<Item = S>,
    S: AsRef<str>,
{
    if name.len() > 64 {
        return None;
    }
    let mut best: Option<(usize, S)> = None;
    for c in candidates {
        let d = distance(name, c.as_ref());
        if d <= allowed && best.as_ref().is_none_or(|(bd, _)| d < *bd) {
            best = Some((d, c));
        }
    }
    best.map(|(_, c)| c)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn nearest_names() {
        assert_eq!(nearest_key("forse", ["forces", "frame"]), Some("forces"));
        assert_eq!(nearest("gg", ["g", "m"]), Some("g"));
        assert_eq!(nearest("cylindrical", ["cartesian", "cylindrical"]), Some("cylindrical"));
        assert_eq!(nearest("xyz", ["forces", "frame"]), None);
        assert_eq!(distance("atna", "atan"), 1);
    }
}
