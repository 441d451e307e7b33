//! Spine 4.2 import for the editor (`gelenk-spine`, what `gelenk import-spine` runs): a JSON
//! skeleton with its `.atlas` and page PNGs, or with one PNG per attachment image, becomes
//! `.gelenk` bytes plus the import report. Called once per import, so the result crosses as
//! a plain object.

use js_sys::{Array, Object, Reflect, Uint8Array};
use std::collections::HashMap;
use wasm_bindgen::prelude::*;

#[wasm_bindgen(typescript_custom_section)]
const TYPES: &str = r#"
/** A file handed to `importSpine`: its name (a page name, or an image's name) and bytes. */
export interface SpineFile {
  name: string;
  bytes: Uint8Array;
}
/** One line of the import report: a feature not imported exactly. */
export interface SpineReportItem {
  /** What, e.g. "clipping attachment (dropped)". */
  feature: string;
  /** How many times it occurs. */
  count: number;
  /** The JSON path of its first occurrence. */
  first: string;
}
/** What `importSpine` produced. */
export interface SpineImportResult {
  /** The `.gelenk` file (validated). */
  bytes: Uint8Array;
  /** Everything not imported or approximated, by feature name; empty when all was. */
  report: SpineReportItem[];
}
"#;

#[wasm_bindgen]
extern "C" {
    #[wasm_bindgen(typescript_type = "SpineFile[]")]
    pub type SpineFiles;
    #[wasm_bindgen(typescript_type = "SpineImportResult")]
    pub type SpineImportResult;
}

/// Imports the Spine JSON `json` as a document named `name` (Spine's JSON has no name; the
/// editor passes the file's). With `atlas` (the `.atlas` text) the files are its pages,
/// looked up by the page names the atlas writes; without, each attachment image `NAME` is the
/// file `NAME.png` (or just its last path part, as a folder drop loses folders). Throws an
/// Error with the importer's message (wrong version, bad JSON, missing image or page).
#[wasm_bindgen(js_name = importSpine)]
pub fn import_spine(
    name: &str,
    json: &str,
    atlas: Option<String>,
    files: SpineFiles,
) -> Result<SpineImportResult, JsError> {
    let files = read_files(&files)?;
    let mut import = match atlas {
        Some(text) => gelenk_spine::import_with_atlas(json, &text, |page| {
            lookup(&files, page).ok_or_else(|| "the page image was not given (drop it with the atlas)".to_string())
        })
        .map_err(|e| JsError::new(&e.to_string()))?,
        None => gelenk_spine::import(json, &|name| lookup(&files, &format!("{name}.png")))
            .map_err(|e| JsError::new(&e.to_string()))?,
    };
    import.file.name = name.to_string();
    let bytes = import.pack().map_err(|e| JsError::new(&e.to_string()))?;
    let report: Array = import
        .report
        .items()
        .map(|(feature, count, first)| {
            let item = Object::new();
            let _ = Reflect::set(&item, &"feature".into(), &feature.into());
            let _ = Reflect::set(&item, &"count".into(), &(count as f64).into());
            let _ = Reflect::set(&item, &"first".into(), &first.into());
            JsValue::from(item)
        })
        .collect();
    let out = Object::new();
    let failed = |_| JsError::new("could not build the import's result");
    Reflect::set(&out, &"bytes".into(), &Uint8Array::from(bytes.as_slice()).into()).map_err(failed)?;
    Reflect::set(&out, &"report".into(), &report.into()).map_err(failed)?;
    Ok(out.unchecked_into())
}

/// The files by name, and by their last path part (a browser drop has no folders).
fn read_files(files: &JsValue) -> Result<HashMap<String, Vec<u8>>, JsError> {
    let bad = || JsError::new("files must be an array of { name: string, bytes: Uint8Array }");
    let list: &Array = files.dyn_ref().ok_or_else(bad)?;
    let mut out = HashMap::new();
    for file in list.iter() {
        let name = Reflect::get(&file, &"name".into()).ok().and_then(|n| n.as_string()).ok_or_else(bad)?;
        let bytes: Uint8Array =
            Reflect::get(&file, &"bytes".into()).ok().and_then(|b| b.dyn_into().ok()).ok_or_else(bad)?;
        out.insert(name, bytes.to_vec());
    }
    Ok(out)
}

/// `name` exactly, else its last path part (`images/arm.png` finds a dropped `arm.png`).
fn lookup(files: &HashMap<String, Vec<u8>>, name: &str) -> Option<Vec<u8>> {
    files.get(name).or_else(|| name.rsplit('/').next().and_then(|base| files.get(base))).cloned()
}
