//! Reading input files with a size cap.
//!
//! Every file `cgda` reads (time series, tasks, scenes, URDFs, libraries,
//! solutions, sweep grids and parts) goes through [`read_text`] or
//! [`read_bytes`]. They read at most [`MAX_INPUT_BYTES`] and refuse a file
//! that holds more, so that a wrong path such as `/dev/zero` or a runaway
//! log is an error naming the file and the limit, never a read that grows
//! until memory runs out.
//!
//! The cap is far above any real input: the largest file the project
//! writes itself is a sweep's results over a large grid (about 100 bytes a
//! run) or a long YARP log (about 200 bytes a sample: 64 MiB is four days
//! of 100 Hz samples of TEO's 6 joints).

use std::io::Read;
use std::path::Path;

use crate::error::{Error, Result};

/// The most bytes one input file may hold: 256 MiB.
pub const MAX_INPUT_BYTES: u64 = 256 * 1024 * 1024;

/// Reads at most [`MAX_INPUT_BYTES`] of `path`.
///
/// # Errors
/// [`Error::Io`] if the file cannot be read; [`Error::InputTooLarge`] if
/// it holds more than the cap.
pub fn read_bytes(path: &Path) -> Result<Vec<u8>> {
    read_capped(path, MAX_INPUT_BYTES)
}

/// Reads `path` as UTF-8 text, at most [`MAX_INPUT_BYTES`].
///
/// # Errors
/// As [`read_bytes`]; [`Error::Io`] (kind `InvalidData`) for text that is
/// not UTF-8.
pub fn read_text(path: &Path) -> Result<String> {
    let bytes = read_bytes(path)?;
    String::from_utf8(bytes).map_err(|e| {
        Error::io(
            path,
            std::io::Error::new(
                std::io::ErrorKind::InvalidData,
                format!(
                    "not UTF-8 text (byte {} is not valid); expected a text file",
                    e.utf8_error().valid_up_to()
                ),
            ),
        )
    })
}

fn read_capped(path: &Path, limit: u64) -> Result<Vec<u8>> {
    let file = std::fs::File::open(path).map_err(|e| Error::io(path, e))?;
    let mut bytes = Vec::new();
    // One byte past the cap tells a file of exactly the cap from a larger one.
    file.take(limit + 1)
        .read_to_end(&mut bytes)
        .map_err(|e| Error::io(path, e))?;
    if bytes.len() as u64 > limit {
        return Err(Error::InputTooLarge {
            path: path.to_owned(),
            limit_bytes: limit,
        });
    }
    Ok(bytes)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_file_of_exactly_the_cap_is_read_and_one_byte_more_is_refused() {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("f");
        std::fs::write(&path, b"abcd").unwrap();
        assert_eq!(read_capped(&path, 4).unwrap(), b"abcd");
        let err = read_capped(&path, 3).unwrap_err();
        assert!(
            matches!(err, Error::InputTooLarge { limit_bytes: 3, .. }),
            "{err}"
        );
        assert!(err.to_string().contains("more than 3 bytes"), "{err}");
    }

    #[cfg(unix)]
    #[test]
    fn an_endless_device_is_refused_at_the_cap() {
        let err = read_capped(Path::new("/dev/zero"), 1 << 20).unwrap_err();
        assert!(matches!(err, Error::InputTooLarge { .. }), "{err}");
    }

    #[test]
    fn text_that_is_not_utf8_names_the_byte() {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("f");
        std::fs::write(&path, b"ab\xffcd").unwrap();
        let err = read_text(&path).unwrap_err();
        assert!(err.to_string().contains("byte 2"), "{err}");
    }
}
