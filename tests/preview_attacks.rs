//! The preview under attack: slow clients (slowloris), floods of idle
//! connections and of held `/events` streams never keep a normal client
//! from an answer within a second, and requests for another `Host` (DNS
//! rebinding) are refused.

mod preview_common;

use preview_common::{project, Served};
use std::io::{Read, Write};
use std::net::{SocketAddr, TcpStream};
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::Arc;
use std::time::{Duration, Instant};

/// `GET /` with a proper `Host`, as a browser sends it: the status code and
/// how long the whole answer took.
fn timed_get(addr: SocketAddr, host: &str) -> (u16, Duration) {
    let start = Instant::now();
    let mut s = TcpStream::connect(addr).unwrap();
    s.set_read_timeout(Some(Duration::from_secs(5))).unwrap();
    write!(s, "GET /sheet.svg HTTP/1.1\r\nHost: {host}\r\n\r\n").unwrap();
    let mut response = Vec::new();
    let _ = s.read_to_end(&mut response);
    let text = String::from_utf8_lossy(&response);
    let code = text
        .split(' ')
        .nth(1)
        .and_then(|c| c.parse().ok())
        .unwrap_or(0);
    (code, start.elapsed())
}

/// Normal requests, one every 200 ms for `for_how_long`: each must be a 200
/// within a second.
fn normal_client_is_served(addr: SocketAddr, for_how_long: Duration) {
    let host = format!("127.0.0.1:{}", addr.port());
    let start = Instant::now();
    let mut n = 0;
    while start.elapsed() < for_how_long {
        let (code, took) = timed_get(addr, &host);
        assert_eq!(code, 200, "request {n} after {:?}", start.elapsed());
        assert!(took < Duration::from_secs(1), "request {n} took {took:?}");
        n += 1;
        std::thread::sleep(Duration::from_millis(200));
    }
}

#[test]
fn slowloris_does_not_lock_out_a_normal_client() {
    let dir = project("slowloris");
    let served = Served::start(&dir);
    let addr = served.addr;
    let stop = Arc::new(AtomicBool::new(false));
    // 64 attackers, each keeping a connection open at one byte a second
    // and opening another whenever the server closes it.
    let attackers: Vec<_> = (0..64)
        .map(|_| {
            let stop = Arc::clone(&stop);
            std::thread::spawn(move || {
                let request = b"GET / HTTP/1.1\r\nHost: localhost\r\nX-Slow: aaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaa\r\n\r\n";
                while !stop.load(Ordering::Relaxed) {
                    let Ok(mut s) = TcpStream::connect(addr) else { continue };
                    for b in request.iter().take(request.len() - 2) {
                        if stop.load(Ordering::Relaxed) || s.write_all(&[*b]).is_err() {
                            break;
                        }
                        std::thread::sleep(Duration::from_secs(1));
                    }
                }
            })
        })
        .collect();
    std::thread::sleep(Duration::from_millis(500));
    normal_client_is_served(addr, Duration::from_secs(6));
    stop.store(true, Ordering::Relaxed);
    for a in attackers {
        a.join().unwrap();
    }
}

#[test]
fn a_thousand_idle_connections_do_not_lock_out_a_normal_client() {
    let dir = project("idle_flood");
    let served = Served::start(&dir);
    let idle: Vec<TcpStream> = (0..1000)
        .filter_map(|_| TcpStream::connect(served.addr).ok())
        .collect();
    assert!(idle.len() > 900, "only {} connections opened", idle.len());
    normal_client_is_served(served.addr, Duration::from_secs(3));
    drop(idle);
}

#[test]
fn seventy_held_event_streams_do_not_lock_out_a_normal_client() {
    let dir = project("event_flood");
    let served = Served::start(&dir);
    let host = format!("localhost:{}", served.addr.port());
    let streams: Vec<TcpStream> = (0..70)
        .map(|_| {
            let mut s = TcpStream::connect(served.addr).unwrap();
            write!(s, "GET /events HTTP/1.1\r\nHost: {host}\r\n\r\n").unwrap();
            s
        })
        .collect();
    std::thread::sleep(Duration::from_millis(300));
    normal_client_is_served(served.addr, Duration::from_secs(2));
    drop(streams);
}

#[test]
fn requests_for_another_host_are_refused() {
    let dir = project("host");
    let served = Served::start(&dir);
    let port = served.addr.port();
    for bad in [
        format!("rebound.example:{port}"),
        format!("localhost:{}", port ^ 1),
    ] {
        assert_eq!(timed_get(served.addr, &bad).0, 421, "{bad}");
    }
    for good in [format!("localhost:{port}"), format!("127.0.0.1:{port}")] {
        assert_eq!(timed_get(served.addr, &good).0, 200, "{good}");
    }
}

#[test]
fn serving_on_every_interface_is_warned_about() {
    let dir = project("all_interfaces");
    let served = Served::start_on(&dir, "0.0.0.0:0");
    assert!(served.log().contains("warning[W0901]"), "{}", served.log());
    let local = Served::start(&project("loopback_only"));
    assert!(!local.log().contains("W0901"), "{}", local.log());
}
