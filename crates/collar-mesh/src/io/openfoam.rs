//! OpenFOAM polyMesh (ASCII): reader and writer.
//!
//! A polyMesh folder holds `points` (vectorField), `faces` (faceList, or faceCompactList),
//! `owner` and `neighbour` (labelList) and `boundary` (polyBoundaryMesh). Face normals point
//! out of the owner; internal faces come first and patches are ranges of the boundary faces.
//! The reader takes the FoamFile header, `//` and `/* */` comments, counted and uncounted lists
//! and uniform lists (`N{value}`), validates everything through [`Mesh::from_faces`], and names
//! the file and line of every problem. Binary and compressed (`.gz`) polyMesh files are not read.

use crate::error::{Location, MeshIoError};
use crate::mesh::{Mesh, Patch};
use glam::DVec3;
use std::fmt::Write as _;
use std::path::{Path, PathBuf};

#[derive(Debug, Clone, Copy, PartialEq)]
enum Tok<'a> {
    Punct(u8),
    Word(&'a str),
    Str(&'a str),
}

struct Lexer<'a> {
    data: &'a [u8],
    pos: usize,
    line: usize,
    path: &'a Path,
    peeked: Option<(Tok<'a>, usize)>,
}

impl<'a> Lexer<'a> {
    fn new(data: &'a [u8], path: &'a Path) -> Self {
        Lexer { data, pos: 0, line: 1, path, peeked: None }
    }

    fn err(&self, line: usize, msg: impl Into<String>) -> MeshIoError {
        MeshIoError::Parse { path: self.path.to_path_buf(), at: Location::Line(line), message: msg.into() }
    }

    fn skip(&mut self) -> Result<(), MeshIoError> {
        while self.pos < self.data.len() {
            let b = self.data[self.pos];
            if b == b'\n' {
                self.line += 1;
                self.pos += 1;
            } else if b.is_ascii_whitespace() {
                self.pos += 1;
            } else if self.data[self.pos..].starts_with(b"//") {
                while self.pos < self.data.len() && self.data[self.pos] != b'\n' {
                    self.pos += 1;
                }
            } else if self.data[self.pos..].starts_with(b"/*") {
                let start = self.line;
                self.pos += 2;
                loop {
                    if self.pos + 1 >= self.data.len() {
                        return Err(self.err(start, "comment `/*` is never closed"));
                    }
                    if self.data[self.pos] == b'\n' {
                        self.line += 1;
                    }
                    if &self.data[self.pos..self.pos + 2] == b"*/" {
                        self.pos += 2;
                        break;
                    }
                    self.pos += 1;
                }
            } else {
                break;
            }
        }
        Ok(())
    }

    /// The next token and its line (`None` at the end).
    fn next(&mut self) -> Result<Option<(Tok<'a>, usize)>, MeshIoError> {
        if let Some(t) = self.peeked.take() {
            return Ok(Some(t));
        }
        self.skip()?;
        if self.pos >= self.data.len() {
            return Ok(None);
        }
        let line = self.line;
        let b = self.data[self.pos];
        if matches!(b, b'(' | b')' | b'{' | b'}' | b';' | b'[' | b']') {
            self.pos += 1;
            return Ok(Some((Tok::Punct(b), line)));
        }
        if b == b'"' {
            let start = self.pos + 1;
            let mut end = start;
            while end < self.data.len() && self.data[end] != b'"' {
                if self.data[end] == b'\n' {
                    self.line += 1;
                }
                end += 1;
            }
            if end >= self.data.len() {
                return Err(self.err(line, "string is never closed"));
            }
            self.pos = end + 1;
            let s = std::str::from_utf8(&self.data[start..end]).map_err(|_| self.err(line, "string is not UTF-8"))?;
            return Ok(Some((Tok::Str(s), line)));
        }
        let start = self.pos;
        while self.pos < self.data.len() {
            let c = self.data[self.pos];
            if c.is_ascii_whitespace() || matches!(c, b'(' | b')' | b'{' | b'}' | b';' | b'"' | b'[' | b']') {
                break;
            }
            self.pos += 1;
        }
        let w = std::str::from_utf8(&self.data[start..self.pos]).map_err(|_| self.err(line, "token is not UTF-8"))?;
        Ok(Some((Tok::Word(w), line)))
    }

    fn peek(&mut self) -> Result<Option<(Tok<'a>, usize)>, MeshIoError> {
        if self.peeked.is_none() {
            self.peeked = self.next()?;
        }
        Ok(self.peeked)
    }

    fn need(&mut self, what: &str) -> Result<(Tok<'a>, usize), MeshIoError> {
        let line = self.line;
        self.next()?.ok_or_else(|| self.err(line, format!("unexpected end of file, expected {what}")))
    }

    fn punct(&mut self, p: u8) -> Result<usize, MeshIoError> {
        match self.need(&format!("`{}`", p as char))? {
            (Tok::Punct(q), line) if q == p => Ok(line),
            (t, line) => Err(self.err(line, format!("expected `{}`, found {}", p as char, show(t)))),
        }
    }

    fn label(&mut self, what: &str) -> Result<usize, MeshIoError> {
        match self.need(what)? {
            (Tok::Word(w), line) => w
                .parse::<usize>()
                .map_err(|_| self.err(line, format!("expected {what} (a non-negative integer), found `{w}`"))),
            (t, line) => Err(self.err(line, format!("expected {what}, found {}", show(t)))),
        }
    }

    fn scalar(&mut self, what: &str) -> Result<f64, MeshIoError> {
        match self.need(what)? {
            (Tok::Word(w), line) => match w.parse::<f64>() {
                Ok(v) if v.is_finite() => Ok(v),
                _ => Err(self.err(line, format!("expected {what} (a finite number), found `{w}`"))),
            },
            (t, line) => Err(self.err(line, format!("expected {what}, found {}", show(t)))),
        }
    }

    fn remaining(&self) -> usize {
        self.data.len() - self.pos
    }

    /// Skips tokens up to and including the `;` that ends an entry (nesting respected).
    fn skip_entry(&mut self) -> Result<(), MeshIoError> {
        let mut depth = 0usize;
        loop {
            match self.need("`;`")? {
                (Tok::Punct(b'(' | b'{' | b'['), _) => depth += 1,
                (Tok::Punct(b')' | b'}' | b']'), line) => {
                    if depth == 0 {
                        return Err(self.err(line, "unbalanced closing bracket"));
                    }
                    depth -= 1;
                    if depth == 0 && self.peek()?.is_some_and(|t| t.0 != Tok::Punct(b';')) {
                        // A dictionary value `{ … }` ends the entry without a `;`.
                        return Ok(());
                    }
                }
                (Tok::Punct(b';'), _) if depth == 0 => return Ok(()),
                _ => {}
            }
        }
    }
}

fn show(t: Tok) -> String {
    match t {
        Tok::Punct(p) => format!("`{}`", p as char),
        Tok::Word(w) => format!("`{}`", super::cursor::short(w)),
        Tok::Str(s) => format!("\"{}\"", super::cursor::short(s)),
    }
}

/// The header's `format` and `class`, after skipping `FoamFile { … }`.
fn header(lx: &mut Lexer) -> Result<(String, String), MeshIoError> {
    let mut format = "ascii".to_string();
    let mut class = String::new();
    if let Some((Tok::Word("FoamFile"), _)) = lx.peek()? {
        lx.next()?;
        lx.punct(b'{')?;
        loop {
            match lx.need("`}` closing the FoamFile header")? {
                (Tok::Punct(b'}'), _) => break,
                (Tok::Word(key), line) => {
                    let (value, _) = lx.need(&format!("a value of `{key}`"))?;
                    let v = match value {
                        Tok::Word(w) | Tok::Str(w) => w.to_string(),
                        t => return Err(lx.err(line, format!("expected a value of `{key}`, found {}", show(t)))),
                    };
                    match key {
                        "format" => format = v,
                        "class" => class = v,
                        _ => {}
                    }
                    if !matches!(lx.peek()?, Some((Tok::Punct(b';'), _))) {
                        lx.skip_entry()?;
                    } else {
                        lx.next()?;
                    }
                }
                (t, line) => return Err(lx.err(line, format!("expected a header entry, found {}", show(t)))),
            }
        }
    }
    if format != "ascii" {
        return Err(MeshIoError::Unsupported {
            path: lx.path.to_path_buf(),
            what: format!("`format {format}` (only ASCII polyMesh files are read)"),
        });
    }
    Ok((format, class))
}

/// A list `N ( item … )`, `( item … )` or `N { item }`, each item read by `item`, which takes at
/// least `min_bytes` of text.
fn list<'a, T>(
    lx: &mut Lexer<'a>,
    what: &str,
    min_bytes: usize,
    uniform_limit: usize,
    mut item: impl FnMut(&mut Lexer<'a>) -> Result<T, MeshIoError>,
) -> Result<Vec<T>, MeshIoError>
where
    T: Clone,
{
    let (first, line) = lx.need(&format!("a list of {what}"))?;
    let count = match first {
        Tok::Word(w) => {
            let n = w
                .parse::<usize>()
                .map_err(|_| lx.err(line, format!("expected the size of the list of {what}, found `{w}`")))?;
            Some(n)
        }
        Tok::Punct(b'(') => {
            lx.peeked = Some((Tok::Punct(b'('), line));
            None
        }
        t => return Err(lx.err(line, format!("expected a list of {what}, found {}", show(t)))),
    };
    if let Some(n) = count {
        if let Some((Tok::Punct(b'{'), _)) = lx.peek()? {
            if n > uniform_limit {
                return Err(lx.err(line, format!("a uniform list of {n} {what} where at most {uniform_limit} can be")));
            }
            lx.next()?;
            let v = item(lx)?;
            lx.punct(b'}')?;
            return Ok(vec![v; n]);
        }
        if n.saturating_mul(min_bytes) > lx.remaining() {
            return Err(lx.err(
                line,
                format!(
                    "a list of {n} {what} announced but only {} bytes follow: corrupt size or truncated file",
                    lx.remaining()
                ),
            ));
        }
    }
    lx.punct(b'(')?;
    let mut out = Vec::with_capacity(count.unwrap_or(0));
    loop {
        if let Some((Tok::Punct(b')'), l)) = lx.peek()? {
            lx.next()?;
            if let Some(n) = count
                && out.len() != n
            {
                return Err(lx.err(l, format!("the list of {what} has {} entries but announced {n}", out.len())));
            }
            return Ok(out);
        }
        if count.is_some_and(|n| out.len() >= n) {
            let (t, l) = lx.need("`)`")?;
            return Err(lx.err(l, format!("more {what} than the {} announced: found {}", out.len(), show(t))));
        }
        out.push(item(lx)?);
    }
}

fn read_file(dir: &Path, name: &str) -> Result<(PathBuf, Vec<u8>), MeshIoError> {
    let path = dir.join(name);
    match std::fs::read(&path) {
        Ok(d) => Ok((path, d)),
        Err(e) => {
            let gz = dir.join(format!("{name}.gz"));
            if gz.exists() {
                return Err(MeshIoError::Unsupported { path: gz, what: "gzip-compressed polyMesh files".into() });
            }
            Err(MeshIoError::io(path, e))
        }
    }
}

/// A labelList file of at most `limit` entries.
fn label_list(path: &Path, data: &[u8], limit: usize) -> Result<Vec<usize>, MeshIoError> {
    let mut lx = Lexer::new(data, path);
    header(&mut lx)?;
    list(&mut lx, "labels", 2, limit, |lx| lx.label("a label"))
}

fn face_item(lx: &mut Lexer) -> Result<Vec<usize>, MeshIoError> {
    list(lx, "face vertices", 2, 0, |lx| lx.label("a vertex label"))
}

/// Reads an OpenFOAM polyMesh folder (`…/constant/polyMesh`, or a case folder holding one).
pub fn read_openfoam(dir: &Path) -> Result<Mesh, MeshIoError> {
    let nested = dir.join("constant/polyMesh");
    let dir = if nested.is_dir() { nested } else { dir.to_path_buf() };
    let (_, points) = read_file(&dir, "points")?;
    let (_, faces) = read_file(&dir, "faces")?;
    let (_, owner) = read_file(&dir, "owner")?;
    let (_, neighbour) = read_file(&dir, "neighbour")?;
    let (_, boundary) = read_file(&dir, "boundary")?;
    parse_openfoam(
        &PolyMeshFiles { points: &points, faces: &faces, owner: &owner, neighbour: &neighbour, boundary: &boundary },
        &dir,
    )
}

/// The contents of the five files of a polyMesh folder, for [`parse_openfoam`].
#[derive(Debug, Clone, Copy)]
pub struct PolyMeshFiles<'a> {
    /// `points` (vectorField).
    pub points: &'a [u8],
    /// `faces` (faceList or faceCompactList).
    pub faces: &'a [u8],
    /// `owner` (labelList).
    pub owner: &'a [u8],
    /// `neighbour` (labelList).
    pub neighbour: &'a [u8],
    /// `boundary` (polyBoundaryMesh).
    pub boundary: &'a [u8],
}

