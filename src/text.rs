//! Text for messages: a long string shortened in the middle. Its own module, below both
//! `error` and `files`, which each shorten what they echo.

use std::borrow::Cow;

/// `s` itself when it has at most `max` characters, else its start and end around an
/// ellipsis (`max` characters in all).
pub fn shorten(s: &str, max: usize) -> Cow<'_, str> {
    if s.len() <= max || s.chars().count() <= max {
        return Cow::Borrowed(s);
    }
    let head = max * 2 / 3;
    let tail = max.saturating_sub(head + 1);
    let head_end = s.char_indices().nth(head).map_or(s.len(), |(i, _)| i);
    let tail_start = if tail == 0 {
        s.len()
    } else {
        s.char_indices().rev().nth(tail - 1).map_or(0, |(i, _)| i)
    };
    Cow::Owned(format!("{}…{}", &s[..head_end], &s[tail_start..]))
}
