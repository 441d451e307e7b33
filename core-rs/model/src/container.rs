//! The binary container of a `.gelenk` file: a signature, a version, a chunk count, then
//! tagged chunks. The count lets a reader tell a file cut at a chunk boundary from a whole one.
//! See `docs/format.md`.

use crate::LoadError;

/// PNG-style signature: the high byte catches 7-bit transfers, CR LF catches newline
/// conversion, 0x1a stops `type` on DOS.
pub const MAGIC: [u8; 8] = *b"\x89GLK\r\n\x1a\n";
pub const CONTAINER_VERSION: u32 = 1;
/// Upper bound on chunks, so a hostile file cannot make us allocate a huge index.
const MAX_CHUNKS: usize = 4096;
/// Signature, version, chunk count.
const HEADER_LEN: usize = 16;

/// One tagged chunk: `JSON` (the document, exactly one, first) or `IMG ` (one PNG per
/// image, in the order of the document's `images`).
#[derive(Debug, Clone, PartialEq)]
pub struct Chunk<'a> {
    pub tag: [u8; 4],
    pub data: &'a [u8],
}

/// Writes chunks into a container.
pub fn pack(chunks: &[Chunk<'_>]) -> Vec<u8> {
    let size = HEADER_LEN + chunks.iter().map(|c| 8 + c.data.len()).sum::<usize>();
    let mut out = Vec::with_capacity(size);
    out.extend_from_slice(&MAGIC);
    out.extend_from_slice(&CONTAINER_VERSION.to_le_bytes());
    let count = u32::try_from(chunks.len()).unwrap_or(u32::MAX);
    out.extend_from_slice(&count.to_le_bytes());
    for chunk in chunks {
        out.extend_from_slice(&chunk.tag);
        let len = u32::try_from(chunk.data.len()).unwrap_or(u32::MAX);
        out.extend_from_slice(&len.to_le_bytes());
        out.extend_from_slice(chunk.data);
    }
    out
}

/// Splits a container into its chunks, checking every length against the bytes present.
pub fn unpack(bytes: &[u8]) -> Result<Vec<Chunk<'_>>, LoadError> {
    if bytes.len() < MAGIC.len() {
        return if MAGIC.starts_with(bytes) {
            Err(LoadError::Truncated(format!("only {} bytes, shorter than the signature", bytes.len())))
        } else {
            Err(LoadError::NotGelenk)
        };
    }
    if bytes[..8] != MAGIC {
        return Err(LoadError::NotGelenk);
    }
    let version = read_u32(bytes, 8, "the container version")?;
    if version > CONTAINER_VERSION {
        return Err(LoadError::TooNew { what: "container", found: version, supported: CONTAINER_VERSION });
    }
    let count = read_u32(bytes, 12, "the chunk count")? as usize;
    if count > MAX_CHUNKS {
        return Err(LoadError::Malformed(format!("{count} chunks declared, more than the limit of {MAX_CHUNKS}")));
    }
    let mut chunks = Vec::with_capacity(count);
    let mut at = HEADER_LEN;
    while chunks.len() < count {
        if at == bytes.len() {
            return Err(LoadError::Truncated(format!("{count} chunks declared, the file ends after {}", chunks.len())));
        }
        let header = bytes.get(at..at + 8).ok_or_else(|| {
            LoadError::Truncated(format!("chunk header at byte {at} needs 8 bytes, {} remain", bytes.len() - at))
        })?;
        let tag = [header[0], header[1], header[2], header[3]];
        let len = read_u32(bytes, at + 4, "a chunk length")? as usize;
        let start = at + 8;
        let data = bytes.get(start..start.saturating_add(len)).ok_or_else(|| {
            LoadError::Truncated(format!(
                "chunk '{}' at byte {at} declares {len} bytes but only {} remain",
                tag_name(tag),
                bytes.len() - start
            ))
        })?;
        chunks.push(Chunk { tag, data });
        at = start + len;
    }
    if at != bytes.len() {
        return Err(LoadError::Malformed(format!("{} bytes after the last chunk", bytes.len() - at)));
    }
    Ok(chunks)
}

/// A tag as text for messages (non-printable bytes become '?').
pub(crate) fn tag_name(tag: [u8; 4]) -> String {
    tag.iter().map(|&b| if b.is_ascii_graphic() || b == b' ' { b as char } else { '?' }).collect()
}

fn read_u32(bytes: &[u8], at: usize, what: &str) -> Result<u32, LoadError> {
    let b = bytes.get(at..at + 4).ok_or_else(|| LoadError::Truncated(format!("{what} at byte {at} is cut off")))?;
    Ok(u32::from_le_bytes([b[0], b[1], b[2], b[3]]))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn round_trips_chunks() {
        let chunks = [Chunk { tag: *b"JSON", data: b"{}" }, Chunk { tag: *b"IMG ", data: &[1, 2, 3] }];
        let bytes = pack(&chunks);
        assert_eq!(unpack(&bytes).unwrap(), chunks);
    }

    #[test]
    fn every_truncation_is_reported_as_truncated() {
        let bytes = pack(&[Chunk { tag: *b"JSON", data: b"{\"a\":1}" }]);
        for cut in 1..bytes.len() {
            match unpack(&bytes[..cut]) {
                Err(LoadError::Truncated(_)) => {}
                other => panic!("cut at {cut}: expected Truncated, got {other:?}"),
            }
        }
    }

    #[test]
    fn rejects_other_files_and_newer_versions() {
        assert_eq!(unpack(b"\x89PNG\r\n\x1a\n...."), Err(LoadError::NotGelenk));
        let mut bytes = pack(&[]);
        bytes[8] = 9;
        assert!(matches!(unpack(&bytes), Err(LoadError::TooNew { found: 9, .. })));
    }
}
