//! FNV-1a (Fowler–Noll–Vo), 64 and 128 bit: the checksum of serialized FMU states, the
//! GUID's hash of the variable table, the build tool's stamps. Stable across Rust versions
//! and platforms (unlike `DefaultHasher`), and a few lines instead of a dependency.

#![forbid(unsafe_code)]

/// The 64-bit offset basis: the hash of no bytes.
pub const FNV64_OFFSET: u64 = 0xcbf2_9ce4_8422_2325;
const FNV64_PRIME: u64 = 0x0000_0100_0000_01b3;

/// The 128-bit offset basis: the hash of no bytes.
pub const FNV128_OFFSET: u128 = 0x6c62_272e_07bb_0142_62b8_2175_6295_c58d;
const FNV128_PRIME: u128 = 0x0000_0000_0100_0000_0000_0000_0000_013b;

/// FNV-1a 64 of `bytes`.
pub fn fnv1a64(bytes: &[u8]) -> u64 {
    bytes.iter().fold(FNV64_OFFSET, |h, &b| {
        (h ^ u64::from(b)).wrapping_mul(FNV64_PRIME)
    })
}

/// FNV-1a 128, continued from the hash `h` of what came before (start from
/// [`FNV128_OFFSET`]): hashing `a` then `b` this way is the hash of `a` followed by `b`.
pub fn fnv1a128(h: u128, bytes: &[u8]) -> u128 {
    bytes
        .iter()
        .fold(h, |h, &b| (h ^ u128::from(b)).wrapping_mul(FNV128_PRIME))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn reference_values() {
        // The FNV test suite's values (draft-eastlake-fnv).
        assert_eq!(fnv1a64(b""), 0xcbf2_9ce4_8422_2325);
        assert_eq!(fnv1a64(b"a"), 0xaf63_dc4c_8601_ec8c);
        assert_eq!(fnv1a64(b"foobar"), 0x8594_4171_f739_67e8);
        assert_eq!(
            fnv1a128(FNV128_OFFSET, b"a"),
            0xd228_cb69_6f1a_8caf_7891_2b70_4e4a_8964
        );
    }

    #[test]
    fn continuing_is_concatenating() {
        let ab = fnv1a128(FNV128_OFFSET, b"foobar");
        assert_eq!(fnv1a128(fnv1a128(FNV128_OFFSET, b"foo"), b"bar"), ab);
    }
}
