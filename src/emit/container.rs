//! The binary glTF container (GLB): a 12-byte header, a JSON chunk padded
//! with spaces and a BIN chunk padded with zeros, each to 4 bytes.

const MAGIC: &[u8; 4] = b"glTF";
const VERSION: u32 = 2;
const JSON: u32 = 0x4E4F_534A;
const BIN: u32 = 0x004E_4942;

/// The GLB bytes of a JSON document and its buffer (no BIN chunk when the
/// buffer is empty).
pub fn glb(json: &[u8], bin: &[u8]) -> Vec<u8> {
    let json_len = json.len().next_multiple_of(4);
    let bin_len = bin.len().next_multiple_of(4);
    let total = 12 + 8 + json_len + if bin.is_empty() { 0 } else { 8 + bin_len };
    let mut out = Vec::with_capacity(total);
    out.extend_from_slice(MAGIC);
    out.extend_from_slice(&VERSION.to_le_bytes());
    out.extend_from_slice(&(total as u32).to_le_bytes());
    chunk(&mut out, JSON, json, json_len, b' ');
    if !bin.is_empty() {
        chunk(&mut out, BIN, bin, bin_len, 0);
    }
    out
}

fn chunk(out: &mut Vec<u8>, kind: u32, data: &[u8], padded: usize, fill: u8) {
    out.extend_from_slice(&(padded as u32).to_le_bytes());
    out.extend_from_slice(&kind.to_le_bytes());
    out.extend_from_slice(data);
    out.resize(out.len() + padded - data.len(), fill);
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn chunks_are_padded_and_the_length_is_the_file_length() {
        let out = glb(b"{}", &[1, 2, 3, 4, 5]);
        assert_eq!(out.len(), 12 + 8 + 4 + 8 + 8);
        assert_eq!(
            u32::from_le_bytes(out[8..12].try_into().unwrap()) as usize,
            out.len()
        );
        assert_eq!(&out[20..24], b"{}  ");
        assert_eq!(&out[32..40], &[1, 2, 3, 4, 5, 0, 0, 0]);
    }
}
