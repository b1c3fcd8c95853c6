//! Writing images and reports atomically: a failure leaves no partial file and never
//! touches an existing one; a reader sees the old file or the whole new one.
//!
//! On Linux the bytes go to an anonymous file (`O_TMPFILE`) in the destination's
//! directory, which is only given a name once complete, with `linkat` from
//! `/proc/self/fd/N`: straight to the destination when none exists (`linkat` never
//! replaces a file), otherwise to a temporary `.NAME.PID.N.tmp` that is then renamed onto
//! the destination. A process killed while writing (a big image takes a while) leaves
//! nothing behind: the kernel frees the anonymous file. The only window in which a kill
//! leaves a named temporary file is between that `linkat` and the `rename` when an
//! existing file is replaced: two syscalls, not the whole write.
//!
//! Where `O_TMPFILE` is unsupported (some filesystems, kernels before 3.11, other systems)
//! or `/proc` is not mounted, the bytes are written to the named temporary file itself
//! and renamed, so a kill during the write leaves that file.
//!
//! Nothing is fsynced: the outputs are atomic for readers and against a process that
//! dies, not durable against a crash of the whole system (as a compiler's or `convert`'s
//! outputs are not). Every output here can be made again by running the command again,
//! and an fsync per file waits for the disk: on a busy one it was the slowest step of a
//! cold `render` (see BENCHMARKS.md, cold start).

use std::io::Write;
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicU64, Ordering};

use crate::error::{Error, Result};

/// Writes `image` as an 8-bit RGB PNG to `path` atomically.
pub fn write_png(path: &Path, image: &image::RgbaImage) -> Result<()> {
    check_png_path(path)?;
    let bytes = encode_png(image).map_err(|message| Error::Image {
        path: path.into(),
        message,
    })?;
    write_atomically(path, &bytes)
}

/// `image` as the bytes of an 8-bit RGB PNG, compressed with the encoder's fast setting
/// (adaptive filters, fdeflate; what `image` 0.25 picks by default, pinned here so that an
/// upgrade does not slow every render down), the alpha channel dropped without a copy of
/// the RGBA image. `blinn-phong render --timings` shows the encoding time.
pub(crate) fn encode_png(image: &image::RgbaImage) -> std::result::Result<Vec<u8>, String> {
    use image::ImageEncoder;
    use image::codecs::png::{CompressionType, FilterType, PngEncoder};
    let rgb: Vec<u8> = image
        .as_raw()
        .chunks_exact(4)
        .flat_map(|px| [px[0], px[1], px[2]])
        .collect();
    let mut bytes = Vec::new();
    PngEncoder::new_with_quality(&mut bytes, CompressionType::Fast, FilterType::Adaptive)
        .write_image(
            &rgb,
            image.width(),
            image.height(),
            image::ExtendedColorType::Rgb8,
        )
        .map_err(|e| e.to_string())?;
    Ok(bytes)
}

/// An error unless `path` ends in `.png`.
pub(crate) fn check_png_path(path: &Path) -> Result<()> {
    let ext = path
        .extension()
        .and_then(|e| e.to_str())
        .map(str::to_ascii_lowercase);
    if ext.as_deref() != Some("png") {
        return Err(Error::Image {
            path: path.into(),
            message: "output must be a .png file".into(),
        });
    }
    Ok(())
}

/// An error unless the directory `path` is written into exists: the one line names the
/// directory and says to create it (the operating system's "No such file or directory"
/// names neither). Checked before a write, and by `render` before it draws.
pub(crate) fn check_output_dir(path: &Path) -> Result<()> {
    let dir = match path.parent() {
        Some(d) if !d.as_os_str().is_empty() => d,
        _ => return Ok(()),
    };
    match std::fs::metadata(dir) {
        Err(e) if e.kind() == std::io::ErrorKind::NotFound => Err(Error::io(
            path,
            std::io::Error::new(
                std::io::ErrorKind::NotFound,
                format!(
                    "the directory {} does not exist; create it first (mkdir -p {})",
                    dir.display(),
                    dir.display()
                ),
            ),
        )),
        // Not a directory, not readable: the write says so, naming the file.
        _ => Ok(()),
    }
}

