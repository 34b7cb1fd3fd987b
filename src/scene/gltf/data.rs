//! A glTF's bytes: its buffers (the GLB's binary chunk, base64 `data:` URIs, or files
//! beside it read under senka's file rules), and its accessors read from them with every
//! range checked against the buffer view and the buffer's real length, so a hostile file
//! is a message, never a read out of bounds or an allocation larger than its data.

use base64::Engine as _;
use gltf::accessor::{sparse::IndexType, DataType, Dimensions};
use std::path::{Component, Path, PathBuf};

/// Every buffer's bytes, in the document's order.
pub(super) struct Buffers(pub(super) Vec<Vec<u8>>);

/// What a URI names: bytes it carries, or a file beside the glTF.
pub(super) fn uri_bytes(
    uri: &str,
    dir: &Path,
    limit: &crate::files::Limit,
) -> Result<Vec<u8>, String> {
    if let Some(rest) = uri.strip_prefix("data:") {
        let (_, data) = rest
            .split_once(";base64,")
            .ok_or("a data: URI that is not base64")?;
        return base64::engine::general_purpose::STANDARD
            .decode(data)
            .map_err(|e| format!("a data: URI whose base64 does not decode ({e})"));
    }
    let file = relative_file(uri, dir)?;
    crate::files::read(&file, limit).map_err(|e| format!("\"{}\": {e}", file.display()))
}

/// A relative URI (percent-decoded) as a file in `dir` or below it: no scheme, no absolute
/// path, no `..` that leaves the glTF's folder.
fn relative_file(uri: &str, dir: &Path) -> Result<PathBuf, String> {
    let shown = crate::error::shorten(uri, 80);
    if uri.contains(':') {
        return Err(format!(
            "\"{shown}\": only relative file names and data: URIs are read"
        ));
    }
    let decoded = percent_decode(uri).ok_or_else(|| format!("\"{shown}\": a bad %-escape"))?;
    let mut depth = 0i32;
    for c in Path::new(&decoded).components() {
        match c {
            Component::Normal(_) => depth += 1,
            Component::CurDir => {}
            Component::ParentDir => depth -= 1,
            Component::RootDir | Component::Prefix(_) => depth = -1,
        }
        if depth < 0 {
            return Err(format!("\"{shown}\" is outside the glTF's folder"));
        }
    }
    Ok(dir.join(decoded))
}

fn percent_decode(s: &str) -> Option<String> {
    let b = s.as_bytes();
    let mut out = Vec::with_capacity(b.len());
    let mut i = 0;
    while i < b.len() {
        if b[i] == b'%' {
            let hex = std::str::from_utf8(b.get(i + 1..i + 3)?).ok()?;
            out.push(u8::from_str_radix(hex, 16).ok()?);
            i += 3;
        } else {
            out.push(b[i]);
            i += 1;
        }
    }
    String::from_utf8(out).ok()
}

