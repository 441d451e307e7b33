//! The JSON shapes of a `.gelenk` document, exactly as written to disk (see
//! `docs/format.md`). Things refer to each other by name; [`crate::Document`] resolves
//! the names into indices and validates them.

use serde::{Deserialize, Serialize};
use std::collections::BTreeMap;

fn one() -> f32 {
    1.0
}

fn is_zero(v: &f32) -> bool {
    *v == 0.0
}

fn is_one(v: &f32) -> bool {
    *v == 1.0
}

#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct FileDocument {
    /// Always `"gelenk"`: tells a stray JSON file from ours.
    pub format: String,
    pub version: u32,
    #[serde(default)]
    pub name: String,
    #[serde(default)]
    pub bones: Vec<FileBone>,
    #[serde(default)]
    pub slots: Vec<FileSlot>,
    #[serde(default)]
    pub skins: Vec<FileSkin>,
    /// Image names; the pixels are the `IMG ` chunks, in this order.
    #[serde(default)]
    pub images: Vec<FileImage>,
    #[serde(default)]
    pub animations: Vec<FileAnimation>,
}

/// A bone's setup pose. Angles in degrees, counter-clockwise; the bone points along +x.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, rename_all = "camelCase")]
pub struct FileBone {
    pub name: String,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub parent: Option<String>,
    #[serde(default, skip_serializing_if = "is_zero")]
    pub length: f32,
    #[serde(default, skip_serializing_if = "is_zero")]
    pub x: f32,
    #[serde(default, skip_serializing_if = "is_zero")]
    pub y: f32,
    #[serde(default, skip_serializing_if = "is_zero")]
    pub rotation: f32,
    #[serde(default = "one", skip_serializing_if = "is_one")]
    pub scale_x: f32,
    #[serde(default = "one", skip_serializing_if = "is_one")]
    pub scale_y: f32,
    #[serde(default, skip_serializing_if = "is_zero")]
    pub shear_x: f32,
    #[serde(default, skip_serializing_if = "is_zero")]
    pub shear_y: f32,
}

/// A slot: a place in the draw order, on a bone, showing one attachment at a time.
/// The order of `slots` in the file is the setup draw order (first is drawn first).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct FileSlot {
    pub name: String,
    pub bone: String,
    /// Name of the attachment shown in the setup pose, looked up in the active skin.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub attachment: Option<String>,
}

/// A named set of attachments: slot name → attachment name → attachment.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct FileSkin {
    pub name: String,
    #[serde(default)]
    pub attachments: BTreeMap<String, BTreeMap<String, FileAttachment>>,
}

#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(tag = "type", rename_all = "lowercase")]
pub enum FileAttachment {
    Region(FileRegion),
}

/// An image placed in its bone's space: its centre at (x, y), rotated and scaled.
/// `width`/`height` default to the image's pixel size.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, rename_all = "camelCase")]
pub struct FileRegion {
    pub image: String,
    #[serde(default, skip_serializing_if = "is_zero")]
    pub x: f32,
    #[serde(default, skip_serializing_if = "is_zero")]
    pub y: f32,
    #[serde(default, skip_serializing_if = "is_zero")]
    pub rotation: f32,
    #[serde(default = "one", skip_serializing_if = "is_one")]
    pub scale_x: f32,
    #[serde(default = "one", skip_serializing_if = "is_one")]
    pub scale_y: f32,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub width: Option<f32>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub height: Option<f32>,
}

#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct FileImage {
    pub name: String,
}

#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct FileAnimation {
    pub name: String,
    /// Length in seconds; defaults to the time of the last key.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub duration: Option<f32>,
    /// Bone name → its timelines.
    #[serde(default)]
    pub bones: BTreeMap<String, FileBoneTimelines>,
}

/// Keys are offsets from the setup pose: rotation adds degrees, translation adds units,
/// scale multiplies.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, Default)]
#[serde(deny_unknown_fields)]
pub struct FileBoneTimelines {
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub rotate: Vec<FileValueKey>,
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub translate: Vec<FileVectorKey>,
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub scale: Vec<FileVectorKey>,
}

#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct FileValueKey {
    pub time: f32,
    pub value: f32,
}

#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct FileVectorKey {
    pub time: f32,
    pub x: f32,
    pub y: f32,
}