/// Writes `bytes` to `path` atomically: through an anonymous file where the system has
/// them, else through a named temporary file in the same directory, then a rename.
pub(crate) fn write_atomically(path: &Path, bytes: &[u8]) -> Result<()> {
    write_with(path, bytes, true).map(|_| ())
}

/// How [`write_with`] wrote a file.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Method {
    /// An `O_TMPFILE` file, named once complete.
    Anonymous,
    /// A named temporary file, renamed once complete.
    Named,
}

/// Makes the temporary names of one process unique, for writers on several threads.
static TEMPORARIES: AtomicU64 = AtomicU64::new(0);

/// [`write_atomically`], with the anonymous file allowed or not (the fallback's tests).
fn write_with(path: &Path, bytes: &[u8], anonymous: bool) -> Result<Method> {
    check_output_dir(path)?;
    let dir = match path.parent() {
        Some(d) if !d.as_os_str().is_empty() => d.to_path_buf(),
        _ => PathBuf::from("."),
    };
    let name = path.file_name().ok_or_else(|| Error::Image {
        path: path.into(),
        message: "not a file name".into(),
    })?;
    let tmp = dir.join(format!(
        ".{}.{}.{}.tmp",
        name.to_string_lossy(),
        std::process::id(),
        TEMPORARIES.fetch_add(1, Ordering::Relaxed)
    ));
    write_through(path, &dir, &tmp, bytes, anonymous)
}

/// [`write_with`] with the temporary name `tmp` (in `dir`, the directory of `path`).
fn write_through(
    path: &Path,
    dir: &Path,
    tmp: &Path,
    bytes: &[u8],
    anonymous: bool,
) -> Result<Method> {
    if anonymous && write_anonymous(dir, path, tmp, bytes).map_err(|e| Error::io(path, e))? {
        Ok(Method::Anonymous)
    } else {
        write_named(path, tmp, bytes).map_err(|e| Error::io(path, e))?;
        Ok(Method::Named)
    }
}

/// Writes `bytes` to `tmp` and renames it to `path`; removes `tmp` on failure.
fn write_named(path: &Path, tmp: &Path, bytes: &[u8]) -> std::io::Result<()> {
    let result = (|| {
        let mut f = std::fs::File::create(tmp)?;
        f.write_all(bytes)?;
        std::fs::rename(tmp, path)
    })();
    if result.is_err() {
        let _ = std::fs::remove_file(tmp);
    }
    result
}

/// Writes `bytes` to an anonymous file in `dir` and names it `path` (through
/// `tmp` and a rename when `path` exists). `Ok(false)`: anonymous files cannot be made or
/// named here, nothing was left, use [`write_named`]. On failure nothing is left either.
#[cfg(any(target_os = "linux", target_os = "android"))]
fn write_anonymous(dir: &Path, path: &Path, tmp: &Path, bytes: &[u8]) -> std::io::Result<bool> {
    use rustix::fs::{AtFlags, CWD, Mode, OFlags};
    use rustix::io::Errno;
    use std::os::fd::AsRawFd;

    // linkat(AT_EMPTY_PATH) needs CAP_DAC_READ_SEARCH; the /proc link does not.
    if !Path::new("/proc/self/fd").is_dir() {
        return Ok(false);
    }
    let flags = OFlags::WRONLY | OFlags::TMPFILE | OFlags::CLOEXEC;
    let fd = match rustix::fs::openat(CWD, dir, flags, Mode::from_raw_mode(0o666)) {
        Ok(fd) => fd,
        // No O_TMPFILE on this filesystem (EOPNOTSUPP) or kernel (EISDIR, EINVAL).
        Err(Errno::OPNOTSUPP | Errno::ISDIR | Errno::INVAL) => return Ok(false),
        Err(e) => return Err(e.into()),
    };
    let mut file = std::fs::File::from(fd);
    file.write_all(bytes)?;
    let link = format!("/proc/self/fd/{}", file.as_raw_fd());
    let name = |to: &Path| rustix::fs::linkat(CWD, link.as_str(), CWD, to, AtFlags::SYMLINK_FOLLOW);
    match name(path) {
        Ok(()) => return Ok(true),
        Err(Errno::EXIST) => {}
        // Hard links refused here, or /proc not what it seems: the anonymous file goes
        // with `file`, and the named temporary file is written instead.
        Err(_) => return Ok(false),
    }
    match name(tmp) {
        // Left by a killed process that had this process id (containers reuse them).
        Err(Errno::EXIST) => {
            let _ = std::fs::remove_file(tmp);
            name(tmp)?;
        }
        r => r?,
    }
    std::fs::rename(tmp, path).inspect_err(|_| {
        let _ = std::fs::remove_file(tmp);
    })?;
    Ok(true)
}

