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
    BoundedFile::open(path, max_bytes)?.read_rest(Vec::new(), &crate::progress::Progress::hidden())
}

/// How many bytes the loaders read from files on this thread: lets a test prove that a
/// refusal came from a file's header alone.
#[cfg(test)]
pub(crate) mod counter {
    use std::cell::Cell;

    thread_local! {
        static READ: Cell<u64> = const { Cell::new(0) };
    }

    pub(crate) fn add(n: usize) {
        READ.with(|r| r.set(r.get() + n as u64));
    }

    /// The bytes read on this thread so far.
    pub(crate) fn bytes_read() -> u64 {
        READ.with(Cell::get)
    }
}

/// A regular file of at most a stated size, opened so that its first bytes (a header) can be
/// read and judged before the rest is: [`BoundedFile::head`], then [`BoundedFile::read_rest`].
pub(crate) struct BoundedFile {
    file: std::fs::File,
    path: std::path::PathBuf,
    len: u64,
    max_bytes: u64,
}

/// How much [`BoundedFile::read_rest`] reads between two progress updates.
const CHUNK: u64 = 8 << 20;

impl BoundedFile {
    /// Opens `path`, refusing anything but a regular file of at most `max_bytes`.
    pub(crate) fn open(path: &Path, max_bytes: u64) -> Result<Self> {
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
        Ok(BoundedFile {
            file,
            path: path.to_path_buf(),
            len: meta.len(),
            max_bytes,
        })
    }

    /// The file's size when it was opened.
    pub(crate) fn len(&self) -> u64 {
        self.len
    }

    /// Reads the file's first `n` bytes (fewer when the file is shorter); call it once,
    /// before [`BoundedFile::read_rest`].
    pub(crate) fn head(&mut self, n: usize) -> Result<Vec<u8>> {
        let mut head = Vec::with_capacity(n.min(self.len as usize));
        (&self.file)
            .take(n as u64)
            .read_to_end(&mut head)
            .map_err(|e| Error::io(&self.path, e))?;
        #[cfg(test)]
        counter::add(head.len());
        Ok(head)
    }

    /// The whole file: `head` (what [`BoundedFile::head`] gave, or nothing) followed by the
    /// rest, read in chunks that advance `progress`.
    pub(crate) fn read_rest(
        self,
        mut bytes: Vec<u8>,
        progress: &crate::progress::Progress,
    ) -> Result<Vec<u8>> {
        let path = &self.path;
        if self.len.saturating_sub(bytes.len() as u64) >= PARALLEL_FROM {
            return self.read_rest_in_parallel(bytes, progress);
        }
        // The size can change under us: read at most one byte past the limit to notice.
        bytes.reserve_exact((self.len as usize).saturating_sub(bytes.len()));
        let mut rest = (&self.file).take((self.max_bytes + 1).saturating_sub(bytes.len() as u64));
        loop {
            let got = rest
                .by_ref()
                .take(CHUNK)
                .read_to_end(&mut bytes)
                .map_err(|e| Error::io(path, e))?;
            #[cfg(test)]
            counter::add(got);
            progress.add(got as u64);
            if got == 0 {
                break;
            }
        }
        if bytes.len() as u64 > self.max_bytes {
            return Err(Error::io(
                path,
                std::io::Error::other("the file grew past the size limit"),
            ));
        }
        Ok(bytes)
    }
}

impl BoundedFile {
    /// [`BoundedFile::read_rest`] of a large file: the rest read in chunks at their offsets
    /// on all cores into a zeroed buffer (fresh pages from the system, not written twice),
    /// so the copies out of the page cache and the page faults of the new buffer share the
    /// cores. A file that shrank fails (a chunk reads short), one that grew too (a byte past
    /// the size it had when opened).
    fn read_rest_in_parallel(
        self,
        head: Vec<u8>,
        progress: &crate::progress::Progress,
    ) -> Result<Vec<u8>> {
        use rayon::prelude::*;
        use std::os::unix::fs::FileExt;
        let path = &self.path;
        let len = self.len as usize;
        let start = head.len();
        let mut bytes = vec![0u8; len];
        bytes[..start].copy_from_slice(&head);
        drop(head);
        let file = &self.file;
        bytes[start..]
            .par_chunks_mut(CHUNK as usize)
            .enumerate()
            .try_for_each(|(k, chunk)| {
                let at = start as u64 + k as u64 * CHUNK;
                file.read_exact_at(chunk, at)?;
                progress.add(chunk.len() as u64);
                Ok(())
            })
            .map_err(|e: std::io::Error| {
                let e = if e.kind() == std::io::ErrorKind::UnexpectedEof {
                    std::io::Error::other("the file shrank while it was read")
                } else {
                    e
                };
                Error::io(path, e)
            })?;
        #[cfg(test)]
        counter::add(len - start);
        let mut past = [0u8; 1];
        let grew = file
            .read_at(&mut past, len as u64)
            .map_err(|e| Error::io(path, e))?;
        if grew > 0 {
            return Err(Error::io(
                path,
                std::io::Error::other("the file grew while it was read"),
            ));
        }
        Ok(bytes)
    }
}

/// From how many bytes left to read [`BoundedFile::read_rest`] reads on all cores.
const PARALLEL_FROM: u64 = 32 << 20;

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_large_file_read_on_all_cores_is_the_file() {
        let dir = std::env::temp_dir().join(format!("blinn-phong-files-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let path = dir.join("big.bin");
        // Not a multiple of the chunk, every byte telling where it is.
        let n = PARALLEL_FROM as usize + 3 * CHUNK as usize + 12_345;
        let data: Vec<u8> = (0..n).map(|i| (i % 251) as u8 ^ (i >> 20) as u8).collect();
        std::fs::write(&path, &data).unwrap();
        let mut f = BoundedFile::open(&path, u64::MAX).unwrap();
        let head = f.head(1000).unwrap();
        let p = crate::progress::Progress::hidden();
        let read = f.read_rest(head, &p).unwrap();
        assert!(read == data, "the bytes read differ from the file");
        assert_eq!(p.done(), (n - 1000) as u64);
        let _ = std::fs::remove_dir_all(&dir);
    }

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
