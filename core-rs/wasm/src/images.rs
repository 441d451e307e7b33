//! The player's builds leave PNG decoding to the browser (faster, and no decoder in the
//! download): the page decodes each of a project's undecoded images into an ImageBitmap
//! (premultiplied, no colour conversion) and hands it over here; the GPU copies it into
//! the image's texture when the project's images are uploaded.

use crate::Project;
use wasm_bindgen::prelude::*;
use web_sys::ImageBitmap;

#[wasm_bindgen]
impl Project {
    /// Gives image `index` its pixels, decoded by the browser: create the bitmap with
    /// `premultiplyAlpha: "premultiply"` and `colorSpaceConversion: "none"`. Throws when
    /// its size is not the PNG's.
    #[wasm_bindgen(js_name = setImageBitmap)]
    pub fn set_image_bitmap(&self, index: usize, bitmap: ImageBitmap) -> Result<(), JsError> {
        let image = self.doc.images.get(index).ok_or_else(|| JsError::new(&format!("no image {index}")))?;
        if (bitmap.width(), bitmap.height()) != (image.width, image.height) {
            return Err(JsError::new(&format!(
                "image '{}' decodes to {}×{}, but its PNG says {}×{}",
                image.name,
                bitmap.width(),
                bitmap.height(),
                image.width,
                image.height
            )));
        }
        if let Some(old) = self.bitmaps.borrow_mut()[index].replace(bitmap) {
            old.close();
        }
        Ok(())
    }
}

impl Project {
    /// The browser's decoding of image `index`, if it has been handed over.
    pub(crate) fn bitmap(&self, index: usize) -> Option<ImageBitmap> {
        self.bitmaps.borrow().get(index).cloned().flatten()
    }
}

impl Drop for Project {
    /// Frees the decoded pixels now rather than when the garbage collector gets to them.
    fn drop(&mut self) {
        for bitmap in self.bitmaps.get_mut().iter().flatten() {
            bitmap.close();
        }
    }
}
