//! Escaping of text that comes from a model (names, sources, file names, force names, units)
//! at the boundaries where it leaves motus: the terminal, comments in generated C and Rust,
//! LaTeX. Expressions never need it (the printers only write what the parser reads, and
//! symbols made by the parser are ASCII identifiers); free text does.
//!
//! The rules:
//!
//! - [`visible`] (terminal and diagnostics): every *hidden* character ([`is_hidden`]: control
//!   characters C0, DEL and C1 (so ESC, BEL, CSI, NEL, also newline, tab and CR), the line and
//!   paragraph separators U+2028/U+2029, and the bidirectional controls that reorder what is
//!   shown) is written `\uXXXX` (four hex digits, lower case: `\u001b`, `\u009b`, `\u202e`),
//!   the form JSON reads too, so a string escaped inside JSON output stays valid JSON.
//! - [`code_comment`] (C and Rust, `//` and `/* */`): [`visible`], and also `*/` as `*\/` and
//!   `/*` as `/\*` (C ends a block comment, Rust nests them), `??` as `?\?` (no trigraph such
//!   as `??/`, a backslash), and a backslash at the end as `\u005c` (in C a backslash before
//!   the newline continues a `//` comment on the next line).
//! - [`latex_text`] (text in a LaTeX document): [`visible`], then the ten special characters
//!   `\ { } $ & # ^ _ % ~` as `\textbackslash{}`, `\{`, `\}`, `\$`, `\&`, `\#`,
//!   `\textasciicircum{}`, `\_`, `\%`, `\textasciitilde{}`, and `< > |` as `\textless{}`,
//!   `\textgreater{}`, `\textbar{}` (which the default font has no glyph for): no model text
//!   can start a control sequence (`\input`, `\write18`), group, comment or line.
//!
//! A literal backslash is kept as it is by [`visible`], so `\u001b` written in a model reads
//! the same as an escaped ESC: the escaping is for safety and reading, not a reversible
//! encoding.

use std::borrow::Cow;
use std::fmt::Write as _;

/// A character a terminal, editor or compiler may act on or hide rather than show: control
/// characters (C0 with newline, tab and CR, DEL, C1), U+2028 and U+2029 (line breaks to
/// some tools), and the bidirectional controls (U+061C, U+200E, U+200F, U+202A–U+202E,
/// U+2066–U+2069: they reorder what a reader sees, as in "Trojan Source").
pub fn is_hidden(c: char) -> bool {
    c.is_control()
        || matches!(c, '\u{2028}' | '\u{2029}' | '\u{061c}' | '\u{200e}' | '\u{200f}')
        || ('\u{202a}'..='\u{202e}').contains(&c)
        || ('\u{2066}'..='\u{2069}').contains(&c)
}

/// `s` with every [hidden](is_hidden) character written `\uXXXX`; borrowed when there is
/// none.
pub fn visible(s: &str) -> Cow<'_, str> {
    if !s.chars().any(is_hidden) {
        return Cow::Borrowed(s);
    }
    let mut out = String::with_capacity(s.len() + 8);
    for c in s.chars() {
        push_visible(&mut out, c);
    }
    Cow::Owned(out)
}

fn push_visible(out: &mut String, c: char) {
    if is_hidden(c) {
        let _ = write!(out, "\\u{:04x}", c as u32);
    } else {
        out.push(c);
    }
}

/// `s` made safe inside a `//` or `/* */` comment of C or Rust (see the module
/// documentation): it cannot end the comment, continue it on the next line, or hide text.
pub fn code_comment(s: &str) -> String {
    let mut out = String::with_capacity(s.len() + 8);
    let mut chars = s.chars().peekable();
    while let Some(c) = chars.next() {
        let next = chars.peek().copied();
        match (c, next) {
            ('*', Some('/')) => out.push_str("*\\"),
            ('/', Some('*')) => out.push_str("/\\"),
            ('?', Some('?')) => out.push_str("?\\"),
            ('\\', None) => out.push_str("\\u005c"),
            _ => push_visible(&mut out, c),
        }
    }
    out
}

/// `s` as LaTeX text (see the module documentation): its characters typeset as themselves,
/// hidden ones as their `\uXXXX` escapes; no command, group or comment can come from `s`.
pub fn latex_text(s: &str) -> String {
    let mut out = String::with_capacity(s.len() + 8);
    for c in visible(s).chars() {
        match c {
            '\\' => out.push_str("\\textbackslash{}"),
            '{' | '}' | '$' | '&' | '#' | '_' | '%' => {
                out.push('\\');
                out.push(c);
            }
            '^' => out.push_str("\\textasciicircum{}"),
            '~' => out.push_str("\\textasciitilde{}"),
            '<' => out.push_str("\\textless{}"),
            '>' => out.push_str("\\textgreater{}"),
            '|' => out.push_str("\\textbar{}"),
            _ => out.push(c),
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn visible_escapes_hidden_characters_only() {
        assert!(matches!(visible("plain (6.4) φ"), Cow::Borrowed(_)));
        assert_eq!(
            visible("a\nb\tc\r\u{1b}[2J\u{7}\u{7f}\u{9b}\u{85}"),
            r"a\u000ab\u0009c\u000d\u001b[2J\u0007\u007f\u009b\u0085"
        );
        assert_eq!(visible("x\u{2028}y\u{2029}\u{202e}z\u{2066}"), r"x\u2028y\u2029\u202ez\u2066");
    }

    #[test]
    fn comments_cannot_be_closed_continued_or_split() {
        assert_eq!(code_comment("a */ b /* c"), r"a *\/ b /\* c");
        assert_eq!(code_comment("a ??/"), r"a ?\?/");
        assert_eq!(code_comment("???"), r"?\?\?");
        assert_eq!(code_comment(r"C:\dir\"), r"C:\dir\u005c");
        assert_eq!(code_comment("x\n__attribute__"), r"x\u000a__attribute__");
        assert_eq!(code_comment("**/"), r"**\/");
    }

    #[test]
    fn latex_specials_become_text() {
        assert_eq!(
            latex_text(r"\input{x} $&#^_%~ <|>"),
            r"\textbackslash{}input\{x\} \$\&\#\textasciicircum{}\_\%\textasciitilde{} \textless{}\textbar{}\textgreater{}"
        );
        assert_eq!(latex_text("a\n\\write18"), r"a\textbackslash{}u000a\textbackslash{}write18");
    }
}
