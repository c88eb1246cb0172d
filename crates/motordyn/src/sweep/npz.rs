//! A NumPy `.npz` writer: an uncompressed zip of `.npy` arrays, which `numpy.load` reads
//! with numpy alone. The zip is the `zip` crate's; the `.npy` header is written here, since it
//! is one line of text (NumPy's format 1.0) and the crate that writes it (npyz) brings a Python
//! literal parser and its build chain for what a writer never parses. Arrays stream into their
//! entry, so a dataset larger than memory is written without holding it.

use std::fs::File;
use std::io::{self, BufWriter, Write};

use zip::write::SimpleFileOptions;
use zip::{CompressionMethod, DateTime, ZipWriter};

/// The element type of an array, little-endian.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum Dtype {
    /// float32.
    F4,
    /// float64.
    F8,
    /// int8.
    I1,
    /// int64.
    I8,
    /// uint64.
    U8,
    /// Unicode strings of at most this many characters, UTF-32.
    Unicode(usize),
}

impl Dtype {
    fn descr(self) -> String {
        match self {
            Dtype::F4 => "<f4".into(),
            Dtype::F8 => "<f8".into(),
            Dtype::I1 => "|i1".into(),
            Dtype::I8 => "<i8".into(),
            Dtype::U8 => "<u8".into(),
            Dtype::Unicode(n) => format!("<U{n}"),
        }
    }

    /// Bytes per element.
    pub(crate) fn size(self) -> usize {
        match self {
            Dtype::F4 => 4,
            Dtype::F8 | Dtype::I8 | Dtype::U8 => 8,
            Dtype::I1 => 1,
            Dtype::Unicode(n) => 4 * n,
        }
    }
}

/// The `.npy` header (format 1.0) of a C-ordered array, padded so that the data starts on a
/// 64-byte boundary, as NumPy writes it.
pub(crate) fn npy_header(dtype: Dtype, shape: &[usize]) -> Vec<u8> {
    let shape = match shape {
        [] => "()".to_string(),
        [n] => format!("({n},)"),
        dims => format!(
            "({})",
            dims.iter()
                .map(usize::to_string)
                .collect::<Vec<_>>()
                .join(", ")
        ),
    };
    let dict = format!(
        "{{'descr': '{}', 'fortran_order': False, 'shape': {shape}, }}",
        dtype.descr()
    );
    // Magic (6), version (2), length (2), the dict, spaces, a newline.
    let unpadded = 10 + dict.len() + 1;
    let padding = (64 - unpadded % 64) % 64;
    let length = u16::try_from(dict.len() + padding + 1).expect("a header of a few dimensions");
    let mut header = b"\x93NUMPY\x01\x00".to_vec();
    header.extend(length.to_le_bytes());
    header.extend(dict.as_bytes());
    header.extend(std::iter::repeat_n(b' ', padding));
    header.push(b'\n');
    header
}

/// Strings as a NumPy unicode array's elements: UTF-32LE, each padded with zeros to `width`
/// characters.
pub(crate) fn unicode_bytes<'a>(
    strings: impl IntoIterator<Item = &'a str>,
    width: usize,
) -> Vec<u8> {
    let mut bytes = Vec::new();
    for s in strings {
        let mut n = 0;
        for c in s.chars().take(width) {
            bytes.extend((c as u32).to_le_bytes());
            n += 1;
        }
        bytes.extend(std::iter::repeat_n(0u8, 4 * (width - n)));
    }
    bytes
}

/// An `.npz` archive being written into a file.
pub(crate) struct NpzWriter<'a> {
    zip: ZipWriter<BufWriter<&'a mut File>>,
}

impl<'a> NpzWriter<'a> {
    pub(crate) fn new(file: &'a mut File) -> Self {
        NpzWriter {
            zip: ZipWriter::new(BufWriter::with_capacity(1 << 20, file)),
        }
    }

