//! Reads JSON straight into typed values, with no tree in between and no code generated
//! per type beyond a few field matches ([`file_struct!`]): the document reader of every
//! build, and a tenth of the size of a serde deserializer in the player's wasm. Errors
//! name the path to the value and its line and column
//! (`animations[0].bones.arm.rotate[3].time: expected a number, found a string (line 9,
//! column 41)`). Writing stays with serde.

use std::borrow::Cow;
use std::collections::BTreeMap;
use std::fmt;

/// Objects and arrays nested deeper than this are refused (bounds the reader's stack on
/// untrusted files).
const MAX_DEPTH: u32 = 128;

/// What is wrong with a JSON text, and where. Boxed: every `?` of the reader moves it,
/// and one pointer costs less code to move than the whole record.
#[derive(Debug, Clone, PartialEq)]
pub struct JsonError(Box<Problem>);

#[derive(Debug, Clone, PartialEq)]
struct Problem {
    /// Innermost first.
    path: Vec<Segment>,
    message: String,
    line: usize,
    column: usize,
}

#[derive(Debug, Clone, PartialEq)]
enum Segment {
    Key(String),
    Index(usize),
}

impl JsonError {
    fn in_key(mut self, key: &str) -> Self {
        self.0.path.push(Segment::Key(key.to_owned()));
        self
    }

    fn in_index(mut self, index: usize) -> Self {
        self.0.path.push(Segment::Index(index));
        self
    }
}

impl fmt::Display for JsonError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let Problem { path, message, line, column } = &*self.0;
        for (i, segment) in path.iter().rev().enumerate() {
            match segment {
                Segment::Key(key) if i == 0 => write!(f, "{key}")?,
                Segment::Key(key) => write!(f, ".{key}")?,
                Segment::Index(index) => write!(f, "[{index}]")?,
            }
        }
        let separator = if path.is_empty() { "" } else { ": " };
        write!(f, "{separator}{message} (line {line}, column {column})")
    }
}

impl std::error::Error for JsonError {}

/// Reads a value of type `T` from a whole JSON text.
pub fn from_str<T: Read>(text: &str) -> Result<T, JsonError> {
    let mut reader = Reader { text, at: 0, depth: 0 };
    let value = T::read(&mut reader)?;
    if reader.peek().is_some() {
        return Err(reader.error("unexpected text after the value"));
    }
    Ok(value)
}

/// [`from_str`] for bytes, which must be UTF-8.
pub fn from_slice<T: Read>(bytes: &[u8]) -> Result<T, JsonError> {
    match std::str::from_utf8(bytes) {
        Ok(text) => from_str(text),
        Err(e) => {
            let valid = std::str::from_utf8(&bytes[..e.valid_up_to()]).unwrap_or_default();
            Err(Reader { text: valid, at: 0, depth: 0 }.error_at(valid.len(), "the text is not UTF-8 here"))
        }
    }
}

/// A position in a JSON text.
pub struct Reader<'a> {
    text: &'a str,
    at: usize,
    depth: u32,
}

/// Types read from a JSON value.
pub trait Read: Sized {
    fn read(r: &mut Reader<'_>) -> Result<Self, JsonError>;
}

/// Enums written as one of a fixed set of names (`"noScale"`, `"twoBone"`).
pub trait Named: Copy + PartialEq + 'static {
    /// What the names name, for errors: `"an inherit mode"`.
    const WHAT: &'static str;
    const NAMES: &'static [(&'static str, Self)];

    fn from_name(name: &str) -> Option<Self> {
        Self::NAMES.iter().find(|(n, _)| *n == name).map(|(_, v)| *v)
    }

    fn name(self) -> &'static str {
        Self::NAMES.iter().find(|(_, v)| *v == self).map_or("", |(n, _)| n)
    }
}