/// Parses a polyMesh from the in-memory contents of its files; `dir` names the folder in errors
/// (each file as `dir/points`, `dir/faces`, …).
pub fn parse_openfoam(files: &PolyMeshFiles, dir: &Path) -> Result<Mesh, MeshIoError> {
    let path = dir.join("points");
    let mut lx = Lexer::new(files.points, &path);
    header(&mut lx)?;
    let limit = lx.remaining();
    let points = list(&mut lx, "points", 7, limit, |lx| {
        lx.punct(b'(')?;
        let x = DVec3::new(lx.scalar("x")?, lx.scalar("y")?, lx.scalar("z")?);
        lx.punct(b')')?;
        Ok(x)
    })?;
    let path = dir.join("faces");
    let mut lx = Lexer::new(files.faces, &path);
    let (_, class) = header(&mut lx)?;
    let faces = if class == "faceCompactList" {
        let offsets = list(&mut lx, "face offsets", 2, 0, |lx| lx.label("a face offset"))?;
        let line = lx.line;
        let verts = list(&mut lx, "face vertices", 2, 0, |lx| lx.label("a vertex label"))?;
        let mut faces = Vec::with_capacity(offsets.len().saturating_sub(1));
        for w in offsets.windows(2) {
            if w[0] > w[1] || w[1] > verts.len() {
                return Err(
                    lx.err(line, format!("face offsets {} → {} outside the {} vertices", w[0], w[1], verts.len()))
                );
            }
            faces.push(verts[w[0]..w[1]].to_vec());
        }
        faces
    } else {
        list(&mut lx, "faces", 4, 0, face_item)?
    };
    let owner = label_list(&dir.join("owner"), files.owner, faces.len())?;
    let neighbour = label_list(&dir.join("neighbour"), files.neighbour, faces.len())?;
    let path = dir.join("boundary");
    let mut lx = Lexer::new(files.boundary, &path);
    header(&mut lx)?;
    let patches = list(&mut lx, "patches", 8, 0, |lx| {
        let (name, line) = match lx.need("a patch name")? {
            (Tok::Word(w) | Tok::Str(w), line) => (w.to_string(), line),
            (t, line) => return Err(lx.err(line, format!("expected a patch name, found {}", show(t)))),
        };
        lx.punct(b'{')?;
        let (mut n_faces, mut start) = (None, None);
        loop {
            match lx.need("`}` closing the patch")? {
                (Tok::Punct(b'}'), _) => break,
                (Tok::Word("nFaces"), _) => {
                    n_faces = Some(lx.label("nFaces")?);
                    lx.punct(b';')?;
                }
                (Tok::Word("startFace"), _) => {
                    start = Some(lx.label("startFace")?);
                    lx.punct(b';')?;
                }
                (Tok::Word(_), _) => lx.skip_entry()?,
                (t, l) => return Err(lx.err(l, format!("expected a patch entry, found {}", show(t)))),
            }
        }
        match (n_faces, start) {
            (Some(size), Some(start)) => Ok(Patch { name, start, size }),
            _ => Err(lx.err(line, format!("patch `{name}` lacks nFaces or startFace"))),
        }
    })?;
    Mesh::from_faces(points, faces, owner, neighbour, patches).map_err(|e| MeshIoError::mesh(dir, e))
}

