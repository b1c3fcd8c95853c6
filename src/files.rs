//! Reading input files with a bound: only regular files, and never more than a stated size,
//! so `/dev/zero` or a multi-gigabyte mistake is refused instead of filling memory.

use std::io::Read;
use std::path::Path;

use crate::error::{Error, Result};

/// The largest scene or MTL file read (scene files are a few kilobytes).
pub(crate) const MAX_TEXT_FILE_BYTES: u64 = 16 << 20;

/// The largest OBJ file read (about 20 million triangles).
pub(crate) const MAX_MESH_FILE_BYTES: u64 = 2 << 30;

/// Reads the regular file at `path` if it holds at most `max_bytes`.
pub(crate) fn read_bounded(path: &Path, max_bytes: u64) -> Result<Vec<u8>> {
    let file = std::fs::File::open(path).map_err(|e| Error::io(path, e))?;
    let meta = file.metadata().map_err(|e| Error::io(path, e))?;
    if !meta.is_file() {
        return Err(Error::io(path, std::io::Error::other("not a regular file")));
    }
    if meta.len() > max_bytes {
        return Err(Error::io(
            path,
            std::io::Error::other(format!(
                "{} bytes exceed the limit of {max_bytes}",
                meta.len()
            )),
        ));
    }
    // The size can change under us: read at most one byte past the limit to notice.
    let mut bytes = Vec::with_capacity(meta.len() as usize);
    file.take(max_bytes + 1)
        .read_to_end(&mut bytes)
        .map_err(|e| Error::io(path, e))?;
    if bytes.len() as u64 > max_bytes {
        return Err(Error::io(
            path,
            std::io::Error::other("the file grew past the size limit"),
        ));
    }
    Ok(bytes)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn device_files_and_directories_are_refused() {
        let err = read_bounded(Path::new("/dev/zero"), 1 << 20)
            .unwrap_err()
            .to_string();
        assert!(
            err.contains("/dev/zero") && err.contains("not a regular file"),
            "{err}"
        );
        assert!(read_bounded(Path::new("/"), 1 << 20).is_err());
    }

    #[test]
    fn size_limit_is_enforced() {
        let path = std::env::temp_dir().join(format!("bp-bounded-{}", std::process::id()));
        std::fs::write(&path, [7u8; 100]).unwrap();
        assert_eq!(read_bounded(&path, 100).unwrap().len(), 100);
        let err = read_bounded(&path, 99).unwrap_err().to_string();
        assert!(err.contains("100 bytes exceed the limit of 99"), "{err}");
        std::fs::remove_file(&path).unwrap();
    }
}