impl Buffers {
    /// The bytes of buffer view `view`, checked against its buffer's real length.
    pub(super) fn view<'a>(&'a self, view: &gltf::buffer::View) -> Result<&'a [u8], String> {
        let buffer = &self.0[view.buffer().index()];
        let (start, len) = (view.offset(), view.length());
        start
            .checked_add(len)
            .and_then(|end| buffer.get(start..end))
            .ok_or_else(|| {
                format!(
                    "bufferView {} (bytes {start}..+{len}) is outside buffer {} ({} bytes)",
                    view.index(),
                    view.buffer().index(),
                    buffer.len()
                )
            })
    }

    /// Accessor `a` as `N` floats per element (integers as they are, or mapped to [0, 1] /
    /// [-1, 1] when normalized), its sparse substitutions applied.
    pub(super) fn floats<const N: usize>(
        &self,
        a: &gltf::Accessor,
    ) -> Result<Vec<[f32; N]>, String> {
        let want = match N {
            2 => Dimensions::Vec2,
            3 => Dimensions::Vec3,
            _ => Dimensions::Vec4,
        };
        if a.dimensions() != want {
            return Err(format!(
                "accessor {} is {:?}, expected {want:?}",
                a.index(),
                a.dimensions()
            ));
        }
        let norm = a.normalized();
        let read = |b: &[u8]| -> [f32; N] {
            std::array::from_fn(|k| component(a.data_type(), &b[k * size(a.data_type())..], norm))
        };
        let out = self.elements(a, N, read)?;
        if out.iter().flatten().any(|v| !v.is_finite()) {
            return Err(format!(
                "accessor {}: a value that is not finite",
                a.index()
            ));
        }
        Ok(out)
    }

    /// Accessor `a` as whole numbers (indices): a scalar of u8, u16 or u32.
    pub(super) fn indices(&self, a: &gltf::Accessor) -> Result<Vec<u32>, String> {
        if a.dimensions() != Dimensions::Scalar
            || !matches!(a.data_type(), DataType::U8 | DataType::U16 | DataType::U32)
        {
            return Err(format!(
                "accessor {} ({:?} {:?}) cannot be indices (a scalar of u8, u16 or u32)",
                a.index(),
                a.data_type(),
                a.dimensions()
            ));
        }
        self.elements(a, 1, |b| unsigned(a.data_type(), b))
    }

    /// The `count` elements of `a` (`dims` components each), read by `read` from their
    /// bytes; a sparse accessor's base (zeros without a view) with its values substituted.
    fn elements<T: Copy>(
        &self,
        a: &gltf::Accessor,
        dims: usize,
        read: impl Fn(&[u8]) -> T,
    ) -> Result<Vec<T>, String> {
        // A zero element: what the reader makes of zero bytes.
        let zero = read(&[0u8; 16]);
        let elem = dims * size(a.data_type());
        let count = a.count();
        let mut out = match a.view() {
            Some(view) => self.strided(&view, a.offset(), count, elem, &read)?,
            None => {
                // No bytes behind it: zeros (sparse values may follow), no more of them
                // than the file's buffers could describe.
                let total: usize = self.0.iter().map(Vec::len).sum();
                if count > total.max(1 << 16) {
                    return Err(format!(
                        "accessor {} has {count} elements and no bufferView",
                        a.index()
                    ));
                }
                vec![zero; count]
            }
        };
        if let Some(sparse) = a.sparse() {
            let n = sparse.count();
            let (iv, vv) = (sparse.indices(), sparse.values());
            let isize = match iv.index_type() {
                IndexType::U8 => 1,
                IndexType::U16 => 2,
                IndexType::U32 => 4,
            };
            let itype = match iv.index_type() {
                IndexType::U8 => DataType::U8,
                IndexType::U16 => DataType::U16,
                IndexType::U32 => DataType::U32,
            };
            let at = self.strided(&iv.view(), iv.offset(), n, isize, &|b| unsigned(itype, b))?;
            let values = self.strided(&vv.view(), vv.offset(), n, elem, &read)?;
            let mut last = None;
            for (&i, v) in at.iter().zip(values) {
                if i as usize >= count || last.is_some_and(|l| i <= l) {
                    return Err(format!(
                        "accessor {}: sparse index {i} out of order or range ({count} elements)",
                        a.index()
                    ));
                }
                last = Some(i);
                out[i as usize] = v;
            }
        }
        Ok(out)
    }

    /// `count` elements of `elem` bytes at `offset` in `view`, its stride apart.
    fn strided<T>(
        &self,
        view: &gltf::buffer::View,
        offset: usize,
        count: usize,
        elem: usize,
        read: &impl Fn(&[u8]) -> T,
    ) -> Result<Vec<T>, String> {
        let bytes = self.view(view)?;
        let stride = view.stride().unwrap_or(elem);
        if stride < elem {
            return Err(format!(
                "bufferView {}: byteStride {stride} is less than an element ({elem} bytes)",
                view.index()
            ));
        }
        let end = match count {
            0 => Some(offset),
            n => (n - 1)
                .checked_mul(stride)
                .and_then(|s| s.checked_add(offset)?.checked_add(elem)),
        };
        if end.is_none_or(|e| e > bytes.len()) {
            return Err(format!(
                "{count} elements of {elem} bytes from byte {offset} do not fit bufferView {} ({} bytes)",
                view.index(),
                bytes.len()
            ));
        }
        Ok((0..count)
            .map(|i| read(&bytes[offset + i * stride..offset + i * stride + elem]))
            .collect())
    }
}

fn size(t: DataType) -> usize {
    match t {
        DataType::I8 | DataType::U8 => 1,
        DataType::I16 | DataType::U16 => 2,
        DataType::U32 | DataType::F32 => 4,
    }
}

fn unsigned(t: DataType, b: &[u8]) -> u32 {
    match t {
        DataType::U8 | DataType::I8 => b[0] as u32,
        DataType::U16 | DataType::I16 => u16::from_le_bytes([b[0], b[1]]) as u32,
        DataType::U32 | DataType::F32 => u32::from_le_bytes([b[0], b[1], b[2], b[3]]),
    }
}

/// One component as glTF defines it: normalized integers map to [0, 1] (unsigned) or
/// [-1, 1] (signed, max(c / max, -1)).
fn component(t: DataType, b: &[u8], normalized: bool) -> f32 {
    let (v, max) = match t {
        DataType::F32 => return f32::from_le_bytes([b[0], b[1], b[2], b[3]]),
        DataType::I8 => (b[0] as i8 as f32, 127.0),
        DataType::U8 => (b[0] as f32, 255.0),
        DataType::I16 => (i16::from_le_bytes([b[0], b[1]]) as f32, 32767.0),
        DataType::U16 => (u16::from_le_bytes([b[0], b[1]]) as f32, 65535.0),
        DataType::U32 => (
            u32::from_le_bytes([b[0], b[1], b[2], b[3]]) as f32,
            4294967295.0,
        ),
    };
    if normalized {
        (v / max).max(-1.0)
    } else {
        v
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn uris_stay_in_the_folder() {
        let dir = Path::new("/m");
        assert_eq!(
            relative_file("a%20b.bin", dir).unwrap(),
            Path::new("/m/a b.bin")
        );
        assert_eq!(
            relative_file("sub/../x.bin", dir).unwrap(),
            Path::new("/m/sub/../x.bin")
        );
        for bad in [
            "../x.bin",
            "/dev/zero",
            "file:///etc/passwd",
            "http://x/y",
            "a/../../b",
        ] {
            assert!(relative_file(bad, dir).is_err(), "{bad}");
        }
    }

    #[test]
    fn normalized_components_follow_the_specification() {
        assert_eq!(component(DataType::U8, &[255], true), 1.0);
        assert_eq!(component(DataType::I8, &[0x80], true), -1.0);
        assert_eq!(component(DataType::U16, &[0, 0x80], false), 32768.0);
    }
}
