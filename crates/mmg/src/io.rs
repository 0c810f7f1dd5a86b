//! Reading input files with bounded resources, for every crate of the workspace.
//!
//! It lives in the bottom layer so that vessel files (here), cell libraries (`cgtc-cells`),
//! scenarios (`cgtc-planner`) and rudder schedules (the CLI) are all read the same way: only
//! regular files (a FIFO would block forever, a device such as `/dev/zero` never ends, a
//! directory is not text), never more than a stated number of bytes (the file is read through a
//! `take` of one byte more than the limit, so a file that grows while it is read cannot exhaust
//! memory either), as UTF-8.
//!
//! **Byte-order mark:** a leading UTF-8 BOM (`EF BB BF`, written by some Windows editors) is
//! accepted and removed; it is not part of RON and nothing else about the text changes.

use std::io::Read as _;
use std::path::Path;
use std::sync::Arc;

/// The UTF-8 byte-order mark.
pub const UTF8_BOM: char = '\u{feff}';

/// Largest vessel, scenario or rudder-schedule file (bytes): 16 MiB. The bundled vessels are
/// ~3 KB and the bundled scenarios under 20 KB; 16 MiB still holds ~500 000 schedule commands
/// or obstacles, so the limit stops only runaway inputs (a device, a mistaken path, a generated
/// file gone wrong) from being read into memory.
pub const MAX_INPUT_FILE_BYTES: u64 = 16 * 1024 * 1024;

/// Largest cell-library file (bytes): 64 MiB. The bundled library (136 cells × 61 samples) is
/// 1.3 MB; the sample bound of `cgtc-cells` (400 000 track samples) is ~60 MB of RON. Even a
/// file of nothing but two-byte numbers (`0,`) parses into at most 256 MB of floats.
pub const MAX_LIBRARY_FILE_BYTES: u64 = 64 * 1024 * 1024;

/// Why a file could not be read.
///
/// [`ReadError::Io`] keeps the operating system's error: `source()` is that `std::io::Error`
/// (shared through an `Arc`, so that the error stays `Clone`). Equality compares it by its kind
/// and message (`std::io::Error` has no `PartialEq`), so two reads of the same missing file give
/// equal errors.
#[derive(Debug, Clone)]
#[non_exhaustive]
pub enum ReadError {
    /// The operating system refused (missing file, no permission, …).
    Io {
        /// The path, as given.
        path: String,
        /// The operating system's error.
        source: Arc<std::io::Error>,
    },
    /// Not a regular file (a FIFO, a device, a socket, a directory).
    NotRegular {
        /// The path, as given.
        path: String,
        /// What it is instead (`a directory`, `a FIFO`, …).
        kind: &'static str,
    },
    /// Larger than the limit.
    TooLarge {
        /// The path, as given.
        path: String,
        /// The limit (bytes).
        limit_bytes: u64,
    },
    /// Not UTF-8 text.
    NotUtf8 {
        /// The path, as given.
        path: String,
        /// Offset of the first invalid byte.
        offset: usize,
    },
}

// Written out rather than derived: thiserror's source would be the `Arc`, and a caller
// downcasting the source to `std::io::Error` would not find it.
impl std::fmt::Display for ReadError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            ReadError::Io { path, source } => write!(f, "cannot read {path}: {source}"),
            ReadError::NotRegular { path, kind } => write!(
                f,
                "cannot read {path}: it is {kind}, not a regular file; give the path of a file"
            ),
            ReadError::TooLarge { path, limit_bytes } => write!(
                f,
                "cannot read {path}: larger than the limit of {limit_bytes} bytes for this kind of file"
            ),
            ReadError::NotUtf8 { path, offset } => write!(
                f,
                "cannot read {path}: not UTF-8 text (invalid byte at offset {offset})"
            ),
        }
    }
}

impl std::error::Error for ReadError {
    fn source(&self) -> Option<&(dyn std::error::Error + 'static)> {
        match self {
            ReadError::Io { source, .. } => Some(&**source),
            _ => None,
        }
    }
}

