//! The `fmuResourceLocation` of `fmi2Instantiate` as a directory path.
//!
//! FMI 2.0 passes the unzipped `resources/` folder as a URI (RFC 3986, in practice RFC 8089
//! `file:` URIs), and importers spell it in every legal way and a few illegal ones:
//! `file:///C:/dir/resources/`, `file:/C:/dir/resources`, `file://localhost/home/x%20y/`,
//! `file://server/share/dir` (a UNC path on Windows), `file:////server/share/dir`, unescaped
//! spaces, a trailing slash or none, and sometimes a bare path. [`directory`] turns each into a
//! path in the style of one platform, so that both styles are tested on any machine; the
//! instance keeps the native one ([`for_instance`]).

use super::logger::{Logger, Status};
use std::fmt;
use std::path::PathBuf;

/// Which platform's paths [`directory`] writes.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum PathStyle {
    /// `/home/x y/resources`.
    Unix,
    /// `C:\dir\resources`, `\\server\share\dir`.
    Windows,
}

impl PathStyle {
    /// The style of the platform this binary runs on.
    pub const NATIVE: PathStyle = if cfg!(windows) {
        PathStyle::Windows
    } else {
        PathStyle::Unix
    };
}

/// Why a resource location is not a local directory.
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum UriError {
    /// A URI of another scheme than `file:` (the scheme given).
    Scheme(String),
    /// A `file://host/...` URI on a platform without UNC paths (the host given).
    RemoteHost(String),
    /// A `%` not followed by two hexadecimal digits.
    BadEscape,
    /// The percent-decoded path is not UTF-8.
    NotUtf8,
    /// A relative path: the standard asks for an absolute one.
    Relative,
}

impl fmt::Display for UriError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            UriError::Scheme(s) => write!(f, "the scheme {s:?} is not file:"),
            UriError::RemoteHost(h) => {
                write!(
                    f,
                    "the host {h:?} is not local and this platform has no UNC paths"
                )
            }
            UriError::BadEscape => write!(f, "a '%' is not followed by two hexadecimal digits"),
            UriError::NotUtf8 => write!(f, "the percent-decoded path is not UTF-8"),
            UriError::Relative => write!(f, "the path is relative, not absolute"),
        }
    }
}

/// The directory a resource location names, in `style`, without a trailing separator (except
/// for a root such as `/` or `C:\`).
///
/// `file:` is matched without regard to case; a `localhost` or empty host is this machine; the
/// query and fragment are dropped; percent escapes are decoded after the host is split off. A
/// string without a scheme is taken as a path as it is, if it is absolute.
pub fn directory(location: &str, style: PathStyle) -> Result<String, UriError> {
    let path = match scheme(location) {
        Some(s) if s.eq_ignore_ascii_case("file") => {
            let rest = &location[s.len() + 1..];
            let rest = &rest[..rest.find(['?', '#']).unwrap_or(rest.len())];
            let (host, path) = match rest.strip_prefix("//") {
                Some(authority) => {
                    let end = authority.find('/').unwrap_or(authority.len());
                    authority.split_at(end)
                }
                None => ("", rest),
            };
            let path = percent_decode(path)?;
            if host.is_empty() || host.eq_ignore_ascii_case("localhost") {
                path
            } else if style == PathStyle::Windows {
                format!("//{}{path}", percent_decode(host)?)
            } else {
                return Err(UriError::RemoteHost(host.to_string()));
            }
        }
        Some(s) => return Err(UriError::Scheme(s.to_string())),
        None => location.to_string(),
    };
    match style {
        PathStyle::Unix => unix_path(&path),
        PathStyle::Windows => windows_path(&path),
    }
}

/// [`directory`] in the native style.
pub fn native_directory(location: &str) -> Result<PathBuf, UriError> {
    directory(location, PathStyle::NATIVE).map(PathBuf::from)
}

