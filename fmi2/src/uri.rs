//! The `fmuResourceLocation` URI (RFC 3986 `file` URI, percent-encoded) to a local path.

use std::path::PathBuf;

/// Decode `%XX` escapes; refuse a malformed escape.
fn percent_decode(s: &str) -> Result<Vec<u8>, String> {
    let b = s.as_bytes();
    let mut out = Vec::with_capacity(b.len());
    let mut i = 0;
    while i < b.len() {
        if b[i] == b'%' {
            let hex = b
                .get(i + 1..i + 3)
                .and_then(|h| std::str::from_utf8(h).ok())
                .and_then(|h| u8::from_str_radix(h, 16).ok())
                .ok_or_else(|| format!("malformed percent escape at byte {i} of \"{s}\""))?;
            out.push(hex);
            i += 3;
        } else {
            out.push(b[i]);
            i += 1;
        }
    }
    Ok(out)
}

/// The local directory a resource-location URI names.
///
/// Accepts `file:///abs/path`, `file://localhost/abs/path` and `file:/abs/path`, with percent escapes
/// (spaces as `%20`, braces as `%7B`/`%7D`, non-ASCII as UTF-8 bytes). Unescaped spaces and braces,
/// which some masters send, are taken literally. Other schemes and remote hosts are refused.
pub fn resource_path(uri: &str) -> Result<PathBuf, String> {
    let rest = uri
        .strip_prefix("file:")
        .or_else(|| uri.strip_prefix("FILE:"))
        .ok_or_else(|| format!("resource location \"{uri}\" is not a file: URI"))?;
    // Windows masters write backslashes and drive letters in many ways: "file:///C:/x",
    // "file:/C:/x", "file://C:/x" (the drive where the host goes) and "file:///C:\x".
    let rest = rest.replace('\\', "/");
    let rest = rest.as_str();
    let drive_as_host = |s: &str| {
        let b = s.as_bytes();
        b.len() >= 2 && b[0].is_ascii_alphabetic() && b[1] == b':' && (b.len() == 2 || b[2] == b'/')
    };
    let path = if let Some(after) = rest.strip_prefix("//") {
        let (host, path) = match after.find('/') {
            Some(i) => after.split_at(i),
            None => (after, ""),
        };
        if drive_as_host(after) {
            // "file://C:/x": no host, the path starts at the drive.
            return resource_path(&format!("file:///{after}"));
        }
        if !(host.is_empty() || host.eq_ignore_ascii_case("localhost")) {
            return Err(format!(
                "resource location \"{uri}\" names the remote host \"{host}\""
            ));
        }
        path
    } else {
        rest
    };
    if !path.starts_with('/') {
        return Err(format!("resource location \"{uri}\" has no absolute path"));
    }
    let path = path.split(['?', '#']).next().unwrap_or(path);
    let bytes = percent_decode(path)?;
    // A Windows drive ("/C:/x") loses its leading slash.
    let bytes = if bytes.len() >= 3
        && bytes[0] == b'/'
        && bytes[2] == b':'
        && bytes[1].is_ascii_alphabetic()
    {
        bytes[1..].to_vec()
    } else {
        bytes
    };
    #[cfg(unix)]
    {
        use std::os::unix::ffi::OsStringExt;
        Ok(PathBuf::from(std::ffi::OsString::from_vec(bytes)))
    }
    #[cfg(not(unix))]
    {
        String::from_utf8(bytes)
            .map(PathBuf::from)
            .map_err(|_| format!("resource location \"{uri}\" is not UTF-8"))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn decodes_the_forms_masters_send() {
        assert_eq!(
            resource_path("file:///data/a%20b/%7Bx%7D/resources").unwrap(),
            PathBuf::from("/data/a b/{x}/resources")
        );
        assert_eq!(
            resource_path("file://localhost/opt/r").unwrap(),
            PathBuf::from("/opt/r")
        );
        assert_eq!(
            resource_path("file:/opt/r/").unwrap(),
            PathBuf::from("/opt/r/")
        );
        assert_eq!(
            resource_path("file:///data/with space/{b}").unwrap(),
            PathBuf::from("/data/with space/{b}")
        );
        assert_eq!(
            resource_path("file:///data/%C3%A9t%C3%A9").unwrap(),
            PathBuf::from("/data/été")
        );
        assert_eq!(
            resource_path("file:///C:/Users/x").unwrap(),
            PathBuf::from("C:/Users/x")
        );
    }

    #[test]
    fn windows_locations_in_the_forms_masters_write() {
        for uri in [
            "file:///C:/Program%20Files/Tool/fmu/resources",
            "file:/C:/Program%20Files/Tool/fmu/resources",
            "file://C:/Program%20Files/Tool/fmu/resources",
            "file:///C:\\Program Files\\Tool\\fmu\\resources",
            "file://localhost/C:/Program%20Files/Tool/fmu/resources",
        ] {
            assert_eq!(
                resource_path(uri),
                Ok(PathBuf::from("C:/Program Files/Tool/fmu/resources")),
                "{uri}"
            );
        }
    }

    #[test]
    fn refuses_what_is_not_a_local_file() {
        assert!(resource_path("http://host/x").is_err());
        assert!(resource_path("file://server/share").is_err());
        // A two-letter host is a host, not a drive; a drive as host is "X:" alone or "X:/...".
        assert_eq!(
            resource_path("file://ab/x"),
            Err("resource location \"file://ab/x\" names the remote host \"ab\"".into())
        );
        assert!(resource_path("file://C:x/y").is_err());
        assert_eq!(resource_path("file://C:"), resource_path("file:///C:"));
        assert!(resource_path("file:relative/x").is_err());
        assert!(resource_path("file:///bad%2").is_err());
        assert!(resource_path("file:///bad%zz").is_err());
        assert!(resource_path("").is_err());
    }
}