fn foam_header(class: &str, object: &str, note: Option<&str>) -> String {
    let mut s = String::from("FoamFile\n{\n    version     2.0;\n    format      ascii;\n");
    let _ = writeln!(s, "    class       {class};");
    if let Some(n) = note {
        let _ = writeln!(s, "    note        \"{n}\";");
    }
    let _ = writeln!(
        s,
        "    location    \"constant/polyMesh\";\n    object      {object};\n}}\n// written by collar-mesh\n"
    );
    s
}

fn write_labels(dir: &Path, object: &str, labels: &[usize], note: Option<&str>) -> Result<(), MeshIoError> {
    let mut s = foam_header("labelList", object, note);
    let _ = writeln!(s, "{}\n(", labels.len());
    for l in labels {
        let _ = writeln!(s, "{l}");
    }
    s.push_str(")\n");
    super::write_atomic(&dir.join(object), s.as_bytes())
}

/// Writes `mesh` as an ASCII polyMesh into the folder `dir` (created if needed): `points`,
/// `faces`, `owner`, `neighbour`, `boundary` (every patch of type `patch`). Coordinates use the
/// shortest round-trip formatting.
pub fn write_openfoam(dir: &Path, mesh: &Mesh) -> Result<(), MeshIoError> {
    std::fs::create_dir_all(dir).map_err(|e| MeshIoError::io(dir, e))?;
    let mut s = foam_header("vectorField", "points", None);
    let _ = writeln!(s, "{}\n(", mesh.n_points());
    for p in mesh.points() {
        let _ = writeln!(s, "({:?} {:?} {:?})", p.x, p.y, p.z);
    }
    s.push_str(")\n");
    super::write_atomic(&dir.join("points"), s.as_bytes())?;
    let mut s = foam_header("faceList", "faces", None);
    let _ = writeln!(s, "{}\n(", mesh.n_faces());
    for f in 0..mesh.n_faces() {
        let face = mesh.face(f);
        let _ = write!(s, "{}(", face.len());
        for (i, v) in face.iter().enumerate() {
            let _ = write!(s, "{}{v}", if i == 0 { "" } else { " " });
        }
        s.push_str(")\n");
    }
    s.push_str(")\n");
    super::write_atomic(&dir.join("faces"), s.as_bytes())?;
    let note = format!(
        "nPoints:{} nCells:{} nFaces:{} nInternalFaces:{}",
        mesh.n_points(),
        mesh.n_cells(),
        mesh.n_faces(),
        mesh.n_internal_faces()
    );
    write_labels(dir, "owner", mesh.owner(), Some(&note))?;
    write_labels(dir, "neighbour", mesh.neighbour(), Some(&note))?;
    let mut s = foam_header("polyBoundaryMesh", "boundary", None);
    let _ = writeln!(s, "{}\n(", mesh.patches().len());
    for p in mesh.patches() {
        let _ = writeln!(
            s,
            "    {}\n    {{\n        type            patch;\n        nFaces          {};\n        startFace       {};\n    }}",
            p.name, p.size, p.start
        );
    }
    s.push_str(")\n");
    super::write_atomic(&dir.join("boundary"), s.as_bytes())
}