/// What the instance stores: None for a NULL or empty location (the FMU needs none), the
/// directory otherwise. An unusable location is logged as a warning and stored as None:
/// the FMU reads no resource, so instantiation goes on (`function` names the call in the log).
pub fn for_instance(
    function: &str,
    location: Option<&str>,
    logger: &mut Logger,
) -> Option<PathBuf> {
    let location = location.filter(|l| !l.is_empty())?;
    native_directory(location)
        .map_err(|why| {
            logger.log(
                Status::Warning,
                &format!("{function}: fmuResourceLocation {location:?} is not usable: {why}; the FMU needs no resources and goes on"),
            )
        })
        .ok()
}

/// The scheme of a URI (`file` of `file:///x`), or None. A single letter before the colon is a
/// Windows drive (`C:\x`), not a scheme.
fn scheme(s: &str) -> Option<&str> {
    let colon = s.find(':')?;
    let name = &s[..colon];
    let mut chars = name.chars();
    let first = chars.next()?;
    let valid = first.is_ascii_alphabetic()
        && chars.all(|c| c.is_ascii_alphanumeric() || "+-.".contains(c));
    (valid && name.len() > 1).then_some(name)
}

fn percent_decode(s: &str) -> Result<String, UriError> {
    let bytes = s.as_bytes();
    let mut out = Vec::with_capacity(bytes.len());
    let mut i = 0;
    while i < bytes.len() {
        if bytes[i] == b'%' {
            let hex = bytes.get(i + 1..i + 3).ok_or(UriError::BadEscape)?;
            let hex = std::str::from_utf8(hex).map_err(|_| UriError::BadEscape)?;
            if !hex.bytes().all(|b| b.is_ascii_hexdigit()) {
                return Err(UriError::BadEscape);
            }
            out.push(u8::from_str_radix(hex, 16).map_err(|_| UriError::BadEscape)?);
            i += 3;
        } else {
            out.push(bytes[i]);
            i += 1;
        }
    }
    String::from_utf8(out).map_err(|_| UriError::NotUtf8)
}

fn unix_path(path: &str) -> Result<String, UriError> {
    if !path.starts_with('/') {
        return Err(UriError::Relative);
    }
    let trimmed = path.trim_end_matches('/');
    Ok(if trimmed.is_empty() { "/" } else { trimmed }.to_string())
}

fn windows_path(path: &str) -> Result<String, UriError> {
    let path = path.replace('/', "\\");
    // "\C:\x" (from file:///C:/x) and the old "C|" spelling are drive paths.
    let body = path.strip_prefix('\\').unwrap_or(&path);
    let drive = body.as_bytes();
    if drive.len() >= 2 && drive[0].is_ascii_alphabetic() && matches!(drive[1], b':' | b'|') {
        let rest = body[2..].trim_end_matches('\\');
        return Ok(format!(
            "{}:\\{}",
            &body[..1],
            rest.trim_start_matches('\\')
        ));
    }
    if path.starts_with("\\\\") {
        // UNC, however many slashes the URI had: \\server\share\dir.
        return Ok(format!("\\\\{}", path.trim_matches('\\')));
    }
    if path.starts_with('\\') {
        // Rooted on the current drive.
        let trimmed = path.trim_end_matches('\\');
        return Ok(if trimmed.is_empty() { "\\" } else { trimmed }.to_string());
    }
    Err(UriError::Relative)
}

#[cfg(test)]
mod tests {
    use super::super::logger::tests::memory_sink;
    use super::*;
    use PathStyle::{Unix, Windows};

    fn ok(location: &str, style: PathStyle) -> String {
        directory(location, style).unwrap_or_else(|e| panic!("{location}: {e}"))
    }

