//! PNG rendering of an SVG document (feature `png`, resvg), text in the system's fonts.

use std::fmt;

/// Why a document could not be rendered.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct PngError(String);

impl fmt::Display for PngError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(&self.0)
    }
}

impl std::error::Error for PngError {}

/// Rasterise an SVG document to PNG bytes at `scale` (2: twice the document's pixels). Text is
/// drawn with the system's fonts; where none are installed the labels are simply missing from
/// the PNG (the SVG stays complete).
pub fn render(svg: &str, scale: f32) -> Result<Vec<u8>, PngError> {
    let mut options = resvg::usvg::Options::default();
    let db = options.fontdb_mut();
    db.load_system_fonts();
    // fontdb's generic `sans-serif` is Arial; use a sans-serif face that is installed.
    for family in ["DejaVu Sans", "Liberation Sans", "Noto Sans", "FreeSans"] {
        let query = resvg::usvg::fontdb::Query {
            families: &[resvg::usvg::fontdb::Family::Name(family)],
            ..Default::default()
        };
        if db.query(&query).is_some() {
            db.set_sans_serif_family(family);
            break;
        }
    }
    let tree = resvg::usvg::Tree::from_str(svg, &options)
        .map_err(|e| PngError(format!("the SVG does not parse: {e}")))?;
    let size = tree
        .size()
        .to_int_size()
        .scale_by(scale)
        .ok_or_else(|| PngError("the figure is too large".into()))?;
    let mut pixmap = resvg::tiny_skia::Pixmap::new(size.width(), size.height())
        .ok_or_else(|| PngError("the figure has no area".into()))?;
    resvg::render(
        &tree,
        resvg::tiny_skia::Transform::from_scale(scale, scale),
        &mut pixmap.as_mut(),
    );
    pixmap
        .encode_png()
        .map_err(|e| PngError(format!("PNG encoding: {e}")))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_document_renders_at_its_scale() {
        let mut d = crate::Document::new(40.0, 20.0, 12.0);
        d.push(crate::svg::circle(10.0, 10.0, 5.0).attr("fill", "red"));
        let png = render(&d.to_svg(), 2.0).unwrap();
        assert_eq!(&png[1..4], b"PNG");
        // Width and height in the IHDR chunk: twice the document's.
        assert_eq!(u32::from_be_bytes(png[16..20].try_into().unwrap()), 80);
        assert_eq!(u32::from_be_bytes(png[20..24].try_into().unwrap()), 40);
        assert!(render("not svg", 1.0).is_err());
    }
}
