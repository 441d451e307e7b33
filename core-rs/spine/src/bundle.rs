//! A skeleton with its libGDX-style `.atlas`: the glue the CLI (`gelenk import-spine --atlas`)
//! and the editor's binding share. The atlas is parsed, every region cut out of its page
//! (upright, at its original size) and the skeleton imported with the regions as its images,
//! looked up by name (`name_index` for sequences).

use crate::atlas::{parse_atlas, region_images, AtlasError};
use crate::skeleton::{import, Import, ImportError};
use std::collections::HashMap;

/// Why [`import_with_atlas`] failed: the atlas (or one of its pages), or the skeleton.
#[derive(Debug, thiserror::Error)]
pub enum BundleError {
    #[error("atlas: {0}")]
    Atlas(#[from] AtlasError),
    #[error(transparent)]
    Import(#[from] ImportError),
}

/// Imports the Spine JSON `json` with the regions of the atlas `atlas_text`; `page_png` is
/// asked once per page that has regions, by its file name as the atlas writes it, for the
/// PNG bytes (an `Err` message becomes [`AtlasError::Page`]).
pub fn import_with_atlas(
    json: &str,
    atlas_text: &str,
    mut page_png: impl FnMut(&str) -> Result<Vec<u8>, String>,
) -> Result<Import, BundleError> {
    let atlas = parse_atlas(atlas_text)?;
    let regions = region_images(&atlas, |page| {
        page_png(page).map_err(|message| AtlasError::Page { page: page.into(), message })
    })?;
    let by_name: HashMap<String, Vec<u8>> = regions.into_iter().map(|r| (r.name, r.png)).collect();
    Ok(import(json, &|name| by_name.get(name).cloned())?)
}

#[cfg(test)]
mod tests {
    use super::*;
    use image::{ImageFormat, Rgba, RgbaImage};
    use std::io::Cursor;

    const ATLAS: &str = "page.png\nsize: 8,4\nbody\nbounds: 0,0,3,2\n";
    const JSON: &str = r#"{"skeleton":{"spine":"4.2.38"},"bones":[{"name":"root"}],
        "slots":[{"name":"body","bone":"root","attachment":"body"}],
        "skins":[{"name":"default","attachments":{"body":{"body":{"width":3,"height":2}}}}]}"#;

    fn page() -> Vec<u8> {
        let mut out = Cursor::new(Vec::new());
        RgbaImage::from_pixel(8, 4, Rgba([200, 0, 0, 255])).write_to(&mut out, ImageFormat::Png).expect("png");
        out.into_inner()
    }

    #[test]
    fn regions_become_the_images() {
        let mut asked = Vec::new();
        let import = import_with_atlas(JSON, ATLAS, |name| {
            asked.push(name.to_string());
            Ok(page())
        })
        .expect("imports");
        assert_eq!(asked, ["page.png"]);
        assert_eq!(import.file.images.len(), 1);
        let png = image::load_from_memory(&import.pngs[0]).expect("decodes");
        assert_eq!((png.width(), png.height()), (3, 2));
    }

    #[test]
    fn errors_name_the_page_or_the_skeleton() {
        let missing = import_with_atlas(JSON, ATLAS, |_| Err("not dropped".into())).err().map(|e| e.to_string());
        assert_eq!(missing.as_deref(), Some("atlas: page 'page.png': not dropped"));
        let old = JSON.replace("4.2.38", "3.8.99");
        assert!(matches!(
            import_with_atlas(&old, ATLAS, |_| Ok(page())),
            Err(BundleError::Import(ImportError::Version { .. }))
        ));
    }
}
