//! Just enough HTTP/1.1: read a request's head, write a response.

use std::io::{self, Read, Write};
use std::net::TcpStream;
use std::time::Instant;

/// Most bytes a request head may have.
const MAX_HEAD: usize = 8 * 1024;

/// The request line of a request: its method and target, verbatim.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Request {
    /// `GET`, `HEAD`, …
    pub method: String,
    /// The request target as sent, not decoded.
    pub target: String,
    /// The `Host` header, if there was exactly one.
    pub host: Option<String>,
}

/// Reads a request head (up to the blank line) and parses its request line
/// and `Host`; `None` when the peer sent garbage, too much, or did not send
/// the whole head by `deadline` (however it trickles its bytes).
pub fn read_request(stream: &mut TcpStream, deadline: Instant) -> Option<Request> {
    let mut head = Vec::new();
    let mut buf = [0u8; 1024];
    while !head.windows(4).any(|w| w == b"\r\n\r\n") && !head.windows(2).any(|w| w == b"\n\n") {
        let left = deadline.checked_duration_since(Instant::now())?;
        if left.is_zero() {
            return None;
        }
        stream.set_read_timeout(Some(left)).ok()?;
        let n = stream.read(&mut buf).ok()?;
        if n == 0 || head.len() + n > MAX_HEAD {
            return None;
        }
        head.extend_from_slice(&buf[..n]);
    }
    let text = std::str::from_utf8(&head).ok()?;
    let mut lines = text.lines();
    let mut request = parse_request_line(lines.next()?)?;
    let hosts: Vec<&str> = lines
        .filter_map(|l| l.split_once(':'))
        .filter(|(name, _)| name.eq_ignore_ascii_case("host"))
        .map(|(_, value)| value.trim())
        .collect();
    if let [host] = hosts.as_slice() {
        request.host = Some(host.to_string());
    }
    Some(request)
}

/// `METHOD TARGET HTTP/1.x`.
fn parse_request_line(line: &str) -> Option<Request> {
    let mut parts = line.trim_end().split(' ');
    let method = parts.next()?;
    let target = parts.next()?;
    let version = parts.next()?;
    if parts.next().is_some() || !version.starts_with("HTTP/1.") || method.is_empty() {
        return None;
    }
    Some(Request {
        method: method.to_string(),
        target: target.to_string(),
        host: None,
    })
}

/// Writes a whole response and closes the exchange (`Connection: close`).
pub fn respond(
    stream: &mut TcpStream,
    status: &str,
    content_type: &str,
    body: &[u8],
    with_body: bool,
) -> io::Result<()> {
    let head = format!(
        "HTTP/1.1 {status}\r\nContent-Type: {content_type}\r\nContent-Length: {}\r\n\
         Cache-Control: no-store\r\nX-Content-Type-Options: nosniff\r\nConnection: close\r\n\r\n",
        body.len()
    );
    stream.write_all(head.as_bytes())?;
    if with_body {
        stream.write_all(body)?;
    }
    stream.flush()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn request_lines_are_parsed_verbatim() {
        let r = parse_request_line("GET /%2e%2e/x HTTP/1.1\r").unwrap();
        assert_eq!(r.method, "GET");
        assert_eq!(r.target, "/%2e%2e/x");
        assert_eq!(parse_request_line("GET /"), None);
        assert_eq!(parse_request_line("GET / HTTP/2 x"), None);
    }
}
