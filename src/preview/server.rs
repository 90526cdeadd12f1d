//! The preview's HTTP server: one thread accepting, one short-lived thread
//! per connection, so nothing here ever blocks the watch loop.

use super::http::{read_request, respond};
use super::state::Shared;
use std::io::{self, Write};
use std::net::{SocketAddr, TcpListener, TcpStream};
use std::sync::atomic::{AtomicUsize, Ordering};
use std::sync::Arc;
use std::time::Duration;

/// Most connections served at once; more are turned away with a 503.
const MAX_CONNECTIONS: usize = 64;
/// How long a client may take to send its request.
const READ_TIMEOUT: Duration = Duration::from_secs(10);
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
    let active = Arc::new(AtomicUsize::new(0));
    std::thread::Builder::new()
        .name("preview-server".into())
        .spawn(move || {
            for stream in listener.incoming().flatten() {
                let shared = Arc::clone(&shared);
                let active = Arc::clone(&active);
                if active.fetch_add(1, Ordering::SeqCst) >= MAX_CONNECTIONS {
                    active.fetch_sub(1, Ordering::SeqCst);
                    let mut stream = stream;
                    let _ = respond(
                        &mut stream,
                        "503 Service Unavailable",
                        "text/plain",
                        b"busy\n",
                        true,
                    );
                    continue;
                }
                let spawned = std::thread::Builder::new()
                    .name("preview-connection".into())
                    .spawn(move || {
                        let _ = handle(stream, &shared);
                        active.fetch_sub(1, Ordering::SeqCst);
                    });
                if spawned.is_err() {
                    // The closure (and its count) was dropped with the error.
                    continue;
                }
            }
        })?;
    Ok(local)
}

/// Answers one connection.
fn handle(mut stream: TcpStream, shared: &Shared) -> io::Result<()> {
    stream.set_read_timeout(Some(READ_TIMEOUT))?;
    stream.set_write_timeout(Some(READ_TIMEOUT))?;
    let Some(request) = read_request(&mut stream) else {
        return respond(
            &mut stream,
            "400 Bad Request",
            "text/plain",
            b"bad request\n",
            true,
        );
    };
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
