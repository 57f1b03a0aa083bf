//! How a run writes its figures: each as SVG, drawn by `biped-plot`, and as PNG beside it when
//! the caller gives a renderer. The engine has none of its own (no rasteriser among its
//! dependencies): the program passes `biped_plot::png` (that crate's `png` feature), a library
//! caller may pass its own or none.

use crate::LabError;
use crate::store::write_atomic;
use std::path::Path;

/// Renders an SVG document to PNG bytes; the error is the renderer's own.
pub type PngRenderer = fn(&str) -> Result<Vec<u8>, RenderError>;

/// Why a renderer could not draw a figure as PNG: the renderer's own error (its text is the
/// reason of the [`LabError::Write`] of the PNG).
#[derive(Debug, thiserror::Error)]
#[error("{0}")]
pub struct RenderError(#[source] pub Box<dyn std::error::Error + Send + Sync>);

impl RenderError {
    /// The renderer's error `e` (an error, or its text).
    pub fn new(e: impl Into<Box<dyn std::error::Error + Send + Sync>>) -> Self {
        RenderError(e.into())
    }
}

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
            Some(render) => write_atomic(&png, render(svg).map_err(|e| failed(e.to_string()))?),
            None => match std::fs::remove_file(&png) {
                Err(e) if e.kind() != std::io::ErrorKind::NotFound => Err(failed(e.to_string())),
                _ => Ok(()),
            },
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_png_is_written_with_a_renderer_and_a_stale_one_removed_without() {
        let dir = std::env::temp_dir().join(format!("biped-figures-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let svg = "<svg/>\n";
        Figures::with_png(|svg| Ok(svg.len().to_le_bytes().to_vec()))
            .write(&dir, "f", svg)
            .unwrap();
        assert_eq!(std::fs::read_to_string(dir.join("f.svg")).unwrap(), svg);
        assert_eq!(
            std::fs::read(dir.join("f.png")).unwrap(),
            7usize.to_le_bytes()
        );
        Figures::SVG.write(&dir, "f", svg).unwrap();
        assert!(dir.join("f.svg").exists() && !dir.join("f.png").exists());
        // A renderer's failure names the PNG.
        let e = Figures::with_png(|_| Err(RenderError::new("no fonts")))
            .write(&dir, "f", svg)
            .unwrap_err();
        assert!(e.to_string().contains("f.png") && e.to_string().contains("no fonts"));
        std::fs::remove_dir_all(&dir).unwrap();
    }
}
