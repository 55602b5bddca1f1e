//! The WGSL text of a user's model, read as tokens: comments stripped, the
//! file's items renamed for splicing, module-level names listed, and what
//! naga accepts but the lab's shader can't hold refused (the user model's
//! validation uses them).

/// The prefix every item of a user's file gets in the spliced shader.
pub const PREFIX: &str = "user_";

/// A refusal: the line and column (1-based) where there is one, and why.
pub(crate) type Refusal = (Option<(u32, u32)>, String);

/// Identifier prefixes the lab keeps for itself, and names its shader
/// replaces or holds at module level.
const RESERVED_PREFIXES: &[&str] = &["user_", "lab_", "__"];
const RESERVED_WORDS: &[&str] = &["POINT_LIGHT_COUNT", "DIRECTIONAL_LIGHT_COUNT"];

/// Refuses what naga accepts but the lab's shader can't hold: directives
/// (`enable`, `requires`, `diagnostic` at module level), identifiers with a
/// reserved prefix or name, and lines the shader's preprocessor would read
/// (`#…`). Each by its line.
pub(crate) fn check_text(source: &str) -> Result<(), Refusal> {
    let code = without_comments(source);
    let line_of = |offset: usize| code[..offset].matches('\n').count() as u32 + 1;
    let (mut rest, mut offset, mut depth, mut prev) = (code.as_str(), 0usize, 0i32, ';');
    while !rest.is_empty() {
        let (tok, ident) = token(rest);
        if ident {
            let directive = ["enable", "requires", "diagnostic"].contains(&tok);
            if directive && depth == 0 && matches!(prev, ';' | '}') {
                return Err((
                    Some((line_of(offset), 1)),
                    format!("'{tok}' directive: a model may not change the shader's extensions"),
                ));
            }
            let reserved = RESERVED_PREFIXES.iter().any(|p| tok.starts_with(p))
                || RESERVED_WORDS.contains(&tok);
            if reserved {
                return Err((
                    Some((line_of(offset), 1)),
                    format!("'{tok}': names starting user_, lab_ or __ are the lab's own"),
                ));
            }
            prev = 'a';
        } else if let Some(c) = tok.chars().next().filter(|c| !c.is_whitespace()) {
            match c {
                '{' => depth += 1,
                '}' => depth -= 1,
                _ => {}
            }
            prev = c;
        }
        rest = &rest[tok.len()..];
        offset += tok.len();
    }
    if let Some(i) = code.lines().position(|l| l.trim_start().starts_with('#')) {
        return Err((Some((i as u32 + 1, 1)), "a line starting with '#'".into()));
    }
    Ok(())
}

/// Names declared at module level: the identifier after `fn`, `struct`,
/// `const`, `alias`, `override` or `var…` at brace depth 0.
pub(crate) fn declared(source: &str) -> Vec<String> {
    let code = without_comments(source);
    let (mut rest, mut depth, mut after_kw, mut in_var) = (code.as_str(), 0i32, false, 0i32);
    let mut out = Vec::new();
    while !rest.is_empty() {
        let (tok, ident) = token(rest);
        rest = &rest[tok.len()..];
        match (ident, tok) {
            (true, "fn" | "struct" | "const" | "alias" | "override") if depth == 0 => {
                after_kw = true
            }
            (true, "var") if depth == 0 => {
                after_kw = true;
                in_var = 1;
            }
            (true, _) if after_kw && in_var != 2 => {
                out.push(tok.to_string());
                after_kw = false;
                in_var = 0;
            }
            (false, "<") if in_var == 1 => in_var = 2,
            (false, ">") if in_var == 2 => in_var = 1,
            (false, "{") => depth += 1,
            (false, "}") => depth -= 1,
            _ => {}
        }
    }
    out
}

/// `text` without its comments (`//` to the end of the line, `/* */`
/// nested, as WGSL has them), each comment a space.
pub(crate) fn without_comments(text: &str) -> String {
    let mut out = String::with_capacity(text.len());
    let mut rest = text;
    let mut depth = 0usize;
    while let Some(c) = rest.chars().next() {
        if depth == 0 && rest.starts_with("//") {
            let end = rest.find('\n').unwrap_or(rest.len());
            out.push(' ');
            rest = &rest[end..];
        } else if rest.starts_with("/*") {
            depth += 1;
            rest = &rest[2..];
        } else if depth > 0 && rest.starts_with("*/") {
            depth -= 1;
            rest = &rest[2..];
            if depth == 0 {
                out.push(' ');
            }
        } else {
            if depth == 0 || c == '\n' {
                out.push(c);
            }
            rest = &rest[c.len_utf8()..];
        }
    }
    out
}

/// One token of WGSL text for renaming: an ASCII identifier, a number
/// (with its suffixes and exponent), or any other character.
fn token(rest: &str) -> (&str, bool) {
    let b = rest.as_bytes();
    let word = |i: usize| i < b.len() && (b[i].is_ascii_alphanumeric() || b[i] == b'_');
    if b[0].is_ascii_digit() || (b[0] == b'.' && b.len() > 1 && b[1].is_ascii_digit()) {
        // 1e-3, 0x1p4, 2u, 1.5h: letters, digits, dots and an exponent's sign.
        let mut i = 1;
        while i < b.len() {
            let sign =
                (b[i] == b'-' || b[i] == b'+') && matches!(b[i - 1], b'e' | b'E' | b'p' | b'P');
            if !(word(i) || b[i] == b'.' || sign) {
                break;
            }
            i += 1;
        }
        return (&rest[..i], false);
    }
    if b[0].is_ascii_alphabetic() || b[0] == b'_' {
        let mut i = 1;
        while word(i) {
            i += 1;
        }
        return (&rest[..i], true);
    }
    let n = rest.chars().next().map_or(1, char::len_utf8);
    (&rest[..n], false)
}

/// `text` (without comments) with every identifier naming one of `items`
/// prefixed, except after a `.` (a member) and in a struct's member
/// declarations.
pub(crate) fn rename(text: &str, items: &[String]) -> String {
    let text = without_comments(text);
    let mut out = String::with_capacity(text.len() + 64);
    let (mut rest, mut in_struct, mut depth) = (text.as_str(), false, 0i32);
    let mut prev_sig = ' ';
    while !rest.is_empty() {
        let (tok, ident) = token(rest);
        rest = &rest[tok.len()..];
        if ident {
            let next = rest.trim_start().chars().next();
            let member_decl = in_struct && depth == 1 && next == Some(':');
            if prev_sig != '.' && !member_decl && items.iter().any(|n| n == tok) {
                out.push_str(PREFIX);
            }
            out.push_str(tok);
            prev_sig = 'a';
            continue;
        }
        match tok {
            "{" => {
                if depth == 0 && prev_struct_header(&out) {
                    in_struct = true;
                }
                depth += 1;
            }
            "}" => {
                depth -= 1;
                if depth == 0 {
                    in_struct = false;
                }
            }
            _ => {}
        }
        if let Some(c) = tok.chars().next().filter(|c| !c.is_whitespace()) {
            prev_sig = c;
        }
        out.push_str(tok);
    }
    out
}

/// Whether the text written so far ends in `struct NAME` (before a `{`).
fn prev_struct_header(out: &str) -> bool {
    let mut words = out.split_whitespace().rev();
    let _name = words.next();
    words.next() == Some("struct")
}
