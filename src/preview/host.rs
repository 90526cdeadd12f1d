//! Which `Host` a request may name: the preview answers only requests meant
//! for it, so that a web page whose domain was rebound to 127.0.0.1 (DNS
//! rebinding) cannot read the storyboard through the visitor's browser.

use std::net::{IpAddr, SocketAddr};

/// Whether a request with this `Host` header may be answered by a server
/// bound to `local`: `localhost`, `127.0.0.1` or `[::1]` (any loopback
/// address), or the bound address itself, with the server's port or none;
/// when bound to every interface (`0.0.0.0`, `[::]`), any IP address with
/// the port. A domain name other than `localhost` never is.
pub fn allowed(host: Option<&str>, local: SocketAddr) -> bool {
    let Some(host) = host else { return false };
    let (name, port) = split(host);
    if port.is_some_and(|p| p != local.port()) {
        return false;
    }
    if name.eq_ignore_ascii_case("localhost") {
        return true;
    }
    let Ok(ip) = name.parse::<IpAddr>() else {
        return false;
    };
    ip.is_loopback() || ip == local.ip() || local.ip().is_unspecified()
}

/// `name[:port]`, the name without its IPv6 brackets; a port that is not a
/// number is taken as port 0 (never the server's).
fn split(host: &str) -> (&str, Option<u16>) {
    let (name, port) = if let Some(rest) = host.strip_prefix('[') {
        match rest.split_once(']') {
            Some((name, tail)) => (name, tail.strip_prefix(':')),
            None => (rest, None),
        }
    } else {
        match host.rsplit_once(':') {
            Some((name, port)) => (name, Some(port)),
            None => (host, None),
        }
    };
    (name, port.map(|p| p.parse().unwrap_or(0)))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn loopback_names_with_the_port_are_allowed_others_not() {
        let local: SocketAddr = "127.0.0.1:8137".parse().unwrap();
        for ok in [
            "localhost",
            "localhost:8137",
            "127.0.0.1:8137",
            "[::1]:8137",
            "LOCALHOST:8137",
        ] {
            assert!(allowed(Some(ok), local), "{ok}");
        }
        for bad in [
            "evil.example:8137",
            "localhost:80",
            "127.0.0.1:x",
            "localhost.evil.example",
            "",
            "[::1]:1",
        ] {
            assert!(!allowed(Some(bad), local), "{bad}");
        }
        assert!(!allowed(None, local));
        let all: SocketAddr = "0.0.0.0:8137".parse().unwrap();
        assert!(allowed(Some("192.168.1.20:8137"), all));
        assert!(!allowed(Some("rebound.example:8137"), all));
    }
}
