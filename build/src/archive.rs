//! The FMU archive (FMI 2.0 §2.3): a zip with '/' separators, no leading "./" or "/",
//! deflate only, no zip64 (version needed to extract ≤ 2.0), no links, no directory
//! entries, a fixed modification time so that the same inputs give the same bytes.

use std::io::{Cursor, Write};
use std::path::Path;

use zip::write::SimpleFileOptions;
use zip::{CompressionMethod, DateTime, ZipWriter};

use crate::{write_file, Error, Result};

/// One file of the archive.
pub struct Entry {
    /// Path inside the archive, '/'-separated, relative.
    pub name: String,
    pub data: Vec<u8>,
    pub executable: bool,
}

/// Why an entry name is not allowed, if it is not.
pub fn check_name(name: &str) -> Option<&'static str> {
    if name.is_empty() {
        Some("is empty")
    } else if name.contains('\\') {
        Some("contains a backslash (FMI 2.0 §2.3 wants '/')")
    } else if name.starts_with('/') || name.starts_with("./") || name.starts_with('.') {
        Some("starts with '/' or '.'")
    } else if name
        .split('/')
        .any(|p| p.is_empty() || p == "." || p == "..")
    {
        Some("has an empty, '.' or '..' component")
    } else {
        None
    }
}

/// The zip bytes of `entries`, in the given order.
pub fn zip_bytes(entries: &[Entry]) -> Result<Vec<u8>> {
    let fail = |e: zip::result::ZipError| Error::Check(format!("writing the FMU zip: {e}"));
    // DOS time of 2026-12-14 00:00 (the modelDescription's generationDateAndTime).
    let time = DateTime::from_date_and_time(2026, 12, 14, 0, 0, 0)
        .map_err(|e| Error::Check(format!("zip time: {e}")))?;
    let mut zip = ZipWriter::new(Cursor::new(Vec::new()));
    for e in entries {
        if let Some(why) = check_name(&e.name) {
            return Err(Error::Check(format!("zip entry {:?} {why}", e.name)));
        }
        let options = SimpleFileOptions::default()
            .compression_method(CompressionMethod::Deflated)
            .large_file(false)
            .last_modified_time(time)
            .unix_permissions(if e.executable { 0o755 } else { 0o644 });
        zip.start_file(e.name.as_str(), options).map_err(fail)?;
        zip.write_all(&e.data).map_err(|source| Error::Io {
            path: e.name.clone().into(),
            source,
        })?;
    }
    Ok(zip.finish().map_err(fail)?.into_inner())
}

/// Write the archive to `path`.
pub fn write_fmu(path: &Path, entries: &[Entry]) -> Result<()> {
    let bytes = zip_bytes(entries)?;
    write_file(path, bytes)
}

/// The central-directory facts FMI cares about, read back from zip bytes: (name,
/// compression method, version needed to extract). Parsed by hand so that the check does
/// not trust the writer.
pub fn central_directory(bytes: &[u8]) -> Result<Vec<(String, u16, u16)>> {
    let bad = |m: &str| Error::Check(format!("zip: {m}"));
    let u16_at = |o: usize| -> Result<u16> {
        bytes
            .get(o..o + 2)
            .map(|b| u16::from_le_bytes([b[0], b[1]]))
            .ok_or_else(|| bad("truncated"))
    };
    let u32_at = |o: usize| -> Result<u32> {
        bytes
            .get(o..o + 4)
            .map(|b| u32::from_le_bytes([b[0], b[1], b[2], b[3]]))
            .ok_or_else(|| bad("truncated"))
    };
    // End of central directory record: signature 0x06054b50, at least 22 bytes from the end.
    let eocd = (0..bytes.len().saturating_sub(21))
        .rev()
        .find(|&o| u32_at(o).ok() == Some(0x0605_4b50))
        .ok_or_else(|| bad("no end-of-central-directory record"))?;
    let count = u16_at(eocd + 10)? as usize;
    let mut o = u32_at(eocd + 16)? as usize;
    let mut out = Vec::with_capacity(count);
    for _ in 0..count {
        if u32_at(o)? != 0x0201_4b50 {
            return Err(bad("bad central directory header"));
        }
        let needed = u16_at(o + 6)?;
        let method = u16_at(o + 10)?;
        let n = u16_at(o + 28)? as usize;
        let m = u16_at(o + 30)? as usize;
        let k = u16_at(o + 32)? as usize;
        let name = bytes
            .get(o + 46..o + 46 + n)
            .ok_or_else(|| bad("truncated name"))?;
        out.push((String::from_utf8_lossy(name).into_owned(), method, needed));
        o += 46 + n + m + k;
    }
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn names_are_checked() {
        assert!(check_name("binaries/linux64/TrilayerActuator.so").is_none());
        assert!(check_name("./modelDescription.xml").is_some());
        assert!(check_name("/abs").is_some());
        assert!(check_name("a\\b").is_some());
        assert!(check_name("a//b").is_some());
        assert!(check_name("a/../b").is_some());
    }

    #[test]
    fn archive_is_deflate_without_zip64_and_reproducible() {
        let entries = vec![
            Entry {
                name: "modelDescription.xml".into(),
                data: b"<x/>".repeat(100),
                executable: false,
            },
            Entry {
                name: "binaries/linux64/M.so".into(),
                data: vec![0u8; 5000],
                executable: true,
            },
        ];
        let a = zip_bytes(&entries).unwrap();
        let b = zip_bytes(&entries).unwrap();
        assert_eq!(a, b, "same inputs, same bytes");
        let cd = central_directory(&a).unwrap();
        assert_eq!(cd.len(), 2);
        for (name, method, needed) in cd {
            assert_eq!(method, 8, "{name}: deflate");
            assert!(
                needed <= 20,
                "{name}: version needed {needed} > 2.0 (zip64?)"
            );
        }
    }
}
