//! Where the S key's screenshots go: `blinn-phong-screenshot-N.png`, N counting from 1 past
//! the files already there, in `BLINN_PHONG_SCREENSHOT_DIR` or the current directory.

use std::path::PathBuf;

/// The environment variable naming the screenshot directory.
pub(crate) const SCREENSHOT_DIR_ENV: &str = "BLINN_PHONG_SCREENSHOT_DIR";

/// `BLINN_PHONG_SCREENSHOT_DIR` when set and not empty, else the current directory (`.`).
pub(crate) fn screenshot_dir_from_env() -> PathBuf {
    match std::env::var_os(SCREENSHOT_DIR_ENV) {
        Some(dir) if !dir.is_empty() => PathBuf::from(dir),
        _ => PathBuf::from("."),
    }
}

/// Numbers the screenshots of one viewer session.
#[derive(Clone, Debug)]
pub(crate) struct Screenshots {
    dir: PathBuf,
    next: u32,
}

impl Screenshots {
    /// Screenshots into `dir`, starting at number 1.
    pub(crate) fn new(dir: PathBuf) -> Self {
        Screenshots { dir, next: 1 }
    }

    /// The next free path, `blinn-phong-screenshot-N.png` with the smallest N not yet used
    /// by this session nor taken by an existing file.
    pub(crate) fn next_path(&mut self) -> PathBuf {
        loop {
            let path = self
                .dir
                .join(format!("blinn-phong-screenshot-{}.png", self.next));
            self.next += 1;
            if !path.exists() {
                return path;
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn numbers_skip_existing_files() {
        let dir = std::env::temp_dir().join(format!("bp-shots-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        std::fs::write(dir.join("blinn-phong-screenshot-1.png"), b"x").unwrap();
        let mut shots = Screenshots::new(dir.clone());
        assert_eq!(shots.next_path(), dir.join("blinn-phong-screenshot-2.png"));
        assert_eq!(shots.next_path(), dir.join("blinn-phong-screenshot-3.png"));
        std::fs::remove_dir_all(&dir).unwrap();
    }
}