impl<'a> Reader<'a> {
    fn bytes(&self) -> &'a [u8] {
        self.text.as_bytes()
    }

    /// The next byte that is not whitespace, left unread.
    fn peek(&mut self) -> Option<u8> {
        while let Some(&b) = self.bytes().get(self.at) {
            if !matches!(b, b' ' | b'\t' | b'\n' | b'\r') {
                return Some(b);
            }
            self.at += 1;
        }
        None
    }

    fn eat(&mut self, byte: u8) -> bool {
        let found = self.peek() == Some(byte);
        self.at += usize::from(found);
        found
    }

    pub fn error(&self, message: impl Into<String>) -> JsonError {
        self.error_at(self.at, message)
    }

    fn error_at(&self, at: usize, message: impl Into<String>) -> JsonError {
        let before = &self.bytes()[..at.min(self.text.len())];
        let line_start = before.iter().rposition(|&b| b == b'\n').map_or(0, |i| i + 1);
        JsonError(Box::new(Problem {
            path: Vec::new(),
            message: message.into(),
            line: before.iter().filter(|&&b| b == b'\n').count() + 1,
            column: String::from_utf8_lossy(&before[line_start..]).chars().count() + 1,
        }))
    }

    /// "expected `what`, found …" for the value at the current position.
    pub fn expected(&mut self, what: &str) -> JsonError {
        let found = match self.peek() {
            None => "the end of the text",
            Some(b'"') => "a string",
            Some(b'{') => "an object",
            Some(b'[') => "an array",
            Some(b't' | b'f') => "a boolean",
            Some(b'n') => "null",
            Some(b'-' | b'0'..=b'9') => "a number",
            Some(_) => "an unexpected character",
        };
        self.error(format!("expected {what}, found {found}"))
    }

    /// Whether the next value is `null` (then read).
    pub fn null(&mut self) -> bool {
        self.word("null")
    }

    fn word(&mut self, word: &str) -> bool {
        let found = self.peek().is_some() && self.text[self.at..].starts_with(word);
        self.at += if found { word.len() } else { 0 };
        found
    }

    /// Whether the next value is a string (left unread).
    pub fn at_string(&mut self) -> bool {
        self.peek() == Some(b'"')
    }

    /// Whether the next value is an array (left unread).
    pub fn at_array(&mut self) -> bool {
        self.peek() == Some(b'[')
    }

    pub fn boolean(&mut self) -> Result<bool, JsonError> {
        if self.word("true") {
            Ok(true)
        } else if self.word("false") {
            Ok(false)
        } else {
            Err(self.expected("true or false"))
        }
    }

    pub fn number(&mut self) -> Result<f64, JsonError> {
        if !matches!(self.peek(), Some(b'-' | b'0'..=b'9')) {
            return Err(self.expected("a number"));
        }
        let (start, bytes) = (self.at, self.bytes());
        let digits = |at: &mut usize| {
            let from = *at;
            while bytes.get(*at).is_some_and(u8::is_ascii_digit) {
                *at += 1;
            }
            *at - from
        };
        // JSON's grammar, stricter than Rust's: no leading zeros, digits around the point.
        let mut at = start + usize::from(bytes.get(start) == Some(&b'-'));
        let leading_zero = bytes.get(at) == Some(&b'0');
        let whole = digits(&mut at);
        let mut valid = whole == 1 || (whole > 1 && !leading_zero);
        if bytes.get(at) == Some(&b'.') {
            at += 1;
            valid &= digits(&mut at) > 0;
        }
        if matches!(bytes.get(at), Some(b'e' | b'E')) {
            at += 1;
            at += usize::from(matches!(bytes.get(at), Some(b'+' | b'-')));
            valid &= digits(&mut at) > 0;
        }
        match self.text[start..at].parse::<f64>() {
            Ok(v) if valid && v.is_finite() => {
                self.at = at;
                Ok(v)
            }
            Ok(_) if valid => Err(self.error_at(start, "number out of range")),
            _ => Err(self.error_at(start, "malformed number")),
        }
    }

    /// A whole number in `min..=max`.
    fn integer(&mut self, min: f64, max: f64) -> Result<f64, JsonError> {
        let at = self.at;
        let v = self.number()?;
        if v.fract() != 0.0 || v < min || v > max {
            return Err(self.error_at(at, format!("expected a whole number from {min} to {max}, found {v}")));
        }
        Ok(v)
    }

    pub fn string(&mut self) -> Result<Cow<'a, str>, JsonError> {
        if !self.eat(b'"') {
            return Err(self.expected("a string"));
        }
        let bytes = self.bytes();
        let mut owned: Option<String> = None;
        let mut run = self.at;
        loop {
            let Some(&b) = bytes.get(self.at) else {
                return Err(self.error("unterminated string"));
            };
            match b {
                b'"' => {
                    let tail = &self.text[run..self.at];
                    self.at += 1;
                    return Ok(match owned {
                        None => Cow::Borrowed(tail),
                        Some(mut s) => {
                            s.push_str(tail);
                            Cow::Owned(s)
                        }
                    });
                }
                b'\\' => {
                    let mut s = owned.take().unwrap_or_default();
                    s.push_str(&self.text[run..self.at]);
                    self.at += 1;
                    s.push(self.escape()?);
                    owned = Some(s);
                    run = self.at;
                }
                0..=0x1f => return Err(self.error("a control character in a string (write it escaped)")),
                _ => self.at += 1,
            }
        }
    }

    /// The character of the escape after a backslash.
    fn escape(&mut self) -> Result<char, JsonError> {
        let at = self.at;
        let Some(&b) = self.bytes().get(at) else {
            return Err(self.error("unterminated string"));
        };
        self.at += 1;
        Ok(match b {
            b'"' => '"',
            b'\\' => '\\',
            b'/' => '/',
            b'b' => '\u{8}',
            b'f' => '\u{c}',
            b'n' => '\n',
            b'r' => '\r',
            b't' => '\t',
            b'u' => {
                let high = self.hex4()?;
                let code = if (0xd800..0xdc00).contains(&high) {
                    // A surrogate pair: the low half must follow as its own escape.
                    if !self.text[self.at..].starts_with("\\u") {
                        return Err(self.error_at(at, "a lone surrogate in a \\u escape"));
                    }
                    self.at += 2;
                    let low = self.hex4()?;
                    if !(0xdc00..0xe000).contains(&low) {
                        return Err(self.error_at(at, "a lone surrogate in a \\u escape"));
                    }
                    0x10000 + ((high - 0xd800) << 10) + (low - 0xdc00)
                } else {
                    high
                };
                return char::from_u32(code).ok_or_else(|| self.error_at(at, "a lone surrogate in a \\u escape"));
            }
            _ => return Err(self.error_at(at, "an unknown escape in a string")),
        })
    }

    fn hex4(&mut self) -> Result<u32, JsonError> {
        let digits = self.text.get(self.at..self.at + 4).filter(|d| d.bytes().all(|b| b.is_ascii_hexdigit()));
        let value = digits.and_then(|d| u32::from_str_radix(d, 16).ok());
        let value = value.ok_or_else(|| self.error("expected four hex digits after \\u"))?;
        self.at += 4;
        Ok(value)
    }

    fn enter(&mut self, open: u8, what: &str) -> Result<(), JsonError> {
        if !self.eat(open) {
            return Err(self.expected(what));
        }
        self.depth += 1;
        if self.depth > MAX_DEPTH {
            return Err(self.error(format!("nested deeper than {MAX_DEPTH} levels")));
        }
        Ok(())
    }

    /// Between the items of an object or array: `true` before the next item, `false` at
    /// the closing bracket (then read). `first` is set for the first call.
    fn next(&mut self, close: u8, first: &mut bool) -> Result<bool, JsonError> {
        if self.eat(close) {
            self.depth -= 1;
            return Ok(false);
        }
        if !std::mem::take(first) && !self.eat(b',') {
            return Err(self.error(format!("expected ',' or '{}'", close as char)));
        }
        Ok(true)
    }

    /// Starts reading an object; then [`Reader::key`] until it gives `None`.
    pub fn object(&mut self) -> Result<Object, JsonError> {
        self.enter(b'{', "an object")?;
        Ok(Object { first: true })
    }

    /// The next key of an object (its value comes next), or `None` at its end.
    pub fn key(&mut self, object: &mut Object) -> Result<Option<Cow<'a, str>>, JsonError> {
        if !self.next(b'}', &mut object.first)? {
            return Ok(None);
        }
        if !self.at_string() {
            return Err(self.expected("a key (a string)"));
        }
        let key = self.string()?;
        if !self.eat(b':') {
            return Err(self.error("expected ':' after the key"));
        }
        Ok(Some(key))
    }

    /// Reads the value of `key` into `slot`, which must still be empty.
    pub fn field<T: Read>(&mut self, key: &str, slot: &mut Option<T>) -> Result<(), JsonError> {
        if slot.is_some() {
            return Err(self.error(format!("'{key}' appears twice")));
        }
        *slot = Some(T::read(self).map_err(|e| e.in_key(key))?);
        Ok(())
    }

    pub fn unknown_field(&self, key: &str) -> JsonError {
        self.error(format!("unknown field '{key}'"))
    }

    pub fn missing_field(&self, key: &str) -> JsonError {
        self.error(format!("missing field '{key}'"))
    }

    /// Reads each item of an array with `item`.
    pub fn array(&mut self, mut item: impl FnMut(&mut Self) -> Result<(), JsonError>) -> Result<(), JsonError> {
        self.enter(b'[', "an array")?;
        let mut first = true;
        let mut index = 0;
        while self.next(b']', &mut first)? {
            item(self).map_err(|e| e.in_index(index))?;
            index += 1;
        }
        Ok(())
    }

    /// Reads past one value of any kind.
    pub fn skip(&mut self) -> Result<(), JsonError> {
        match self.peek() {
            Some(b'{') => {
                let mut object = self.object()?;
                while self.key(&mut object)?.is_some() {
                    self.skip()?;
                }
                Ok(())
            }
            Some(b'[') => self.array(Self::skip),
            Some(b'"') => self.string().map(drop),
            Some(b't' | b'f') => self.boolean().map(drop),
            _ if self.null() => Ok(()),
            _ => self.number().map(drop),
        }
    }

    /// Where the reader is, to come back to with [`Reader::rewind`].
    pub fn mark(&self) -> (usize, u32) {
        (self.at, self.depth)
    }

    pub fn rewind(&mut self, (at, depth): (usize, u32)) {
        (self.at, self.depth) = (at, depth);
    }
}

