//! The editor's runtime export (`gelenk-export`, what `gelenk export` runs): a `.gelenk` as
//! the editor saves it becomes the file a player loads, its images packed onto atlas pages
//! and what only the editor needs stripped. Called once per export, so the stats cross as
//! a plain object.

use gelenk_atlas::{AtlasOptions, MAX_PAGE_SIZE};
use gelenk_edit::EditSession;
use js_sys::{Array, Object, Reflect};
use wasm_bindgen::prelude::*;

#[wasm_bindgen(typescript_custom_section)]
const TYPES: &str = r#"
/** How `exportRuntime` packs the atlas; every field is optional. */
export interface RuntimeExportOptions {
  /** Transparent pixels between packed images (default 2, at most 64). */
  padding?: number;
  /** Every page side a power of two (default false). */
  powerOfTwo?: boolean;
  /** The largest page side in pixels (default 2048, 1–16384). */
  maxPageSize?: number;
}
/** What `exportRuntime` produced. */
export interface RuntimeExportResult {
  /** The runtime `.gelenk` file (checked to load). */
  bytes: Uint8Array;
  /** Each atlas page's `[width, height]` in pixels. */
  pageSizes: [number, number][];
  /** Images no attachment uses (left out of the file). */
  unusedImages: string[];
}
"#;

#[wasm_bindgen]
extern "C" {
    #[wasm_bindgen(typescript_type = "RuntimeExportOptions | undefined")]
    pub type RuntimeExportOptions;
    #[wasm_bindgen(typescript_type = "RuntimeExportResult")]
    pub type RuntimeExportResult;
}

/// The largest padding accepted: more only wastes page space.
const MAX_PADDING: u32 = 64;

/// The runtime `.gelenk` of `bytes` (a `.gelenk` as the editor saves it, `Editor.toGelenk()`):
/// images packed onto atlas pages, unused images and editor-only data left out. Throws an
/// Error naming the problem for a bad file or bad options.
#[wasm_bindgen(js_name = exportRuntime)]
pub fn export_runtime(bytes: &[u8], options: RuntimeExportOptions) -> Result<RuntimeExportResult, JsError> {
    let options = atlas_options(&options)?;
    let project = EditSession::load(bytes).map_err(|e| JsError::new(&e.to_string()))?;
    let pngs: Vec<&[u8]> = project.pngs().iter().map(|p| &p[..]).collect();
    let export =
        gelenk_export::runtime_export(project.file(), &pngs, &options).map_err(|e| JsError::new(&e.to_string()))?;
    let out = Object::new();
    let set = |key: &str, value: JsValue| Reflect::set(&out, &key.into(), &value).map(|_| ());
    let pages: Array = export.page_sizes.iter().map(|[w, h]| Array::of2(&(*w).into(), &(*h).into())).collect();
    let unused: Array = export.unused_images.iter().map(|n| JsValue::from_str(n)).collect();
    let failed = |_| JsError::new("could not build the export's result");
    set("bytes", js_sys::Uint8Array::from(export.bytes.as_slice()).into()).map_err(failed)?;
    set("pageSizes", pages.into()).map_err(failed)?;
    set("unusedImages", unused.into()).map_err(failed)?;
    Ok(out.unchecked_into())
}

fn atlas_options(options: &JsValue) -> Result<AtlasOptions, JsError> {
    let defaults = AtlasOptions::default();
    if options.is_undefined() || options.is_null() {
        return Ok(defaults);
    }
    let field = |key: &str| Reflect::get(options, &key.into()).unwrap_or(JsValue::UNDEFINED);
    let integer = |key: &str, min: u32, max: u32, default: u32| -> Result<u32, JsError> {
        let value = field(key);
        if value.is_undefined() {
            return Ok(default);
        }
        match value.as_f64() {
            Some(n) if n.fract() == 0.0 && n >= f64::from(min) && n <= f64::from(max) => Ok(n as u32),
            _ => Err(JsError::new(&format!("{key} must be a whole number from {min} to {max}"))),
        }
    };
    let power_of_two = match field("powerOfTwo") {
        v if v.is_undefined() => defaults.power_of_two,
        v => v.as_bool().ok_or_else(|| JsError::new("powerOfTwo must be true or false"))?,
    };
    Ok(AtlasOptions {
        padding: integer("padding", 0, MAX_PADDING, defaults.padding)?,
        max_page_size: integer("maxPageSize", 1, MAX_PAGE_SIZE, defaults.max_page_size)?,
        power_of_two,
        ..defaults
    })
}
