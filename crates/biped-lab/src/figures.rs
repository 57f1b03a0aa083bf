//! How a run writes its figures: each as SVG, drawn by `biped-plot`, and as PNG beside it when
//! the caller gives a renderer. The engine has none of its own (no rasteriser among its
//! dependencies): the program passes `biped_plot::png` (that crate's `png` feature), a library
//! caller may pass its own or none.

use crate::LabError;
use crate::store::write_atomic;
use std::path::Path;

/// Renders an SVG document to PNG bytes; the error in words.
pub type PngRenderer = fn(&str) -> Result<Vec<u8>, String>;

/// The formats a run writes its figures in: SVG always, PNG with a renderer.
#[derive(Clone, Copy, Debug, Default)]
pub struct Figures {
    /// The PNG renderer (`None`: SVG only).
    pub png: Option<PngRenderer>,
}

impl Figures {
    /// SVG only.
    pub const SVG: Figures = Figures { png: None };

    /// SVG, and PNG by `render`.
    pub fn with_png(render: PngRenderer) -> Self {
        Figures { png: Some(render) }
    }

    /// Write `dir/{stem}.svg` and, with a renderer, `dir/{stem}.png` (atomically). Without
    /// one, an earlier `{stem}.png` is removed, so that no PNG disagrees with its SVG.
    pub fn write(&self, dir: &Path, stem: &str, svg: &str) -> Result<(), LabError> {
        write_atomic(&dir.join(format!("{stem}.svg")), svg)?;
        let png = dir.join(format!("{stem}.png"));
        let failed = |reason: String| LabError::Write {
            path: png.display().to_string(),
            reason,
        };
        match self.png {
            Some(render) => write_atomic(&png, render(svg).map_err(failed)?),
            None => match std::fs::remove_file(&png) {
                Err(e) if e.kind() != std::io::ErrorKind::NotFound => Err(failed(e.to_string())),
                _ => Ok(()),
            },
        }
    }
}
