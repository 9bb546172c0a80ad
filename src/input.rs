//! Bounded reads of the files a user names: a regular file (not a device, FIFO or socket,
//! which may never end) of at most a stated size, read no further than one byte past it.

use std::io::Read;
use std::path::Path;

/// The bytes of the regular file `path`, at most `limit` of them; `what` names the kind of
/// file in the message (`"scenario file"`). The error is the reason alone, for the caller to
/// put beside the path.
pub fn read_bounded(path: &Path, limit: u64, what: &str) -> Result<Vec<u8>, String> {
    let meta = std::fs::metadata(path).map_err(|e| e.to_string())?;
    if meta.is_dir() {
        return Err(format!("is a directory, not a {what}"));
    }
    if !meta.is_file() {
        return Err(format!(
            "is not a regular file (a device, FIFO or socket); a {what} is read from a file"
        ));
    }
    let too_big = || {
        format!(
            "is larger than {}, the largest {what} pfaff reads",
            size(limit)
        )
    };
    if meta.len() > limit {
        return Err(too_big());
    }
    let mut bytes = Vec::new();
    std::fs::File::open(path)
        .map_err(|e| e.to_string())?
        .take(limit + 1)
        .read_to_end(&mut bytes)
        .map_err(|e| e.to_string())?;
    if bytes.len() as u64 > limit {
        return Err(too_big());
    }
    Ok(bytes)
}

/// [`read_bounded`] as UTF-8 text.
pub fn read_bounded_text(path: &Path, limit: u64, what: &str) -> Result<String, String> {
    String::from_utf8(read_bounded(path, limit, what)?).map_err(|e| {
        format!(
            "is not UTF-8 text (invalid byte at offset {})",
            e.utf8_error().valid_up_to()
        )
    })
}

fn size(bytes: u64) -> String {
    match bytes {
        b if b >= 1 << 30 && b % (1 << 30) == 0 => format!("{} GiB", b >> 30),
        b if b >= 1 << 20 && b % (1 << 20) == 0 => format!("{} MiB", b >> 20),
        b => format!("{b} bytes"),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn devices_directories_and_large_files_are_refused() {
        let e = read_bounded(Path::new("/dev/zero"), 1 << 20, "scenario file").unwrap_err();
        assert!(e.contains("not a regular file"), "{e}");
        let dir = std::env::temp_dir();
        let e = read_bounded(&dir, 1 << 20, "scenario file").unwrap_err();
        assert!(e.contains("is a directory"), "{e}");
        let f = dir.join(format!("pfaff-input-{}.txt", std::process::id()));
        std::fs::write(&f, vec![b'a'; 2048]).unwrap();
        let e = read_bounded(&f, 1024, "scenario file").unwrap_err();
        assert!(e.contains("larger than 1024 bytes"), "{e}");
        assert_eq!(read_bounded(&f, 2048, "x").unwrap().len(), 2048);
        std::fs::write(&f, [0xff, 0xfe]).unwrap();
        assert!(
            read_bounded_text(&f, 2048, "x")
                .unwrap_err()
                .contains("UTF-8")
        );
        let _ = std::fs::remove_file(&f);
    }
}
