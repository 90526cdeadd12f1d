//! Just enough HTTP/1.1: read a request's head, write a response.

use std::io::{self, Read, Write};
use std::net::TcpStream;

/// Most bytes a request head may have.
const MAX_HEAD: usize = 8 * 1024;

/// The request line of a request: its method and target, verbatim.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Request {
    /// `GET`, `HEAD`, …
    pub method: String,
    /// The request target as sent, not decoded.
    pub target: String,
}

/// Reads a request head (up to the blank line) and parses its request line;
/// `None` when the peer sent garbage, too much, or nothing in time.
pub fn read_request(stream: &mut TcpStream) -> Option<Request> {
    let mut head = Vec::new();
    let mut buf = [0u8; 1024];
    while !head.windows(4).any(|w| w == b"\r\n\r\n") && !head.windows(2).any(|w| w == b"\n\n") {
        let n = stream.read(&mut buf).ok()?;
        if n == 0 || head.len() + n > MAX_HEAD {
            return None;
        }
        head.extend_from_slice(&buf[..n]);
    }
    let text = std::str::from_utf8(&head).ok()?;
    parse_request_line(text.lines().next()?)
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