/// An object being read (see [`Reader::object`]).
pub struct Object {
    first: bool,
}

impl Read for bool {
    fn read(r: &mut Reader<'_>) -> Result<Self, JsonError> {
        r.boolean()
    }
}

impl Read for f32 {
    fn read(r: &mut Reader<'_>) -> Result<Self, JsonError> {
        // As serde_json reads an f32: the nearest f64, then rounded.
        r.number().map(|v| v as f32)
    }
}

macro_rules! integers {
    ($($ty:ty),*) => {
        $(impl Read for $ty {
            fn read(r: &mut Reader<'_>) -> Result<Self, JsonError> {
                r.integer(<$ty>::MIN as f64, <$ty>::MAX as f64).map(|v| v as $ty)
            }
        })*
    };
}

integers!(u32, i32, usize);

impl Read for String {
    fn read(r: &mut Reader<'_>) -> Result<Self, JsonError> {
        r.string().map(Cow::into_owned)
    }
}

/// `null` is `None`.
impl<T: Read> Read for Option<T> {
    fn read(r: &mut Reader<'_>) -> Result<Self, JsonError> {
        if r.null() {
            Ok(None)
        } else {
            T::read(r).map(Some)
        }
    }
}

impl<T: Read> Read for Vec<T> {
    fn read(r: &mut Reader<'_>) -> Result<Self, JsonError> {
        let mut items = Vec::new();
        r.array(|r| {
            items.push(T::read(r)?);
            Ok(())
        })?;
        Ok(items)
    }
}

