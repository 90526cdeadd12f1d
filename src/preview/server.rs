//! The preview's HTTP server: one thread accepting, one short-lived thread
//! per connection, so nothing here ever blocks the watch loop.
//!
//! Hostile clients cannot lock others out: a request head must arrive
//! whole within [`REQUEST_DEADLINE`], the connections waiting for theirs
//! and the held `/events` streams are bounded overall and per client, the
//! oldest giving way to a new one ([`super::admission`]), and a request
//! whose `Host` is not the preview's own is refused ([`super::host`]).

use super::admission::Admission;
use super::http::{read_request, respond};
use super::state::Shared;
use std::io::{self, Write};
use std::net::{SocketAddr, TcpListener, TcpStream};
use std::sync::Arc;
use std::time::{Duration, Instant};

/// How long a client may take to send its whole request head.
pub const REQUEST_DEADLINE: Duration = Duration::from_secs(2);
/// How long writing a response may stall.
const WRITE_TIMEOUT: Duration = Duration::from_secs(10);
/// The stack of a connection's thread (it holds one small request).
const CONNECTION_STACK: usize = 256 * 1024;
/// How often an idle event stream gets a comment, to notice closed pages.
const KEEPALIVE: Duration = Duration::from_secs(15);

/// The resources the preview serves; nothing else exists.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Resource {
    /// `/`: the page.
    Page,
    /// `/preview.js`: the page's script, compiled into the binary.
    Script,
    /// `/sheet.svg`: the storyboard sheet of the last good build.
    Sheet,
    /// `/animation.json`: the joint positions of the last good build.
    Animation,
    /// `/events`: server-sent events, one `update` per publication.
    Events,
}

impl Resource {
    /// The resource a request target names: an exact match of the whole
    /// target, undecoded, so no path is ever resolved or looked up on disk.
    pub fn of(target: &str) -> Option<Resource> {
        match target {
            "/" => Some(Resource::Page),
            "/preview.js" => Some(Resource::Script),
            "/sheet.svg" => Some(Resource::Sheet),
            "/animation.json" => Some(Resource::Animation),
            "/events" => Some(Resource::Events),
            _ => None,
        }
    }
}

/// Listens on `addr` and serves the preview of `shared` from a new thread;
/// returns the address actually bound (port 0 picks a free one).
pub fn serve(addr: SocketAddr, shared: Arc<Shared>) -> io::Result<SocketAddr> {
    let listener = TcpListener::bind(addr)?;
    let local = listener.local_addr()?;
    let admission = Admission::default();
    std::thread::Builder::new()
        .name("preview-server".into())
        .spawn(move || {
            for stream in listener.incoming().flatten() {
                let Ok(peer) = stream.peer_addr() else {
                    continue;
                };
                let Ok(ticket) = admission.admit(peer.ip(), &stream) else {
                    continue;
                };
                let shared = Arc::clone(&shared);
                // A thread that cannot start drops the connection and its ticket.
                let _ = std::thread::Builder::new()
                    .name("preview-connection".into())
                    .stack_size(CONNECTION_STACK)
                    .spawn(move || {
                        let _ = handle(stream, local, &shared, &ticket);
                    });
            }
        })?;
    Ok(local)
}

/// Answers one connection.
fn handle(
    mut stream: TcpStream,
    local: SocketAddr,
    shared: &Shared,
    ticket: &super::admission::Ticket,
) -> io::Result<()> {
    stream.set_write_timeout(Some(WRITE_TIMEOUT))?;
    let request = read_request(&mut stream, Instant::now() + REQUEST_DEADLINE);
    let Some(request) = request else {
        ticket.served();
        return respond(
            &mut stream,
            "400 Bad Request",
            "text/plain",
            b"bad request\n",
            true,
        );
    };
    if !super::host::allowed(request.host.as_deref(), local) {
        ticket.served();
        return respond(
            &mut stream,
            "421 Misdirected Request",
            "text/plain",
            b"this is the ekonte preview; open it as http://localhost:PORT/\n",
            true,
        );
    }
    if Resource::of(&request.target) == Some(Resource::Events) && request.method == "GET" {
        ticket.streaming();
    } else {
        ticket.served();
    }
    let Some(resource) = Resource::of(&request.target) else {
        return not_found(&mut stream);
    };
    let with_body = match request.method.as_str() {
        "GET" => true,
        "HEAD" => false,
        _ => {
            return respond(
                &mut stream,
                "405 Method Not Allowed",
                "text/plain",
                b"method not allowed\n",
                true,
            )
        }
    };
    let snap = shared.snapshot();
    let ok = "200 OK";
    match resource {
        Resource::Page => {
            let html = super::page::page(&snap);
            respond(
                &mut stream,
                ok,
                "text/html; charset=utf-8",
                html.as_bytes(),
                with_body,
            )
        }
        Resource::Script => respond(
            &mut stream,
            ok,
            "text/javascript; charset=utf-8",
            super::page::SCRIPT.as_bytes(),
            with_body,
        ),
        Resource::Sheet => match &snap.build {
            Some(b) => respond(
                &mut stream,
                ok,
                "image/svg+xml",
                b.sheet.as_bytes(),
                with_body,
            ),
            None => not_found(&mut stream),
        },
        Resource::Animation => match &snap.build {
            Some(b) => respond(
                &mut stream,
                ok,
                "application/json",
                b.animation.as_bytes(),
                with_body,
            ),
            None => not_found(&mut stream),
        },
        Resource::Events if with_body => events(stream, shared),
        Resource::Events => respond(&mut stream, ok, "text/event-stream", b"", false),
    }
}

fn not_found(stream: &mut TcpStream) -> io::Result<()> {
    respond(stream, "404 Not Found", "text/plain", b"not found\n", true)
}

/// Streams `update` events: the current generation at once, then each new
/// one, until the page goes away.
fn events(mut stream: TcpStream, shared: &Shared) -> io::Result<()> {
    stream.write_all(
        b"HTTP/1.1 200 OK\r\nContent-Type: text/event-stream\r\nCache-Control: no-store\r\n\
          Connection: close\r\n\r\nretry: 1000\n\n",
    )?;
    let mut seen = shared.snapshot().generation;
    write!(stream, "event: update\ndata: {seen}\n\n")?;
    stream.flush()?;
    loop {
        let now = shared.wait_change(seen, KEEPALIVE);
        if now == seen {
            stream.write_all(b": keepalive\n\n")?;
        } else {
            seen = now;
            write!(stream, "event: update\ndata: {seen}\n\n")?;
        }
        stream.flush()?;
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn only_the_exact_targets_name_resources() {
        assert_eq!(Resource::of("/"), Some(Resource::Page));
        assert_eq!(Resource::of("/animation.json"), Some(Resource::Animation));
        for bad in [
            "",
            "/../etc/passwd",
            "/%2e%2e/",
            "//etc/passwd",
            "/animation.json/../x",
            "/animation.json?x",
            "/index.html",
            "http://host/",
            "*",
        ] {
            assert_eq!(Resource::of(bad), None, "{bad}");
        }
    }
}
