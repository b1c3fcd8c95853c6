//! The per-scene tolerances: `check.toml` in the baseline folder.
//!
//! ```toml
//! # tests/baselines/check.toml
//! [scene.textured-crate]      # the scene's file stem, as its baseline's name
//! share_over_2_lsb = 0.002
//! max_abs_lsb = 80
//! ```
//!
//! Each `[scene.NAME]` table sets limits by the names of the metrics (those of
//! [`super::Limits`]); a limit it sets replaces the default and the command line's for that
//! scene only. The manifest lives beside the baselines rather than in the scene files
//! because the tolerances belong to the baselines (how and where they were rendered): the
//! scene files stay what `render` reads, and a baseline folder moves with its tolerances.

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

use serde::Deserialize;

use super::Limits;
use crate::error::{Error, Result};

/// The manifest's file name in the baseline folder.
pub(crate) const FILE_NAME: &str = "check.toml";

/// The parsed manifest: limits by scene name.
#[derive(Debug, Clone, Default, PartialEq, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub(crate) struct Manifest {
    scene: BTreeMap<String, Limits>,
    #[serde(skip)]
    path: PathBuf,
}

impl Manifest {
    /// `DIR/check.toml`, or an empty manifest when there is none.
    pub(crate) fn load(baseline_dir: &Path) -> Result<Manifest> {
        let path = baseline_dir.join(FILE_NAME);
        if !path.exists() {
            return Ok(Manifest::default());
        }
        let bytes = crate::files::read_bounded(&path, crate::files::MAX_TEXT_FILE_BYTES)?;
        let text = String::from_utf8(bytes).map_err(|_| Error::Scene {
            path: path.clone(),
            message: "not UTF-8 text".into(),
        })?;
        Manifest::parse(&text, &path)
    }

    /// The manifest in `text` (read from `path`, for messages).
    pub(crate) fn parse(text: &str, path: &Path) -> Result<Manifest> {
        let mut manifest: Manifest = toml::from_str(text).map_err(|e| Error::Scene {
            path: path.to_path_buf(),
            message: crate::scene::condense_toml_error(text, &e),
        })?;
        for (name, limits) in &manifest.scene {
            limits
                .validate(&format!("scene.{name}."))
                .map_err(|e| Error::Scene {
                    path: path.to_path_buf(),
                    message: e.to_string(),
                })?;
        }
        manifest.path = path.to_path_buf();
        Ok(manifest)
    }

    /// The limits the manifest sets for the scene `name` (none set when it has no table).
    pub(crate) fn limits(&self, name: &str) -> Limits {
        self.scene.get(name).copied().unwrap_or_default()
    }

    /// Fails when a table names a scene that is not among `names` (a typo would otherwise
    /// leave the tolerances it means unused).
    pub(crate) fn check_names<'a>(&self, names: impl IntoIterator<Item = &'a str>) -> Result<()> {
        let names: Vec<&str> = names.into_iter().collect();
        match self.scene.keys().find(|k| !names.contains(&k.as_str())) {
            Some(unknown) => Err(Error::Scene {
                path: self.path.clone(),
                message: format!("[scene.{unknown}] names no scene being checked"),
            }),
            None => Ok(()),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn tables_set_limits_by_metric_name() {
        let text = "[scene.crate]\nshare_over_2_lsb = 0.002\nmax_abs_lsb = 80\n[scene.torus]\n";
        let m = Manifest::parse(text, Path::new("b/check.toml")).unwrap();
        let crate_ = m.limits("crate");
        assert_eq!(crate_.share_over_2_lsb, Some(0.002));
        assert_eq!(crate_.max_abs_lsb, Some(80));
        assert_eq!(crate_.rmse_lsb, None);
        assert_eq!(m.limits("torus"), Limits::default());
        assert_eq!(m.limits("other"), Limits::default());
        m.check_names(["crate", "torus", "x"]).unwrap();
        let e = m.check_names(["crate"]).unwrap_err().to_string();
        assert_eq!(
            e,
            "b/check.toml: [scene.torus] names no scene being checked"
        );
    }

    #[test]
    fn bad_manifests_name_the_key() {
        let path = Path::new("check.toml");
        for (text, mention) in [
            ("[scene.a]\nrmse = 1.0\n", "rmse"),
            ("[scene.a]\nrmse_lsb = -1.0\n", "scene.a.rmse_lsb"),
            ("[scene.a]\nmax_abs_lsb = 300\n", "line 2, column 15"),
            ("[scenes.a]\n", "scenes"),
            ("[scene.a\n", "table"),
        ] {
            let e = Manifest::parse(text, path).unwrap_err().to_string();
            assert!(
                e.starts_with("check.toml: ") && e.contains(mention),
                "{text}: {e}"
            );
            assert!(!e.contains('\n'), "{e}");
        }
    }
}