/// No anonymous files outside Linux: always the named temporary file.
#[cfg(not(any(target_os = "linux", target_os = "android")))]
fn write_anonymous(_: &Path, _: &Path, _: &Path, _: &[u8]) -> std::io::Result<bool> {
    Ok(false)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A fresh directory under the system's temporary directory.
    fn fresh_dir(tag: &str) -> PathBuf {
        let dir = std::env::temp_dir().join(format!("bp-out-{tag}-{}", std::process::id()));
        let _ = std::fs::remove_dir_all(&dir);
        std::fs::create_dir_all(&dir).unwrap();
        dir
    }

    fn listing(dir: &Path) -> Vec<String> {
        let mut v: Vec<String> = std::fs::read_dir(dir)
            .unwrap()
            .filter_map(|e| e.ok())
            .map(|e| e.file_name().to_string_lossy().into_owned())
            .collect();
        v.sort();
        v
    }

    /// Whether this system can make anonymous files in `dir` (it is Linux, the
    /// filesystem has O_TMPFILE and /proc is mounted), so that the first path must be used.
    fn anonymous_supported(dir: &Path) -> bool {
        #[cfg(any(target_os = "linux", target_os = "android"))]
        {
            use rustix::fs::{Mode, OFlags};
            let flags = OFlags::WRONLY | OFlags::TMPFILE | OFlags::CLOEXEC;
            Path::new("/proc/self/fd").is_dir()
                && rustix::fs::openat(rustix::fs::CWD, dir, flags, Mode::from_raw_mode(0o600))
                    .is_ok()
        }
        #[cfg(not(any(target_os = "linux", target_os = "android")))]
        {
            let _ = dir;
            false
        }
    }

    /// Both ways of writing, and the method each must report in `dir`.
    fn methods(dir: &Path) -> [(bool, Method); 2] {
        let first = if anonymous_supported(dir) {
            Method::Anonymous
        } else {
            eprintln!(
                "no O_TMPFILE in {}: only the fallback is tested",
                dir.display()
            );
            Method::Named
        };
        [(true, first), (false, Method::Named)]
    }

    #[test]
    fn unwritable_directory_leaves_nothing() {
        let dir = std::env::temp_dir().join(format!("bp-out-{}", std::process::id()));
        let path = dir.join("missing").join("x.png");
        let img = image::RgbaImage::new(2, 2);
        let err = write_png(&path, &img).unwrap_err().to_string();
        assert!(err.contains("x.png"), "{err}");
        let missing = dir.join("missing").display().to_string();
        assert!(
            err.contains(&format!("the directory {missing} does not exist")),
            "{err}"
        );
        assert!(!path.exists());
        for anonymous in [true, false] {
            let err = write_with(&path, b"x", anonymous).unwrap_err().to_string();
            assert!(err.contains("x.png") && !err.contains('\n'), "{err}");
            assert!(!path.exists());
        }
    }

    #[test]
    fn existing_file_replaced_whole_and_no_temp_left() {
        let dir = fresh_dir("replace");
        let path = dir.join("a.png");
        std::fs::write(&path, b"old").unwrap();
        write_png(
            &path,
            &image::RgbaImage::from_pixel(3, 1, image::Rgba([10, 20, 30, 255])),
        )
        .unwrap();
        let back = image::open(&path).unwrap().into_rgb8();
        assert_eq!(back.get_pixel(2, 0).0, [10, 20, 30]);
        assert_eq!(listing(&dir), ["a.png"]);
        for (anonymous, expected) in methods(&dir) {
            let text = format!("replaced, anonymous {anonymous}");
            assert_eq!(
                write_with(&path, text.as_bytes(), anonymous).unwrap(),
                expected
            );
            assert_eq!(std::fs::read_to_string(&path).unwrap(), text);
            assert_eq!(listing(&dir), ["a.png"], "anonymous {anonymous}");
        }
        std::fs::remove_dir_all(&dir).unwrap();
    }

    #[test]
    fn new_file_written_whole_by_either_path_with_the_same_permissions() {
        let dir = fresh_dir("new");
        let mut modes = Vec::new();
        for (anonymous, expected) in methods(&dir) {
            let path = dir.join(format!("{anonymous}.txt"));
            let bytes = vec![b'a' + u8::from(anonymous); 100_000];
            assert_eq!(write_with(&path, &bytes, anonymous).unwrap(), expected);
            assert_eq!(std::fs::read(&path).unwrap(), bytes);
            modes.push(std::fs::metadata(&path).unwrap().permissions());
        }
        assert_eq!(
            modes[0], modes[1],
            "O_TMPFILE and the fallback give other modes"
        );
        assert_eq!(listing(&dir), ["false.txt", "true.txt"]);
        std::fs::remove_dir_all(&dir).unwrap();
    }

    #[test]
    fn failed_rename_keeps_the_existing_entry_and_leaves_no_temporary_file() {
        // A directory in the way: the rename onto it fails, after the bytes are written.
        let dir = fresh_dir("in-the-way");
        let path = dir.join("out.png");
        std::fs::create_dir(&path).unwrap();
        std::fs::write(path.join("keep"), b"kept").unwrap();
        for (anonymous, _) in methods(&dir) {
            let err = write_with(&path, b"new", anonymous)
                .unwrap_err()
                .to_string();
            assert!(err.contains("out.png") && !err.contains('\n'), "{err}");
            assert_eq!(listing(&dir), ["out.png"], "anonymous {anonymous}");
            assert_eq!(std::fs::read(path.join("keep")).unwrap(), b"kept");
        }
        std::fs::remove_dir_all(&dir).unwrap();
    }

    #[test]
    fn stale_temporary_name_is_replaced() {
        // A temporary file left by a killed process that had this process id.
        let dir = fresh_dir("stale");
        let path = dir.join("s.txt");
        let tmp = dir.join(".s.txt.1.0.tmp");
        std::fs::write(&path, b"old").unwrap();
        for (anonymous, expected) in methods(&dir) {
            std::fs::write(&tmp, b"stale").unwrap();
            let method = write_through(&path, &dir, &tmp, b"fresh", anonymous).unwrap();
            assert_eq!(method, expected);
            assert_eq!(std::fs::read(&path).unwrap(), b"fresh");
            assert_eq!(listing(&dir), ["s.txt"], "anonymous {anonymous}");
        }
        std::fs::remove_dir_all(&dir).unwrap();
    }

    #[test]
    fn wrong_extension_refused() {
        let path = std::env::temp_dir().join("bp-never.jpg");
        assert!(write_png(&path, &image::RgbaImage::new(1, 1)).is_err());
        assert!(!path.exists());
    }
}
