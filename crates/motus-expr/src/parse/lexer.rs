//! The lexer: source text to tokens with byte spans.
//!
//! Lexical errors (a stray character, a malformed number) are recorded and replaced by a token
//! the parser steps over without reporting anything more, so that one typo gives one error.

use num_bigint::BigInt;
use num_rational::BigRational;
use num_traits::Zero;

use super::parser::MAX_ERRORS;
use super::{NumberProblem, ParseError, ParseErrorKind, Span};

/// Most digits a decimal number may have (before and after the point together). Far more than
/// any model needs, but the printer writes exact constants in full, and what it writes must
/// read back; the bound keeps the conversion (quadratic in the length) fast.
pub(crate) const MAX_DIGITS: usize = 100_000;
/// Largest magnitude of the decimal exponent of a number (`1e100000`).
pub(crate) const MAX_EXPONENT: u32 = 100_000;
/// Most primes after a name (the derivative order is a `u8`).
pub(crate) const MAX_PRIMES: usize = u8::MAX as usize;
/// Longest number text quoted in a message.
const MAX_QUOTED: usize = 32;

#[derive(Clone, Debug, PartialEq)]
pub(crate) enum Tok {
    Num(BigRational),
    /// A name; `name_end` is where the primes start.
    Ident {
        name_end: usize,
        primes: u8,
    },
    Plus,
    Minus,
    Star,
    /// `**`, which is not an operator; reported, and read as `^`.
    StarStar,
    Slash,
    Caret,
    LParen,
    RParen,
    Comma,
    /// Comparisons, only in the condition of `if`: `<`, `<=`, `>`, `>=`.
    Less,
    LessEq,
    Greater,
    GreaterEq,
    /// Something that stands where an operand does but was already reported (a bad number).
    BadAtom,
    /// A character that is not part of the language, already reported.
    Bad,
    Eof,
}

#[derive(Clone, Debug)]
pub(crate) struct Token {
    pub tok: Tok,
    pub span: Span,
}

/// Split `src` into tokens, ending with [`Tok::Eof`] (whose span is empty, at the end).
pub(crate) fn lex(src: &str, errors: &mut Vec<ParseError>) -> Vec<Token> {
    let bytes = src.as_bytes();
    let mut toks = Vec::new();
    let mut i = 0;
    while i < bytes.len() {
        let b = bytes[i];
        let start = i;
        if b == b'*' && bytes.get(i + 1) == Some(&b'*') {
            i += 2;
            toks.push(Token { tok: Tok::StarStar, span: Span::new(start, i) });
            continue;
        }
        if matches!(b, b'<' | b'>') {
            let or_equal = bytes.get(i + 1) == Some(&b'=');
            i += 1 + usize::from(or_equal);
            let tok = match (b, or_equal) {
                (b'<', false) => Tok::Less,
                (b'<', true) => Tok::LessEq,
                (_, false) => Tok::Greater,
                (_, true) => Tok::GreaterEq,
            };
            toks.push(Token { tok, span: Span::new(start, i) });
            continue;
        }
        let single = match b {
            b'+' => Some(Tok::Plus),
            b'-' => Some(Tok::Minus),
            b'*' => Some(Tok::Star),
            b'/' => Some(Tok::Slash),
            b'^' => Some(Tok::Caret),
            b'(' => Some(Tok::LParen),
            b')' => Some(Tok::RParen),
            b',' => Some(Tok::Comma),
            _ => None,
        };
        if let Some(tok) = single {
            i += 1;
            toks.push(Token { tok, span: Span::new(start, i) });
            continue;
        }
        if b.is_ascii_digit() || (b == b'.' && bytes.get(i + 1).is_some_and(u8::is_ascii_digit)) {
            let (end, tok) = lex_number(src, start, errors);
            i = end;
            toks.push(Token { tok, span: Span::new(start, end) });
            continue;
        }
        if b.is_ascii_alphabetic() || b == b'_' {
            while i < bytes.len() && (bytes[i].is_ascii_alphanumeric() || bytes[i] == b'_') {
                i += 1;
            }
            let name_end = i;
            while i < bytes.len() && bytes[i] == b'\'' {
                i += 1;
            }
            let span = Span::new(start, i);
            let primes = i - name_end;
            let tok = if primes > MAX_PRIMES {
                record(errors, ParseErrorKind::TooManyPrimes { count: primes }, span);
                Tok::BadAtom
            } else {
                Tok::Ident { name_end, primes: primes as u8 }
            };
            toks.push(Token { tok, span });
            continue;
        }
        // Whitespace, or a character that is not part of the language.
        let ch = src[i..].chars().next().expect("i is on a char boundary");
        i += ch.len_utf8();
        if ch.is_whitespace() {
            continue;
        }
        let span = Span::new(start, i);
        record(errors, ParseErrorKind::UnexpectedChar { ch }, span);
        toks.push(Token { tok: Tok::Bad, span });
    }
    toks.push(Token { tok: Tok::Eof, span: Span::new(src.len(), src.len()) });
    toks
}

