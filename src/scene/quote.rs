//! Text from a link, a preset or a file, made safe to quote in a message:
//! the one helper every such message goes through.
//!
//! A link is a URL fragment from someone else, and a file's names and keys
//! are anyone's, so their text may hold terminal escapes (ESC `[2J` clears
//! the screen, an OSC sets the window's title, BEL rings) or bidi controls
//! that reorder what the terminal shows, and it may be any length. Quoted,
//! each of those characters is written as `\u{…}`, and a long text is cut
//! on a character boundary, saying how long it was.

use std::fmt::{self, Write as _};

/// Longest value quoted whole, in characters as written (escapes count
/// whole): a link's key or value, a preset's. A longer one is cut.
pub const MAX_VALUE_CHARS: usize = 80;

/// Longest message or path quoted whole, in characters as written: a
/// parser's or the loader's message, which itself quotes values. The
/// longest phong-lab writes is about 250 (the preset parser's list of
/// fields), so only a value's own length takes one past this.
pub const MAX_MESSAGE_CHARS: usize = 500;

/// Whether `c` is written escaped: the control characters (C0 with ESC,
/// BEL, CR and LF, DEL, and C1 with CSI), and the bidi marks, embeddings,
/// overrides and isolates, which reorder the text around them on screen.
fn needs_escape(c: char) -> bool {
    c.is_control()
        || matches!(
            c,
            '\u{061c}' | '\u{200e}' | '\u{200f}' | '\u{202a}'..='\u{202e}' | '\u{2066}'..='\u{2069}'
        )
}

/// `s` with each character `needs_escape` names written as `\u{…}`, cut
/// before the first character that would take it past `max_chars`
/// characters (an escape is never split); a cut text ends in
/// "… (N bytes in all)".
pub fn quote_within(s: &str, max_chars: usize) -> String {
    let mut out = String::with_capacity(s.len().min(max_chars));
    let mut used = 0;
    for c in s.chars() {
        let escaped = needs_escape(c);
        let width = if escaped { c.escape_unicode().len() } else { 1 };
        if used + width > max_chars {
            let _ = write!(out, "… ({} bytes in all)", s.len());
            return out;
        }
        if escaped {
            out.extend(c.escape_unicode());
        } else {
            out.push(c);
        }
        used += width;
    }
    out
}

/// A value, quoted: escaped and cut at [`MAX_VALUE_CHARS`].
pub fn quote(s: &str) -> String {
    quote_within(s, MAX_VALUE_CHARS)
}

/// A message or a path, quoted: escaped and cut at [`MAX_MESSAGE_CHARS`].
/// The loader's errors write their file and reason through this.
pub fn printable(s: &str) -> String {
    quote_within(s, MAX_MESSAGE_CHARS)
}

/// Text quoted when it was made: what an error holds wherever it shows a
/// user's or a file's text, so that no message can print one raw.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Quoted(String);

impl Quoted {
    /// `s`, quoted at [`MAX_VALUE_CHARS`].
    pub fn new(s: &str) -> Self {
        Quoted(quote(s))
    }

    /// `s`, quoted at `max_chars`.
    pub fn within(s: &str, max_chars: usize) -> Self {
        Quoted(quote_within(s, max_chars))
    }

    /// The quoted text.
    pub fn as_str(&self) -> &str {
        &self.0
    }
}

impl From<&str> for Quoted {
    fn from(s: &str) -> Self {
        Quoted::new(s)
    }
}

impl fmt::Display for Quoted {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(&self.0)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn terminal_escapes_are_written_out() {
        // The link: clear screen, an OSC title-set, BEL.
        let q = quote("\u{1b}[2J\u{1b}]0;owned\u{7}");
        assert_eq!(q, "\\u{1b}[2J\\u{1b}]0;owned\\u{7}");
        for c in [
            '\r', '\n', '\t', '\0', '\u{7f}', '\u{9b}', '\u{202e}', '\u{2066}',
        ] {
            let q = quote(&format!("a{c}b"));
            assert!(q.starts_with("a\\u{") && q.ends_with("}b"), "{c:?}: {q}");
        }
    }

    #[test]
    fn ordinary_text_is_left_alone() {
        for s in [
            "sphere:64",
            "0.1,0.2,0.3",
            "flat, gouraud or phong",
            "héllo 日本 ✓",
            "",
        ] {
            assert_eq!(quote(s), s);
        }
        // Exactly at the limit: not cut.
        let at = "a".repeat(MAX_VALUE_CHARS);
        assert_eq!(quote(&at), at);
    }

    #[test]
    fn a_long_value_is_cut_and_says_how_long_it_was() {
        let q = quote(&"a".repeat(100_000));
        assert_eq!(
            q,
            format!("{}… (100000 bytes in all)", "a".repeat(MAX_VALUE_CHARS))
        );
        // Cut on a character boundary: 80 of the two-byte 'é'.
        let q = quote(&"é".repeat(100));
        assert_eq!(q, format!("{}… (200 bytes in all)", "é".repeat(80)));
    }

    #[test]
    fn an_escape_is_never_split_by_the_cut() {
        // 79 letters, then ESC (6 characters escaped): it does not fit in 80.
        let s = format!("{}\u{1b}[2J", "a".repeat(79));
        let q = quote(&s);
        assert_eq!(q, format!("{}… (83 bytes in all)", "a".repeat(79)));
        assert!(!q.contains('\\') && !q.contains('\u{1b}'), "{q}");
    }

    #[test]
    fn quoted_holds_the_quoted_text() {
        let q = Quoted::from("x\u{1b}");
        assert_eq!(q.to_string(), "x\\u{1b}");
        assert_eq!(
            Quoted::within("abcdef", 3).as_str(),
            "abc… (6 bytes in all)"
        );
    }
}
