//! Bounded, confined file reads for the loader.
//!
//! - Only regular files are read: no FIFOs, devices, sockets or folders. The
//!   file is opened without blocking (a FIFO blocks inside `open()` itself)
//!   and checked with `fstat` on the open handle.
//! - At most `limit` bytes are read, whatever `metadata().len()` says (it is
//!   0 for `/proc` files and `/dev/zero`).
//! - A buffer URI resolves only inside the model's own folder: percent-decoded
//!   first, then `..`, absolute paths, drive letters and any scheme are refused,
//!   and a symlink that leads outside is outside. A refused path is never
//!   opened, so nothing of it can reach a message.

use std::io::Read as _;
use std::path::{Component, Path, PathBuf};

/// Why a file was not read.
#[derive(Debug, thiserror::Error)]
pub enum ReadError {
    /// The OS refused (missing file, permissions, …).
    #[error("{0}")]
    Io(#[from] std::io::Error),
    /// Not a regular file.
    #[error("it is {0}, not a regular file")]
    NotRegular(&'static str),
    /// Larger than the limit.
    #[error("it is larger than the {0}-byte limit")]
    TooLarge(u64),
    /// A buffer URI that would leave the model's folder.
    #[error("{0}; buffers are read only from the model's own folder")]
    Outside(&'static str),
}

#[cfg(unix)]
fn open_nonblocking(path: &Path) -> std::io::Result<std::fs::File> {
    use std::os::unix::fs::OpenOptionsExt as _;
    std::fs::OpenOptions::new()
        .read(true)
        .custom_flags(libc::O_NONBLOCK)
        .open(path)
}

#[cfg(not(unix))]
fn open_nonblocking(path: &Path) -> std::io::Result<std::fs::File> {
    std::fs::File::open(path)
}

fn kind(file_type: std::fs::FileType) -> &'static str {
    #[cfg(unix)]
    {
        use std::os::unix::fs::FileTypeExt as _;
        if file_type.is_fifo() {
            return "a FIFO";
        }
        if file_type.is_char_device() || file_type.is_block_device() {
            return "a device";
        }
        if file_type.is_socket() {
            return "a socket";
        }
    }
    if file_type.is_dir() {
        "a folder"
    } else {
        "not a regular file"
    }
}

/// Reads a regular file of at most `limit` bytes.
pub fn read_regular(path: &Path, limit: u64) -> Result<Vec<u8>, ReadError> {
    let file = open_nonblocking(path)?;
    let file_type = file.metadata()?.file_type();
    if !file_type.is_file() {
        return Err(ReadError::NotRegular(kind(file_type)));
    }
    let mut bytes = Vec::new();
    file.take(limit.saturating_add(1)).read_to_end(&mut bytes)?;
    if bytes.len() as u64 > limit {
        return Err(ReadError::TooLarge(limit));
    }
    Ok(bytes)
}

/// Reads at most the first `limit` bytes of a regular file (all of it if it
/// is shorter): a buffer's file is read up to what its `byteLength`
/// declares, however long the file is. The bytes are read into one
/// allocation of that size, never grown past it.
pub fn read_prefix(path: &Path, limit: u64) -> Result<Vec<u8>, ReadError> {
    let file = open_nonblocking(path)?;
    let metadata = file.metadata()?;
    if !metadata.file_type().is_file() {
        return Err(ReadError::NotRegular(kind(metadata.file_type())));
    }
    // The file's length bounds the allocation too (a byteLength may claim
    // more than the file holds); a file that grows meanwhile is still cut.
    let capacity = usize::try_from(limit.min(metadata.len())).unwrap_or(usize::MAX);
    let mut bytes = Vec::with_capacity(capacity);
    file.take(limit).read_to_end(&mut bytes)?;
    Ok(bytes)
}

/// The path a buffer URI names inside `dir`, or why it would leave it.
/// `uri` is percent-decoded here; nothing is opened.
pub fn confined(dir: &Path, uri: &str) -> Result<PathBuf, ReadError> {
    let name = percent_decode(uri);
    if name.contains('\0') {
        return Err(ReadError::Outside("the URI contains a NUL byte"));
    }
    // Any scheme (file:, http:, …) or a drive letter (C:) has a colon
    // before the first slash.
    if let Some(colon) = name.find(':')
        && name.find(['/', '\\']).is_none_or(|slash| colon < slash)
    {
        return Err(ReadError::Outside("the URI has a scheme or drive letter"));
    }
    if name.starts_with(['/', '\\']) {
        return Err(ReadError::Outside("the URI is an absolute path"));
    }
    let relative = Path::new(&name);
    for c in relative.components() {
        match c {
            Component::Normal(_) | Component::CurDir => {}
            Component::ParentDir => return Err(ReadError::Outside("the URI climbs out with ..")),
            Component::RootDir | Component::Prefix(_) => {
                return Err(ReadError::Outside("the URI is an absolute path"));
            }
        }
    }
    // Backslashes are separators on Windows; `..\` is refused everywhere.
    if name.split(['/', '\\']).any(|part| part == "..") {
        return Err(ReadError::Outside("the URI climbs out with .."));
    }
    let root = dir.canonicalize()?;
    let path = root.join(relative).canonicalize()?;
    if !path.starts_with(&root) {
        return Err(ReadError::Outside(
            "the URI leads outside through a symlink",
        ));
    }
    Ok(path)
}

/// `%XX` escapes decoded (as glTF URIs are written); other bytes kept.
pub fn percent_decode(s: &str) -> String {
    let bytes = s.as_bytes();
    let mut out = Vec::with_capacity(bytes.len());
    let mut i = 0;
    while i < bytes.len() {
        let hex = bytes
            .get(i + 1..i + 3)
            .and_then(|h| std::str::from_utf8(h).ok())
            .and_then(|h| u8::from_str_radix(h, 16).ok());
        match (bytes[i], hex) {
            (b'%', Some(v)) => {
                out.push(v);
                i += 3;
            }
            (b, _) => {
                out.push(b);
                i += 1;
            }
        }
    }
    String::from_utf8_lossy(&out).into_owned()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn uris_that_leave_the_folder_are_refused_before_anything_is_opened() {
        let dir = std::env::temp_dir();
        for uri in [
            "/etc/passwd",
            "../etc/passwd",
            "a/../../etc/passwd",
            "%2e%2e/etc/passwd",
            "%2E%2E%2Fetc%2Fpasswd",
            "..\\etc\\passwd",
            "file:///etc/passwd",
            "C:/Windows/win.ini",
            "c:secret",
            "http://example.com/a.bin",
            "%2fetc%2fpasswd",
        ] {
            assert!(
                matches!(confined(&dir, uri), Err(ReadError::Outside(_))),
                "{uri} was not refused"
            );
        }
    }

    #[test]
    fn percent_escapes_decode() {
        assert_eq!(percent_decode("a%20b.bin"), "a b.bin");
        assert_eq!(percent_decode("100%"), "100%");
        assert_eq!(percent_decode("%zz"), "%zz");
    }

    #[cfg(unix)]
    #[test]
    fn special_files_are_refused_and_reads_are_bounded() {
        assert!(matches!(
            read_regular(Path::new("/dev/zero"), 1 << 20),
            Err(ReadError::NotRegular("a device"))
        ));
        assert!(matches!(
            read_regular(Path::new("/"), 1 << 20),
            Err(ReadError::NotRegular("a folder"))
        ));
        // /proc files report a length of 0 and are not regular files to fstat either way.
        let status = read_regular(Path::new("/proc/self/status"), 8);
        assert!(status.is_err(), "{status:?}");
    }

    #[test]
    fn a_prefix_read_stops_at_its_limit_and_at_the_file_s_end() {
        let path = std::env::temp_dir().join(format!("phong-lab-prefix-{}", std::process::id()));
        std::fs::write(&path, b"0123456789").unwrap();
        let short = read_prefix(&path, 4).map_err(|e| e.to_string());
        let whole = read_prefix(&path, 1 << 20).map_err(|e| e.to_string());
        let _ = std::fs::remove_file(&path);
        assert_eq!(short.as_deref(), Ok(&b"0123"[..]));
        // Asked for more than the file holds: all of it, and no more
        // allocated than it holds.
        let whole = whole.unwrap();
        assert_eq!(whole, b"0123456789");
        assert!(whole.capacity() <= 10 + 32, "{}", whole.capacity());
        assert!(matches!(
            read_prefix(Path::new("/dev/zero"), 8),
            Err(ReadError::NotRegular("a device"))
        ));
    }
}