    /// The array `name` (loaded as `npz[name]`) of `dtype` and `shape`, its elements written
    /// by `data` in C order; `data` must write exactly the shape's bytes.
    pub(crate) fn array(
        &mut self,
        name: &str,
        dtype: Dtype,
        shape: &[usize],
        data: impl FnOnce(&mut dyn Write) -> io::Result<()>,
    ) -> io::Result<()> {
        let header = npy_header(dtype, shape);
        let bytes =
            header.len() as u64 + shape.iter().product::<usize>() as u64 * dtype.size() as u64;
        // Stored, not deflated: np.load then reads at disk speed. A fixed timestamp keeps the
        // archive's bytes the same from run to run.
        let options = SimpleFileOptions::default()
            .compression_method(CompressionMethod::Stored)
            .last_modified_time(DateTime::default())
            .large_file(bytes >= u64::from(u32::MAX));
        self.zip
            .start_file(format!("{name}.npy"), options)
            .map_err(io::Error::other)?;
        self.zip.write_all(&header)?;
        let mut counted = Counted {
            inner: &mut self.zip,
            bytes: 0,
        };
        data(&mut counted)?;
        let written = header.len() as u64 + counted.bytes;
        if written != bytes {
            return Err(io::Error::other(format!(
                "array {name}: {written} bytes written for a shape of {bytes}"
            )));
        }
        Ok(())
    }

    /// A one-dimensional array of numbers, each as `to_bytes` gives it.
    pub(crate) fn column<T: Copy>(
        &mut self,
        name: &str,
        dtype: Dtype,
        values: &[T],
        to_bytes: impl Fn(T) -> Vec<u8>,
    ) -> io::Result<()> {
        self.array(name, dtype, &[values.len()], |w| {
            let bytes: Vec<u8> = values.iter().flat_map(|&v| to_bytes(v)).collect();
            w.write_all(&bytes)
        })
    }

    /// Write the zip's central directory.
    pub(crate) fn finish(self) -> io::Result<()> {
        self.zip.finish().map_err(io::Error::other)?.flush()
    }
}

/// Counts what passes through, to check an array's size.
struct Counted<'w, W: Write> {
    inner: &'w mut W,
    bytes: u64,
}

impl<W: Write> Write for Counted<'_, W> {
    fn write(&mut self, buf: &[u8]) -> io::Result<usize> {
        let n = self.inner.write(buf)?;
        self.bytes += n as u64;
        Ok(n)
    }
    fn flush(&mut self) -> io::Result<()> {
        self.inner.flush()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn headers_are_numpys() {
        // What numpy 2.x writes for np.save of these arrays (np.lib.format.write_array_header_1_0).
        let h = npy_header(Dtype::F4, &[3, 2, 5]);
        assert_eq!(h.len() % 64, 0);
        let text = String::from_utf8_lossy(&h[10..]);
        assert_eq!(
            text.trim_end(),
            "{'descr': '<f4', 'fortran_order': False, 'shape': (3, 2, 5), }"
        );
        assert!(text.ends_with('\n'));
        assert_eq!(
            u16::from_le_bytes([h[8], h[9]]) as usize,
            h.len() - 10,
            "header length field"
        );
        let scalar = npy_header(Dtype::F8, &[]);
        assert!(String::from_utf8_lossy(&scalar).contains("'shape': (), }"));
        let column = npy_header(Dtype::Unicode(10), &[7]);
        assert!(String::from_utf8_lossy(&column)
            .contains("'descr': '<U10', 'fortran_order': False, 'shape': (7,), }"));
    }

    #[test]
    fn unicode_elements_are_padded_utf32() {
        let b = unicode_bytes(["ab", "c"], 3);
        assert_eq!(b.len(), 24);
        assert_eq!(&b[..12], &[97, 0, 0, 0, 98, 0, 0, 0, 0, 0, 0, 0]);
        assert_eq!(&b[12..16], &[99, 0, 0, 0]);
    }
}
