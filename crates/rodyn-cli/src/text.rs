//! Text from files (joint names, CSV cells, model names) made safe to echo on a terminal.

use std::fmt::Write as _;

/// Longest echoed value, in characters; longer ones are cut.
pub const MAX_ECHO: usize = 80;

/// Is `c` a character that can forge or hide output on a terminal: a control character
/// (newline, escape, ...) or a Unicode bidirectional override?
fn unsafe_char(c: char) -> bool {
    c.is_control() || matches!(c, '\u{200e}' | '\u{200f}' | '\u{202a}'..='\u{202e}' | '\u{2066}'..='\u{2069}')
}

fn push_escaped(out: &mut String, c: char) {
    match c {
        '\n' => out.push_str("\\n"),
        '\r' => out.push_str("\\r"),
        '\t' => out.push_str("\\t"),
        _ => {
            let _ = write!(out, "\\u{{{:x}}}", c as u32);
        }
    }
}

/// `s` with control characters escaped (`\n`, `\u{1b}`, ...) and cut to [`MAX_ECHO`]
/// characters (`…` and the full length in bytes then follow).
pub fn clean(s: &str) -> String {
    let mut out = String::with_capacity(s.len().min(4 * MAX_ECHO));
    for (count, c) in s.chars().enumerate() {
        if count == MAX_ECHO {
            let _ = write!(out, "…({} bytes)", s.len());
            break;
        }
        if unsafe_char(c) {
            push_escaped(&mut out, c);
        } else {
            out.push(c);
        }
    }
    out
}

/// One line of text (a warning, a note): every control character escaped, nothing cut.
pub fn clean_line(s: &str) -> String {
    let mut out = String::with_capacity(s.len());
    for c in s.chars() {
        if unsafe_char(c) {
            push_escaped(&mut out, c);
        } else {
            out.push(c);
        }
    }
    out
}

/// A message for stderr: control characters other than newlines escaped (messages of the
/// loaders may span lines), nothing cut.
pub fn clean_message(s: &str) -> String {
    let mut out = String::with_capacity(s.len());
    for c in s.chars() {
        if unsafe_char(c) && c != '\n' {
            push_escaped(&mut out, c);
        } else {
            out.push(c);
        }
    }
    out
}

/// Bytes of a CSV cell shown as text: invalid UTF-8 replaced (U+FFFD), then [`clean`].
pub fn clean_bytes(b: &[u8]) -> String {
    clean(&String::from_utf8_lossy(b))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn escapes_and_cuts() {
        assert_eq!(clean("a\nb\x1b[31mc"), "a\\nb\\u{1b}[31mc");
        assert_eq!(clean("x\u{202e}y"), "x\\u{202e}y");
        let long = "é".repeat(100);
        let c = clean(&long);
        assert!(
            c.starts_with(&"é".repeat(MAX_ECHO)) && c.ends_with("…(200 bytes)"),
            "{c}"
        );
        assert_eq!(clean_message("line 1\nline\t2\x07"), "line 1\nline\\t2\\u{7}");
        assert_eq!(clean_line("a\nb"), "a\\nb");
        assert_eq!(clean_bytes(b"1\xff2"), "1\u{fffd}2");
    }
}
