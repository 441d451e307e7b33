//! Reading Spine's JSON with a path to every value, so that errors say where they are
//! (`animations.walk.bones.arm.rotate[2].time`).

use crate::skeleton::ImportError;
use serde_json::{Map, Value};

/// A JSON value and where it is in the file.
#[derive(Clone, Copy)]
pub(crate) struct At<'a> {
    pub value: &'a Value,
    pub path: &'a str,
}

pub(crate) type Res<T> = Result<T, ImportError>;

pub(crate) fn err<T>(path: &str, message: impl Into<String>) -> Res<T> {
    Err(ImportError::At { path: path.to_string(), message: message.into() })
}

/// `parent.key`, or `key` at the top.
pub(crate) fn join(parent: &str, key: &str) -> String {
    if parent.is_empty() {
        key.to_string()
    } else {
        format!("{parent}.{key}")
    }
}

pub(crate) fn index(parent: &str, i: usize) -> String {
    format!("{parent}[{i}]")
}

impl<'a> At<'a> {
    pub fn object(&self) -> Res<&'a Map<String, Value>> {
        match self.value {
            Value::Object(map) => Ok(map),
            other => err(self.path, format!("expected an object, found {}", kind(other))),
        }
    }

    pub fn get(&self, key: &str) -> Res<Option<&'a Value>> {
        Ok(self.object()?.get(key).filter(|v| !v.is_null()))
    }

    pub fn has(&self, key: &str) -> bool {
        matches!(self.value, Value::Object(m) if m.get(key).is_some_and(|v| !v.is_null()))
    }

    pub fn num(&self, key: &str, default: f64) -> Res<f64> {
        match self.get(key)? {
            None => Ok(default),
            Some(Value::Number(n)) => match n.as_f64() {
                Some(v) if v.is_finite() => Ok(v),
                _ => err(&join(self.path, key), "expected a finite number"),
            },
            Some(other) => err(&join(self.path, key), format!("expected a number, found {}", kind(other))),
        }
    }

    pub fn f32(&self, key: &str, default: f32) -> Res<f32> {
        let v = self.num(key, default as f64)?;
        if v.abs() > f32::MAX as f64 {
            return err(&join(self.path, key), "number out of range");
        }
        Ok(v as f32)
    }

    pub fn boolean(&self, key: &str, default: bool) -> Res<bool> {
        match self.get(key)? {
            None => Ok(default),
            Some(Value::Bool(b)) => Ok(*b),
            Some(other) => err(&join(self.path, key), format!("expected true or false, found {}", kind(other))),
        }
    }

    pub fn int(&self, key: &str, default: i64) -> Res<i64> {
        match self.get(key)? {
            None => Ok(default),
            Some(Value::Number(n)) => {
                match n.as_i64().or_else(|| n.as_f64().filter(|f| f.fract() == 0.0).map(|f| f as i64)) {
                    Some(v) => Ok(v),
                    None => err(&join(self.path, key), "expected a whole number"),
                }
            }
            Some(other) => err(&join(self.path, key), format!("expected a number, found {}", kind(other))),
        }
    }

    pub fn string(&self, key: &str) -> Res<Option<&'a str>> {
        match self.get(key)? {
            None => Ok(None),
            Some(Value::String(s)) => Ok(Some(s)),
            Some(other) => err(&join(self.path, key), format!("expected a string, found {}", kind(other))),
        }
    }

    pub fn required_string(&self, key: &str) -> Res<&'a str> {
        self.string(key)?.map_or_else(|| err(&join(self.path, key), "missing"), Ok)
    }

    /// The array under `key` (empty when absent).
    pub fn array(&self, key: &str) -> Res<&'a [Value]> {
        match self.get(key)? {
            None => Ok(&[]),
            Some(Value::Array(items)) => Ok(items),
            Some(other) => err(&join(self.path, key), format!("expected an array, found {}", kind(other))),
        }
    }

    /// The numbers of the array under `key`.
    pub fn numbers(&self, key: &str) -> Res<Vec<f64>> {
        let path = join(self.path, key);
        self.array(key)?
            .iter()
            .enumerate()
            .map(|(i, v)| match v.as_f64() {
                Some(n) if n.is_finite() => Ok(n),
                _ => err(&index(&path, i), "expected a finite number"),
            })
            .collect()
    }

    /// The entries of the object under `key` (none when absent).
    pub fn entries(&self, key: &str) -> Res<Vec<(&'a str, &'a Value)>> {
        match self.get(key)? {
            None => Ok(Vec::new()),
            Some(Value::Object(map)) => Ok(map.iter().map(|(k, v)| (k.as_str(), v)).collect()),
            Some(other) => err(&join(self.path, key), format!("expected an object, found {}", kind(other))),
        }
    }
}

fn kind(v: &Value) -> &'static str {
    match v {
        Value::Null => "null",
        Value::Bool(_) => "a boolean",
        Value::Number(_) => "a number",
        Value::String(_) => "a string",
        Value::Array(_) => "an array",
        Value::Object(_) => "an object",
    }
}

/// Spine's colours: `RRGGBBAA` (or `RRGGBB`) hex → channels 0–1.
pub(crate) fn parse_color(path: &str, hex: &str, channels: usize) -> Res<Vec<f64>> {
    let ok = hex.is_ascii() && (hex.len() == channels * 2 || (channels == 3 && hex.len() == 8));
    if !ok {
        return err(path, format!("'{hex}' is not a {} colour", if channels == 4 { "RRGGBBAA" } else { "RRGGBB" }));
    }
    (0..channels)
        .map(|i| {
            u8::from_str_radix(&hex[i * 2..i * 2 + 2], 16)
                .map(|b| b as f64 / 255.0)
                .map_err(|_| ImportError::At { path: path.to_string(), message: format!("'{hex}' is not hex") })
        })
        .collect()
}

/// Channels 0–1 → `RRGGBB(AA)` hex.
pub(crate) fn format_color(channels: &[f64]) -> String {
    channels.iter().map(|c| format!("{:02x}", (c.clamp(0.0, 1.0) * 255.0).round() as u8)).collect()
}
