//! The last line of defence between motus and the terminal: a writer around stdout and
//! stderr that lets through printable text, newlines, tabs and CR LF line ends, and writes
//! every other control character (C0, DEL, C1 as UTF-8) as `\uXXXX`, the escape of
//! [`motus_expr::print::escape::visible`]. motus itself writes no escape sequences (ariadne
//! is configured without colour, clap's messages are rendered as plain text), so nothing of
//! ours is lost; whatever a model smuggles into a name, a diagnostic's source line or an
//! error message reaches the terminal as text. The escape is valid inside a JSON string,
//! where serde leaves DEL and C1 raw, so JSON on stdout stays JSON.

use std::io::{self, Write};

/// What the filter may still need to see before it can decide about a byte it holds.
#[derive(Clone, Copy, PartialEq, Eq)]
enum Pending {
    None,
    /// A CR: fine before a LF, escaped otherwise.
    Cr,
    /// The lead byte 0xC2 of a two-byte UTF-8 character: C1 if 0x80..=0x9F follows.
    C2,
}

pub struct TerminalSafe<'w> {
    inner: &'w mut dyn Write,
    pending: Pending,
}

impl<'w> TerminalSafe<'w> {
    pub fn new(inner: &'w mut dyn Write) -> TerminalSafe<'w> {
        TerminalSafe { inner, pending: Pending::None }
    }

    /// Write what is held back (a CR or 0xC2 at the very end of the output) and flush.
    pub fn finish(&mut self) -> io::Result<()> {
        match std::mem::replace(&mut self.pending, Pending::None) {
            Pending::None => {}
            Pending::Cr => self.inner.write_all(b"\\u000d")?,
            Pending::C2 => self.inner.write_all(&[0xC2])?,
        }
        self.inner.flush()
    }

    fn escape(&mut self, code: u32) -> io::Result<()> {
        write!(self.inner, "\\u{code:04x}")
    }
}

/// Bytes that need a look: C0 but tab and newline, DEL, and 0xC2 (which leads a C1).
fn needs_look(b: u8) -> bool {
    (b < 0x20 && b != b'\t' && b != b'\n') || b == 0x7f || b == 0xC2
}

impl Write for TerminalSafe<'_> {
    fn write(&mut self, buf: &[u8]) -> io::Result<usize> {
        let mut rest = buf;
        // settle what the previous write left undecided
        if let Some(&first) = rest.first() {
            match std::mem::replace(&mut self.pending, Pending::None) {
                Pending::None => {}
                Pending::Cr if first == b'\n' => self.inner.write_all(b"\r")?,
                Pending::Cr => self.escape(0x0d)?,
                Pending::C2 if (0x80..=0x9f).contains(&first) => {
                    self.escape(u32::from(first))?;
                    rest = &rest[1..];
                }
                Pending::C2 => self.inner.write_all(&[0xC2])?,
            }
        }
        while !rest.is_empty() {
            let clean = rest.iter().position(|&b| needs_look(b)).unwrap_or(rest.len());
            self.inner.write_all(&rest[..clean])?;
            rest = &rest[clean..];
            let Some(&b) = rest.first() else { break };
            let next = rest.get(1).copied();
            match (b, next) {
                (b'\r', Some(b'\n')) => {
                    self.inner.write_all(b"\r\n")?;
                    rest = &rest[2..];
                }
                (b'\r', None) => {
                    self.pending = Pending::Cr;
                    rest = &rest[1..];
                }
                (0xC2, Some(c)) if (0x80..=0x9f).contains(&c) => {
                    self.escape(u32::from(c))?;
                    rest = &rest[2..];
                }
                (0xC2, Some(_)) => {
                    self.inner.write_all(&[0xC2])?;
                    rest = &rest[1..];
                }
                (0xC2, None) => {
                    self.pending = Pending::C2;
                    rest = &rest[1..];
                }
                (b, _) => {
                    self.escape(u32::from(b))?;
                    rest = &rest[1..];
                }
            }
        }
        Ok(buf.len())
    }

    /// Flushes what is decided; a held CR or 0xC2 waits for the next byte or [`finish`].
    fn flush(&mut self) -> io::Result<()> {
        self.inner.flush()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn filtered(chunks: &[&[u8]]) -> String {
        let mut out = Vec::new();
        let mut w = TerminalSafe::new(&mut out);
        for c in chunks {
            w.write_all(c).unwrap();
        }
        w.finish().unwrap();
        String::from_utf8(out).unwrap()
    }

    #[test]
    fn text_newlines_tabs_and_crlf_pass() {
        let text = "model: φ – pendulum\n\tx = 1\r\n";
        assert_eq!(filtered(&[text.as_bytes()]), text);
    }

    #[test]
    fn controls_are_escaped_even_split_across_writes() {
        let s = "a\u{1b}[2J\u{7}\u{7f}\u{9b}31m\rb\u{85}é";
        let want = r"a\u001b[2J\u0007\u007f\u009b31m\u000db\u0085é";
        assert_eq!(filtered(&[s.as_bytes()]), want);
        // every split point, including inside CR LF and the two bytes of a C1
        let bytes = s.as_bytes();
        for k in 0..=bytes.len() {
            assert_eq!(filtered(&[&bytes[..k], &bytes[k..]]), want, "split at {k}");
        }
        let crlf = b"x\r\ny\r";
        for k in 0..=crlf.len() {
            assert_eq!(filtered(&[&crlf[..k], &crlf[k..]]), "x\r\ny\\u000d", "split at {k}");
        }
    }
}
