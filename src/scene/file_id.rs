//! A loaded file's identity: what a link or preset names a file by, and
//! what the importer stamps on what it loads. Its own file, so that the
//! importer and the link codec share it without importing each other.

use serde::{Deserialize, Serialize};

/// A loaded file, by size and content: enough to tell whether a file given
/// later is the same one.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Serialize, Deserialize)]
pub struct FileId {
    /// The file's length in bytes.
    pub bytes: u64,
    /// FNV-1a (64-bit) of its bytes.
    pub hash: u64,
    /// Its mesh was welded and given smooth normals on load.
    #[serde(default)]
    pub smoothed: bool,
}

impl FileId {
    /// The id of `bytes` as loaded (not smoothed).
    pub fn of(bytes: &[u8]) -> Self {
        let mut hash = 0xcbf2_9ce4_8422_2325u64;
        for b in bytes {
            hash ^= u64::from(*b);
            hash = hash.wrapping_mul(0x0100_0000_01b3);
        }
        FileId {
            bytes: bytes.len() as u64,
            hash,
            smoothed: false,
        }
    }

    /// Whether `other` is the same file (smoothing aside).
    pub fn same_file(self, other: FileId) -> bool {
        (self.bytes, self.hash) == (other.bytes, other.hash)
    }
}
