//! The JSON shapes the CLI writes and the wasm API returns, kept in one place so both
//! give the same bytes.

use crate::generate::GeneratedMesh;
use crate::weights::Weights;
use serde_json::{json, Value};

/// `{width, height, vertices, uvs, triangles, contours, hull}` in image pixels (y down).
pub fn generated_mesh(mesh: &GeneratedMesh) -> Value {
    json!({
        "width": mesh.width,
        "height": mesh.height,
        "vertices": mesh.vertices,
        "uvs": mesh.uvs,
        "triangles": mesh.triangles,
        "contours": mesh.contours,
        "hull": mesh.hull,
    })
}

/// Per vertex, its influences as `[bone, weight]` pairs.
pub fn weights(weights: &Weights) -> Value {
    weights.vertices.iter().map(|v| v.iter().map(|i| json!([i.bone, i.weight])).collect::<Vec<_>>()).collect()
}