/// Lex the number starting at `start`: `digits [. digits] [(e|E) [+|-] digits]`, where either
/// side of the point may be empty (not both). Anything glued to it that could continue a word
/// (`2x`, `3..4`, `1e`) makes the whole run one invalid number, reported once.
fn lex_number(src: &str, start: usize, errors: &mut Vec<ParseError>) -> (usize, Tok) {
    let bytes = src.as_bytes();
    let digits_from = |mut i: usize| {
        while i < bytes.len() && bytes[i].is_ascii_digit() {
            i += 1;
        }
        i
    };
    let int_end = digits_from(start);
    let (frac_start, frac_end) = if bytes.get(int_end) == Some(&b'.') {
        (int_end + 1, digits_from(int_end + 1))
    } else {
        (int_end, int_end)
    };
    let mut end = frac_end;
    let mut exponent: Option<(bool, &str)> = None;
    if matches!(bytes.get(end), Some(b'e' | b'E')) {
        let mut j = end + 1;
        let negative = bytes.get(j) == Some(&b'-');
        if matches!(bytes.get(j), Some(b'+' | b'-')) {
            j += 1;
        }
        if bytes.get(j).is_some_and(u8::is_ascii_digit) {
            let digits_end = digits_from(j);
            exponent = Some((negative, &src[j..digits_end]));
            end = digits_end;
        }
    }
    let number_end = end;
    while end < bytes.len()
        && (bytes[end].is_ascii_alphanumeric() || matches!(bytes[end], b'_' | b'.' | b'\''))
    {
        end += 1;
    }
    let span = Span::new(start, end);
    let text = quote(&src[start..end]);
    let mut fail = |problem| {
        record(errors, ParseErrorKind::InvalidNumber { text: text.clone(), problem }, span);
        (end, Tok::BadAtom)
    };
    if end > number_end {
        let glued = bytes[number_end];
        return if glued.is_ascii_alphabetic() || glued == b'_' {
            fail(NumberProblem::MissingOperator { number_len: number_end - start })
        } else {
            fail(NumberProblem::Malformed)
        };
    }
    let int_digits = &src[start..int_end];
    let frac_digits = &src[frac_start..frac_end];
    if int_digits.len() + frac_digits.len() > MAX_DIGITS {
        return fail(NumberProblem::TooManyDigits);
    }
    let mut exp: i64 = 0;
    if let Some((negative, digits)) = exponent {
        let digits = digits.trim_start_matches('0');
        match digits.parse::<u32>() {
            Ok(v) if v <= MAX_EXPONENT => exp = if negative { -i64::from(v) } else { i64::from(v) },
            Err(_) if digits.is_empty() => {}
            _ => return fail(NumberProblem::ExponentTooLarge),
        }
    }
    let mut mantissa = String::with_capacity(int_digits.len() + frac_digits.len());
    mantissa.push_str(int_digits);
    mantissa.push_str(frac_digits);
    let mantissa: BigInt =
        if mantissa.is_empty() { BigInt::zero() } else { mantissa.parse().expect("ASCII digits") };
    // Bounded by MAX_DIGITS + MAX_EXPONENT in magnitude.
    let scale = exp - frac_digits.len() as i64;
    let ten_pow = num_traits::pow::Pow::pow(BigInt::from(10u32), scale.unsigned_abs());
    let value = if scale >= 0 {
        BigRational::from_integer(mantissa * ten_pow)
    } else {
        BigRational::new(mantissa, ten_pow)
    };
    (end, Tok::Num(value))
}

/// Record an error, unless there are already as many as are ever reported.
fn record(errors: &mut Vec<ParseError>, kind: ParseErrorKind, span: Span) {
    if errors.len() < MAX_ERRORS {
        errors.push(ParseError { kind, span });
    }
}

/// `text`, cut to at most [`MAX_QUOTED`] characters (with `…`) for quoting in a message.
pub(crate) fn quote(text: &str) -> String {
    match text.char_indices().nth(MAX_QUOTED) {
        None => text.to_owned(),
        Some((cut, _)) => format!("{}…", &text[..cut]),
    }
}