impl<T: Read + Copy + Default, const N: usize> Read for [T; N] {
    fn read(r: &mut Reader<'_>) -> Result<Self, JsonError> {
        let at = r.at;
        let mut items = [T::default(); N];
        let mut count = 0;
        r.array(|r| {
            let item = T::read(r)?;
            if let Some(slot) = items.get_mut(count) {
                *slot = item;
            }
            count += 1;
            Ok(())
        })?;
        if count != N {
            return Err(r.error_at(at, format!("expected {N} values, found {count}")));
        }
        Ok(items)
    }
}

/// An object of values by key; a key given twice is an error.
impl<T: Read> Read for BTreeMap<String, T> {
    fn read(r: &mut Reader<'_>) -> Result<Self, JsonError> {
        let mut map = BTreeMap::new();
        let mut object = r.object()?;
        while let Some(key) = r.key(&mut object)? {
            if map.contains_key(&*key) {
                return Err(r.error(format!("'{key}' appears twice")));
            }
            let value = T::read(r).map_err(|e| e.in_key(&key))?;
            map.insert(key.into_owned(), value);
        }
        Ok(map)
    }
}

impl<T: Named> Read for T {
    fn read(r: &mut Reader<'_>) -> Result<Self, JsonError> {
        let at = r.at;
        let name = r.string().map_err(|_| r.expected(T::WHAT))?;
        T::from_name(&name).ok_or_else(|| {
            let names: Vec<&str> = T::NAMES.iter().map(|(n, _)| *n).collect();
            r.error_at(at, format!("'{name}' is not {}: one of {}", T::WHAT, names.join(", ")))
        })
    }
}

