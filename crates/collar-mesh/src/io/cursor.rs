//! A byte cursor for mesh files that mix text and binary data, with errors that point into the
//! file (line for text, byte offset for binary data) and counts checked against the bytes left.

use crate::error::{Location, MeshIoError};
use std::path::Path;

pub(crate) struct Cursor<'a> {
    data: &'a [u8],
    pos: usize,
    path: &'a Path,
}

fn is_ws(b: u8) -> bool {
    b.is_ascii_whitespace()
}

impl<'a> Cursor<'a> {
    pub(crate) fn new(data: &'a [u8], path: &'a Path) -> Self {
        Cursor { data, pos: 0, path }
    }

    pub(crate) fn path(&self) -> &'a Path {
        self.path
    }

    pub(crate) fn pos(&self) -> usize {
        self.pos
    }

    pub(crate) fn remaining(&self) -> usize {
        self.data.len() - self.pos
    }

    pub(crate) fn at_end(&mut self) -> bool {
        self.skip_ws();
        self.pos >= self.data.len()
    }

    /// 1-based line number of byte `pos`.
    pub(crate) fn line_of(&self, pos: usize) -> usize {
        1 + self.data[..pos.min(self.data.len())].iter().filter(|&&b| b == b'\n').count()
    }

    /// An error at the text line containing byte `pos`.
    pub(crate) fn err_line(&self, pos: usize, message: impl Into<String>) -> MeshIoError {
        MeshIoError::Parse {
            path: self.path.to_path_buf(),
            at: Location::Line(self.line_of(pos)),
            message: message.into(),
        }
    }

    /// An error at byte offset `pos` (binary data).
    pub(crate) fn err_byte(&self, pos: usize, message: impl Into<String>) -> MeshIoError {
        MeshIoError::Parse { path: self.path.to_path_buf(), at: Location::Byte(pos), message: message.into() }
    }

    pub(crate) fn skip_ws(&mut self) {
        while self.pos < self.data.len() && is_ws(self.data[self.pos]) {
            self.pos += 1;
        }
    }

    /// The next whitespace-separated token and its start offset.
    pub(crate) fn token(&mut self, what: &str) -> Result<(&'a [u8], usize), MeshIoError> {
        self.skip_ws();
        let start = self.pos;
        while self.pos < self.data.len() && !is_ws(self.data[self.pos]) {
            self.pos += 1;
        }
        if start == self.pos {
            return Err(self.err_line(start, format!("unexpected end of file, expected {what}")));
        }
        Ok((&self.data[start..self.pos], start))
    }

    /// The next token as text.
    pub(crate) fn word(&mut self, what: &str) -> Result<(&'a str, usize), MeshIoError> {
        let (t, at) = self.token(what)?;
        match std::str::from_utf8(t) {
            Ok(s) => Ok((s, at)),
            Err(_) => Err(self.err_line(at, format!("expected {what}, found non-text bytes"))),
        }
    }

    /// The next token as an unsigned integer.
    pub(crate) fn usize(&mut self, what: &str) -> Result<usize, MeshIoError> {
        let (t, at) = self.word(what)?;
        t.parse::<usize>()
            .map_err(|_| self.err_line(at, format!("expected {what} (a non-negative integer), found `{}`", short(t))))
    }

    /// The next token as a signed integer.
    pub(crate) fn i64(&mut self, what: &str) -> Result<i64, MeshIoError> {
        let (t, at) = self.word(what)?;
        t.parse::<i64>().map_err(|_| self.err_line(at, format!("expected {what} (an integer), found `{}`", short(t))))
    }

    /// The next token as a finite floating-point number.
    pub(crate) fn f64(&mut self, what: &str) -> Result<f64, MeshIoError> {
        let (t, at) = self.word(what)?;
        match t.parse::<f64>() {
            Ok(v) if v.is_finite() => Ok(v),
            _ => Err(self.err_line(at, format!("expected {what} (a finite number), found `{}`", short(t)))),
        }
    }

    /// A count read as a token, checked against the bytes left: each item needs at least
    /// `min_bytes` bytes, so no allocation can exceed the file's size.
    pub(crate) fn count(&mut self, what: &str, min_bytes: usize) -> Result<usize, MeshIoError> {
        self.skip_ws();
        let at = self.pos;
        let n = self.usize(&format!("the number of {what}"))?;
        self.check_count(n, what, min_bytes, at, false)?;
        Ok(n)
    }

    pub(crate) fn check_count(
        &self,
        n: usize,
        what: &str,
        min_bytes: usize,
        at: usize,
        binary: bool,
    ) -> Result<(), MeshIoError> {
        if n.saturating_mul(min_bytes) > self.remaining() {
            let msg = format!(
                "{n} {what} announced but only {} bytes follow (each needs at least {min_bytes}): the count is corrupt \
                 or the file truncated",
                self.remaining()
            );
            return Err(if binary { self.err_byte(at, msg) } else { self.err_line(at, msg) });
        }
        Ok(())
    }

    /// Expects the token `tok`.
    pub(crate) fn expect(&mut self, tok: &str) -> Result<(), MeshIoError> {
        let (t, at) = self.token(&format!("`{tok}`"))?;
        if t != tok.as_bytes() {
            return Err(self.err_line(at, format!("expected `{tok}`, found `{}`", short(&String::from_utf8_lossy(t)))));
        }
        Ok(())
    }

    /// The rest of the current line (without the newline), consuming the newline.
    pub(crate) fn line(&mut self) -> &'a [u8] {
        let start = self.pos;
        while self.pos < self.data.len() && self.data[self.pos] != b'\n' {
            self.pos += 1;
        }
        let end = self.pos;
        if self.pos < self.data.len() {
            self.pos += 1;
        }
        let mut l = &self.data[start..end];
        if let [rest @ .., b'\r'] = l {
            l = rest;
        }
        l
    }

    /// Skips to just after the next line equal to `marker` (trailing whitespace ignored);
    /// `false` if there is none.
    pub(crate) fn skip_past_line(&mut self, marker: &str) -> bool {
        while self.pos < self.data.len() {
            let l = self.line();
            if l.trim_ascii() == marker.as_bytes() {
                return true;
            }
        }
        false
    }

    /// `n` raw bytes.
    pub(crate) fn bytes(&mut self, n: usize, what: &str) -> Result<&'a [u8], MeshIoError> {
        if n > self.remaining() {
            return Err(self.err_byte(
                self.pos,
                format!("unexpected end of file in {what}: {n} bytes needed, {} left", self.remaining()),
            ));
        }
        let b = &self.data[self.pos..self.pos + n];
        self.pos += n;
        Ok(b)
    }

    pub(crate) fn bin_i32(&mut self, what: &str) -> Result<i32, MeshIoError> {
        let b = self.bytes(4, what)?;
        Ok(i32::from_le_bytes([b[0], b[1], b[2], b[3]]))
    }

    pub(crate) fn bin_u64(&mut self, what: &str) -> Result<u64, MeshIoError> {
        let b = self.bytes(8, what)?;
        Ok(u64::from_le_bytes([b[0], b[1], b[2], b[3], b[4], b[5], b[6], b[7]]))
    }

    pub(crate) fn bin_f64(&mut self, what: &str) -> Result<f64, MeshIoError> {
        let at = self.pos;
        let b = self.bytes(8, what)?;
        let v = f64::from_le_bytes([b[0], b[1], b[2], b[3], b[4], b[5], b[6], b[7]]);
        if !v.is_finite() {
            return Err(self.err_byte(at, format!("{what} is not a finite number ({v})")));
        }
        Ok(v)
    }

    /// A binary size_t count checked against the bytes left.
    pub(crate) fn bin_count(&mut self, what: &str, min_bytes: usize) -> Result<usize, MeshIoError> {
        let at = self.pos;
        let n = self.bin_u64(&format!("the number of {what}"))?;
        let n = usize::try_from(n).map_err(|_| self.err_byte(at, format!("{n} {what} announced")))?;
        self.check_count(n, what, min_bytes, at, true)?;
        Ok(n)
    }

    /// Consumes one line break if the next byte starts one.
    pub(crate) fn eat_newline(&mut self) {
        if self.data.get(self.pos) == Some(&b'\r') {
            self.pos += 1;
        }
        if self.data.get(self.pos) == Some(&b'\n') {
            self.pos += 1;
        }
    }
}