    #[test]
    fn windows_drive_paths_in_every_spelling() {
        let want = r"C:\Program Files\My FMU\resources";
        for uri in [
            "file:///C:/Program%20Files/My%20FMU/resources/",
            "file:///C:/Program%20Files/My%20FMU/resources",
            "file:/C:/Program%20Files/My%20FMU/resources/",
            "file:/C:/Program Files/My FMU/resources",
            "file://localhost/C:/Program%20Files/My%20FMU/resources/",
            "FILE:///C%3A/Program%20Files/My%20FMU/resources/",
            "file:///C|/Program%20Files/My%20FMU/resources/",
            "file:C:/Program%20Files/My%20FMU/resources",
            r"C:\Program Files\My FMU\resources\",
            "C:/Program Files/My FMU/resources",
        ] {
            assert_eq!(ok(uri, Windows), want, "{uri}");
        }
        assert_eq!(ok("file:///C:/", Windows), r"C:\");
        assert_eq!(ok("file:///d:", Windows), r"d:\");
        assert_eq!(ok("file:///tmp/x/", Windows), r"\tmp\x");
    }

    #[test]
    fn windows_unc_paths() {
        let want = r"\\server\share\fmus\resources";
        for uri in [
            "file://server/share/fmus/resources/",
            "file://server/share/fmus/resources",
            "file:////server/share/fmus/resources/",
            "file://///server/share/fmus/resources",
            r"\\server\share\fmus\resources\",
        ] {
            assert_eq!(ok(uri, Windows), want, "{uri}");
        }
        assert_eq!(
            directory("file://server/share/x", Unix),
            Err(UriError::RemoteHost("server".into()))
        );
    }

    #[test]
    fn unix_paths_with_escapes_spaces_and_slashes() {
        let want = "/home/x y/fmu/resources";
        for uri in [
            "file:///home/x%20y/fmu/resources/",
            "file:///home/x%20y/fmu/resources",
            "file:/home/x%20y/fmu/resources/",
            "file:/home/x y/fmu/resources",
            "file://localhost/home/x%20y/fmu/resources/",
            "file://LOCALHOST/home/x%20y/fmu/resources?query#fragment",
            "/home/x y/fmu/resources/",
        ] {
            assert_eq!(ok(uri, Unix), want, "{uri}");
        }
        assert_eq!(ok("file:///tmp/caf%C3%A9/%25", Unix), "/tmp/café/%");
        assert_eq!(ok("file:///", Unix), "/");
        // A drive letter means nothing on Unix: the path is kept as it is.
        assert_eq!(ok("file:///C:/x/", Unix), "/C:/x");
    }

    #[test]
    fn unusable_locations_say_why() {
        let cases = [
            (
                "http://example.org/resources",
                UriError::Scheme("http".into()),
            ),
            ("file:///tmp/%zz", UriError::BadEscape),
            ("file:///tmp/%2", UriError::BadEscape),
            ("file:///tmp/%FF", UriError::NotUtf8),
            ("file:relative/dir", UriError::Relative),
            ("relative/dir", UriError::Relative),
        ];
        for (uri, err) in cases {
            assert_eq!(directory(uri, Unix).as_ref(), Err(&err), "{uri}");
            assert!(!err.to_string().is_empty());
        }
        assert_eq!(directory("resources", Windows), Err(UriError::Relative));
    }

    #[test]
    fn the_instance_warns_and_goes_on() {
        let (sink, records) = memory_sink();
        let mut logger = Logger::new(sink, false);
        assert_eq!(for_instance("fmi2Instantiate", None, &mut logger), None);
        assert_eq!(for_instance("fmi2Instantiate", Some(""), &mut logger), None);
        assert!(records.lock().unwrap().is_empty());
        let native = if cfg!(windows) {
            ("file:///C:/a%20b/", r"C:\a b")
        } else {
            ("file:///a%20b/", "/a b")
        };
        assert_eq!(
            for_instance("fmi2Instantiate", Some(native.0), &mut logger),
            Some(PathBuf::from(native.1))
        );
        assert_eq!(
            for_instance("fmi2Instantiate", Some("ftp://x/y"), &mut logger),
            None
        );
        let records = records.lock().unwrap();
        let (status, category, message) = records.last().cloned().expect("a warning");
        assert_eq!((status, category), (Status::Warning, "logStatusWarning"));
        assert!(
            message.contains("\"ftp://x/y\"") && message.contains("ftp"),
            "{message}"
        );
    }
}
