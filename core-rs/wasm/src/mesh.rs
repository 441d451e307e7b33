//! Mesh tools for the editor (and the demo's build script): generation from an image's
//! alpha and automatic weights. Rarely called, so results cross as JSON text.

use gelenk_mesh::generate::{generate, Alpha, Params};
use gelenk_mesh::weights::{BoneSegment, Weights};
use gelenk_model::ImageAsset;
use wasm_bindgen::prelude::*;

/// A mesh from a PNG's alpha: JSON `{width, height, vertices, uvs, triangles, contours,
/// hull}` in image pixels (origin top left, y down), as `gelenk mesh` writes it.
#[wasm_bindgen(js_name = generateMesh)]
pub fn generate_mesh(
    png: &[u8],
    alpha_threshold: u8,
    padding: f32,
    detail: f32,
    density: f32,
) -> Result<String, JsError> {
    let image = ImageAsset::from_png("image", png).map_err(|e| JsError::new(&e.to_string()))?;
    let alpha: Vec<u8> = image.premultiplied_rgba.chunks_exact(4).map(|p| p[3]).collect();
    let params = Params { alpha_threshold, padding, detail, density };
    mesh_json(Alpha { width: image.width, height: image.height, alpha: &alpha }, &params)
}

/// [`generate_mesh`] from pixels already decoded: one alpha byte per pixel, rows top to
/// bottom (what a canvas's `ImageData` gives, every fourth byte).
#[wasm_bindgen(js_name = generateMeshFromAlpha)]
pub fn generate_mesh_from_alpha(
    width: u32,
    height: u32,
    alpha: &[u8],
    alpha_threshold: u8,
    padding: f32,
    detail: f32,
    density: f32,
) -> Result<String, JsError> {
    mesh_json(Alpha { width, height, alpha }, &Params { alpha_threshold, padding, detail, density })
}

fn mesh_json(image: Alpha<'_>, params: &Params) -> Result<String, JsError> {
    params.validate().map_err(|e| JsError::new(&e.to_string()))?;
    let mesh = generate(image, params).map_err(|e| JsError::new(&e.to_string()))?;
    Ok(gelenk_mesh::json::generated_mesh(&mesh).to_string())
}

/// Automatic weights: `vertices` as x, y pairs, `triangles` as index triples, `bones` as
/// one segment per bone (start x, y, end x, y), all in one space. JSON: per vertex its
/// `[bone, weight]` pairs, bones numbered in the order given.
#[wasm_bindgen(js_name = autoWeights)]
pub fn auto_weights(vertices: &[f32], triangles: &[u32], bones: &[f32]) -> Result<String, JsError> {
    let vertices: Vec<[f32; 2]> = vertices.chunks_exact(2).map(|v| [v[0], v[1]]).collect();
    let triangles: Vec<[u32; 3]> = triangles.chunks_exact(3).map(|t| [t[0], t[1], t[2]]).collect();
    let bones: Vec<BoneSegment> = bones
        .chunks_exact(4)
        .enumerate()
        .map(|(bone, s)| BoneSegment { bone, start: [s[0], s[1]], end: [s[2], s[3]] })
        .collect();
    let weights = Weights::auto(&vertices, &triangles, &bones).map_err(|e| JsError::new(&e.to_string()))?;
    Ok(gelenk_mesh::json::weights(&weights).to_string())
}