/// A token shortened for error messages.
pub(crate) fn short(s: &str) -> String {
    if s.chars().count() > 40 { format!("{}…", s.chars().take(40).collect::<String>()) } else { s.to_string() }
}

/// Node (or other entity) tags → 0-based indices: dense when the tags are compact, hashed
/// otherwise, so that a huge tag cannot force a huge allocation.
pub(crate) enum TagMap {
    Dense(Vec<usize>),
    Sparse(std::collections::HashMap<usize, usize>),
}

impl TagMap {
    /// A map for `n` tags whose largest value is `max_tag`.
    pub(crate) fn with_capacity(n: usize, max_tag: usize) -> TagMap {
        if max_tag <= 2 * n + 1024 {
            TagMap::Dense(vec![usize::MAX; max_tag + 1])
        } else {
            TagMap::Sparse(std::collections::HashMap::with_capacity(n))
        }
    }

    /// Inserts `tag → index`; `false` if the tag was already present.
    pub(crate) fn insert(&mut self, tag: usize, index: usize) -> bool {
        match self {
            TagMap::Dense(v) => {
                if tag >= v.len() {
                    // Only reachable when an announced maximum was wrong: grow within reason,
                    // otherwise switch to hashing.
                    if tag <= 2 * v.len() + 1024 {
                        v.resize(tag + 1, usize::MAX);
                    } else {
                        let m = v.iter().enumerate().filter(|e| *e.1 != usize::MAX).map(|(t, &i)| (t, i)).collect();
                        *self = TagMap::Sparse(m);
                        return self.insert(tag, index);
                    }
                }
                if v[tag] != usize::MAX {
                    return false;
                }
                v[tag] = index;
                true
            }
            TagMap::Sparse(m) => m.insert(tag, index).is_none(),
        }
    }

    pub(crate) fn get(&self, tag: usize) -> Option<usize> {
        match self {
            TagMap::Dense(v) => v.get(tag).copied().filter(|&i| i != usize::MAX),
            TagMap::Sparse(m) => m.get(&tag).copied(),
        }
    }
}