/// Defines a struct of the file together with its JSON: each field names its key,
/// `pub field: Type = "key"` is required and `pub field: Type = "key" or default` may be
/// left out. serde writes the same keys (the attributes given pass through); [`Read`]
/// reads them, refusing unknown keys and keys given twice. Also defines
/// `read_fields(reader, ignored keys)`, for objects that share theirs with a tag.
#[macro_export]
macro_rules! file_struct {
    (
        $(#[$meta:meta])*
        pub struct $ty:ident {
            $($(#[$field_meta:meta])* pub $field:ident: $field_ty:ty = $key:literal $(or $default:expr)?),* $(,)?
        }
    ) => {
        $(#[$meta])*
        pub struct $ty {
            $($(#[$field_meta])* #[serde(rename = $key)] pub $field: $field_ty,)*
        }

        impl $ty {
            /// Reads the object's fields, passing over the `ignored` keys.
            pub(crate) fn read_fields(r: &mut $crate::json::Reader<'_>, ignored: &[&str]) -> Result<Self, $crate::json::JsonError> {
                $(let mut $field = None;)*
                let mut object = r.object()?;
                while let Some(key) = r.key(&mut object)? {
                    match &*key {
                        $($key => r.field(&key, &mut $field)?,)*
                        other if ignored.contains(&other) => r.skip()?,
                        _ => return Err(r.unknown_field(&key)),
                    }
                }
                Ok(Self { $($field: $crate::file_struct!(@value r, $field, $key $(, $default)?),)* })
            }
        }

        impl $crate::json::Read for $ty {
            fn read(r: &mut $crate::json::Reader<'_>) -> Result<Self, $crate::json::JsonError> {
                Self::read_fields(r, &[])
            }
        }
    };
    (@value $r:ident, $field:ident, $key:literal) => {
        $field.ok_or_else(|| $r.missing_field($key))?
    };
    (@value $r:ident, $field:ident, $key:literal, $default:expr) => {
        $field.unwrap_or_else(|| $default)
    };
}

/// Gives an enum its names in the format (see [`Named`]) and writes it by them.
#[macro_export]
macro_rules! names {
    ($what:literal $ty:ident { $($name:literal => $variant:ident),* $(,)? }) => {
        impl $crate::json::Named for $ty {
            const WHAT: &'static str = $what;
            const NAMES: &'static [(&'static str, Self)] = &[$(($name, $ty::$variant)),*];
        }

        impl serde::Serialize for $ty {
            fn serialize<S: serde::Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
                s.serialize_str($crate::json::Named::name(*self))
            }
        }
    };
}

/// Reads a value of type `T` from a `serde_json` value (for callers that build JSON with
/// `serde_json::json!`).
pub fn from_value<T: Read>(value: serde_json::Value) -> Result<T, JsonError> {
    from_str(&value.to_string())
}