impl PartialEq for ReadError {
    fn eq(&self, other: &Self) -> bool {
        use ReadError::{Io, NotRegular, NotUtf8, TooLarge};
        match (self, other) {
            (Io { path: a, source: x }, Io { path: b, source: y }) => {
                a == b && x.kind() == y.kind() && x.to_string() == y.to_string()
            }
            (NotRegular { path: a, kind: x }, NotRegular { path: b, kind: y }) => a == b && x == y,
            (
                TooLarge {
                    path: a,
                    limit_bytes: x,
                },
                TooLarge {
                    path: b,
                    limit_bytes: y,
                },
            ) => a == b && x == y,
            (NotUtf8 { path: a, offset: x }, NotUtf8 { path: b, offset: y }) => a == b && x == y,
            _ => false,
        }
    }
}

fn kind_of(ft: &std::fs::FileType) -> &'static str {
    #[cfg(unix)]
    {
        use std::os::unix::fs::FileTypeExt as _;
        if ft.is_fifo() {
            return "a FIFO (named pipe)";
        }
        if ft.is_char_device() {
            return "a character device";
        }
        if ft.is_block_device() {
            return "a block device";
        }
        if ft.is_socket() {
            return "a socket";
        }
    }
    if ft.is_dir() {
        "a directory"
    } else {
        "not a regular file"
    }
}

/// Reads the regular file at `path` as UTF-8 text of at most `max_bytes` bytes, with a leading
/// byte-order mark removed. FIFOs, devices, sockets and directories are refused before they are
/// opened (so a FIFO cannot block), and the size is checked again while reading.
pub fn read_text_file(path: &Path, max_bytes: u64) -> Result<String, ReadError> {
    let shown = path.display().to_string();
    let io = |e: std::io::Error| ReadError::Io {
        path: shown.clone(),
        source: Arc::new(e),
    };
    // `metadata` follows symbolic links, so a link to a FIFO is refused as a FIFO.
    let meta = std::fs::metadata(path).map_err(io)?;
    let ft = meta.file_type();
    if !ft.is_file() {
        return Err(ReadError::NotRegular {
            path: shown,
            kind: kind_of(&ft),
        });
    }
    if meta.len() > max_bytes {
        return Err(ReadError::TooLarge {
            path: shown,
            limit_bytes: max_bytes,
        });
    }
    let file = std::fs::File::open(path).map_err(io)?;
    let mut bytes = Vec::with_capacity(usize::try_from(meta.len()).unwrap_or(0));
    file.take(max_bytes.saturating_add(1))
        .read_to_end(&mut bytes)
        .map_err(io)?;
    if bytes.len() as u64 > max_bytes {
        return Err(ReadError::TooLarge {
            path: shown,
            limit_bytes: max_bytes,
        });
    }
    let mut text = String::from_utf8(bytes).map_err(|e| ReadError::NotUtf8 {
        path: shown,
        offset: e.utf8_error().valid_up_to(),
    })?;
    if text.starts_with(UTF8_BOM) {
        text.drain(..UTF8_BOM.len_utf8());
    }
    Ok(text)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn check(bytes: &[u8], limit: u64, expected: Result<&str, &str>) {
        let dir = std::env::temp_dir().join(format!("cgtc-mmg-io-{}", std::process::id()));
        std::fs::create_dir_all(&dir).expect("temp dir");
        let path = dir.join(format!("f-{}-{limit}.txt", bytes.len()));
        std::fs::write(&path, bytes).expect("write");
        let got = read_text_file(&path, limit);
        let _ = std::fs::remove_file(&path);
        match (got, expected) {
            (Ok(t), Ok(e)) => assert_eq!(t, e),
            (Err(e), Err(needle)) => assert!(e.to_string().contains(needle), "{e}"),
            (got, exp) => panic!("{got:?} != {exp:?}"),
        }
    }

    #[test]
    fn reads_text_with_limits_and_bom() {
        check(b"abc", 3, Ok("abc"));
        check(b"abcd", 3, Err("larger than the limit of 3 bytes"));
        check(b"\xef\xbb\xbfRon()", 100, Ok("Ron()"));
        check(
            b"a\xffb",
            100,
            Err("not UTF-8 text (invalid byte at offset 1)"),
        );
        check(b"", 0, Ok(""));
    }

    #[test]
    fn refuses_directories_and_devices() {
        let dir = std::env::temp_dir();
        let e = read_text_file(&dir, 10).expect_err("a directory");
        assert!(e.to_string().contains("a directory"), "{e}");
        #[cfg(unix)]
        {
            let e = read_text_file(Path::new("/dev/zero"), 10).expect_err("a device");
            assert!(e.to_string().contains("character device"), "{e}");
        }
    }
}
