//! The FMU archive (FMI 2.0 §2.3): a zip with '/' separators, no leading "./" or "/",
//! deflate only, no zip64 (version needed to extract ≤ 2.0), no links, no directory
//! entries, a fixed modification time so that the same inputs give the same bytes.

use std::io::{Cursor, Read, Write};
use std::path::Path;

use zip::write::SimpleFileOptions;
use zip::{CompressionMethod, DateTime, ZipArchive, ZipWriter};

use crate::model_description::GENERATION_DATE_AND_TIME;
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
    let time = zip_time(GENERATION_DATE_AND_TIME)?;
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

/// The entries' modification time: `YYYY-MM-DDThh:mm:ssZ` (the modelDescription's
/// generationDateAndTime) as a zip (DOS) time.
fn zip_time(iso: &str) -> Result<DateTime> {
    let bad = || Error::Check(format!("zip time: {iso:?} is not YYYY-MM-DDThh:mm:ssZ"));
    let field = |at: usize, len: usize| -> Result<u16> {
        iso.get(at..at + len)
            .and_then(|s| s.parse().ok())
            .ok_or_else(bad)
    };
    let small = |at: usize| field(at, 2).map(|x| x as u8);
    DateTime::from_date_and_time(
        field(0, 4)?,
        small(5)?,
        small(8)?,
        small(11)?,
        small(14)?,
        small(17)?,
    )
    .map_err(|e| Error::Check(format!("zip time {iso:?}: {e}")))
}

/// Write the archive to `path`.
pub fn write_fmu(path: &Path, entries: &[Entry]) -> Result<()> {
    let bytes = zip_bytes(entries)?;
    write_file(path, bytes)
}

/// Read the archive back with `zip::ZipArchive` and check it against `entries` and FMI 2.0
/// §2.3: the same files in the same order, each a plain file (no directory, no link, not
/// encrypted) with an allowed name, stored or deflated, no zip64 anywhere (so version
/// needed to extract ≤ 2.0), and contents equal to what was written (the reader checks
/// each CRC-32 too).
pub fn verify(bytes: &[u8], entries: &[Entry]) -> Result<()> {
    let fail = |m: String| Error::Check(format!("the FMU zip: {m}"));
    let mut zip = ZipArchive::new(Cursor::new(bytes)).map_err(|e| fail(e.to_string()))?;
    if zip.zip64_comment().is_some() {
        return Err(fail("has a zip64 end-of-central-directory record".into()));
    }
    if zip.len() != entries.len() {
        return Err(fail(format!(
            "{} entries, {} written",
            zip.len(),
            entries.len()
        )));
    }
    for (k, want) in entries.iter().enumerate() {
        let mut f = zip.by_index(k).map_err(|e| fail(e.to_string()))?;
        let name = f.name().to_string();
        if name != want.name {
            return Err(fail(format!(
                "entry {k} is {name:?}, {:?} written",
                want.name
            )));
        }
        if let Some(why) = check_name(&name) {
            return Err(fail(format!("entry {name:?} {why}")));
        }
        if !f.is_file() || f.encrypted() {
            return Err(fail(format!("{name} is not a plain file")));
        }
        if !matches!(
            f.compression(),
            CompressionMethod::Stored | CompressionMethod::Deflated
        ) {
            return Err(fail(format!(
                "{name}: compression {} (only store/deflate allowed)",
                f.compression()
            )));
        }
        if has_zip64_field(f.extra_data().unwrap_or_default()) {
            return Err(fail(format!("{name} has a zip64 extra field")));
        }
        let mut data = Vec::with_capacity(want.data.len());
        f.read_to_end(&mut data)
            .map_err(|e| fail(format!("{name}: {e}")))?;
        if data != want.data {
            return Err(fail(format!("{name} reads back other bytes than written")));
        }
    }
    Ok(())
}

/// Whether an extra-field block (id, size, data records) holds the zip64 field (id 1).
fn has_zip64_field(mut extra: &[u8]) -> bool {
    while let [a, b, c, d, rest @ ..] = extra {
        if u16::from_le_bytes([*a, *b]) == 0x0001 {
            return true;
        }
        extra = rest
            .get(usize::from(u16::from_le_bytes([*c, *d]))..)
            .unwrap_or_default();
    }
    false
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
        verify(&a, &entries).unwrap();
        let mut zip = ZipArchive::new(Cursor::new(&a)).unwrap();
        for k in 0..2 {
            assert_eq!(
                zip.by_index(k).unwrap().compression(),
                CompressionMethod::Deflated
            );
        }
    }

    #[test]
    fn the_zip_time_is_the_generation_time() {
        let t = zip_time("2026-12-14T00:00:00Z").unwrap();
        assert_eq!((t.year(), t.month(), t.day(), t.hour()), (2026, 12, 14, 0));
        assert!(zip_time("2026-13-14T00:00:00Z").is_err());
        assert!(zip_time("yesterday").is_err());
        zip_time(GENERATION_DATE_AND_TIME).unwrap();
    }

    #[test]
    fn verify_refuses_what_was_not_written() {
        let entry = |name: &str, data: &[u8]| Entry {
            name: name.into(),
            data: data.to_vec(),
            executable: false,
        };
        let bytes = zip_bytes(&[entry("a.txt", b"one")]).unwrap();
        let e = verify(&bytes, &[entry("a.txt", b"two")]).unwrap_err();
        assert!(e.to_string().contains("other bytes"), "{e}");
        let e = verify(&bytes, &[entry("b.txt", b"one")]).unwrap_err();
        assert!(e.to_string().contains("\"b.txt\" written"), "{e}");
        assert!(verify(b"not a zip", &[]).is_err());
        assert!(has_zip64_field(&[9, 0, 1, 0, 7, 1, 0, 0, 0]));
        assert!(!has_zip64_field(&[9, 0, 1, 0, 7, 2, 0, 0, 0]));
    }
}
