//! Content hashes of the study records and the device files (a leaf every module may use).

/// The 64-bit FNV-1a hash of the concatenated `parts` (offset basis 0xcbf29ce484222325, prime
/// 0x100000001b3): detects edits and corruption, not a defence against forgery.
pub fn fnv1a64(parts: &[&[u8]]) -> u64 {
    let mut h: u64 = 0xcbf2_9ce4_8422_2325;
    for part in parts {
        for &b in *part {
            h ^= u64::from(b);
            h = h.wrapping_mul(0x0000_0100_0000_01b3);
        }
    }
    h
}
