//! Who gets a connection: a bounded number of connections, each client (IP
//! address) with its own share, and no way for idle or slow clients to keep
//! a prompt one out.
//!
//! A connection that has not yet sent its whole request head is *pending*.
//! When the pending connections are at their limit (all of them, or the
//! client's share), the oldest pending one is dropped to make room: a client
//! sending its request at once is answered, while one trickling a byte a
//! second (slowloris) or opening a thousand idle connections only pushes
//! out its own oldest. Held `/events` streams are counted apart, with the
//! same rule: the oldest is closed (the page reconnects by itself).

use std::collections::VecDeque;
use std::net::{IpAddr, Shutdown, TcpStream};
use std::sync::{Arc, Mutex};

/// Most connections waiting for their request head, over all clients.
pub const MAX_PENDING: usize = 256;
/// Most pending connections of one client.
pub const MAX_PENDING_PER_CLIENT: usize = 128;
/// Most `/events` streams held open, over all clients.
pub const MAX_STREAMS: usize = 64;
/// Most `/events` streams held open by one client.
pub const MAX_STREAMS_PER_CLIENT: usize = 32;

/// Which list a connection is in.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Kind {
    Pending,
    Stream,
}

struct Entry {
    id: u64,
    client: IpAddr,
    kind: Kind,
    /// A handle on the socket, to close it from here.
    stream: TcpStream,
}

#[derive(Default)]
struct Inner {
    next: u64,
    /// Oldest first.
    entries: VecDeque<Entry>,
}

/// The connections being served, shared by the accepting thread and the
/// connection threads.
#[derive(Clone, Default)]
pub struct Admission(Arc<Mutex<Inner>>);

/// A connection's place in the [`Admission`]; leaving it when dropped.
pub struct Ticket {
    admission: Admission,
    id: u64,
}

impl Admission {
    /// Admits a new connection from `client` as pending, closing the oldest
    /// pending connection (of this client when it is at its share) if the
    /// limit is reached.
    pub fn admit(&self, client: IpAddr, stream: &TcpStream) -> std::io::Result<Ticket> {
        let handle = stream.try_clone()?;
        let mut inner = self.lock();
        inner.make_room(client, Kind::Pending);
        let id = inner.next;
        inner.next += 1;
        inner.entries.push_back(Entry {
            id,
            client,
            kind: Kind::Pending,
            stream: handle,
        });
        Ok(Ticket {
            admission: self.clone(),
            id,
        })
    }

    fn lock(&self) -> std::sync::MutexGuard<'_, Inner> {
        self.0.lock().unwrap_or_else(|p| p.into_inner())
    }

    /// How many connections are pending and how many are streams.
    pub fn counts(&self) -> (usize, usize) {
        let inner = self.lock();
        let pending = inner
            .entries
            .iter()
            .filter(|e| e.kind == Kind::Pending)
            .count();
        (pending, inner.entries.len() - pending)
    }
}

impl Inner {
    /// Closes the oldest connections of `kind` until one more fits.
    fn make_room(&mut self, client: IpAddr, kind: Kind) {
        let (all, per_client) = match kind {
            Kind::Pending => (MAX_PENDING, MAX_PENDING_PER_CLIENT),
            Kind::Stream => (MAX_STREAMS, MAX_STREAMS_PER_CLIENT),
        };
        let mine = |e: &Entry| e.kind == kind && e.client == client;
        if self.entries.iter().filter(|e| mine(e)).count() >= per_client {
            self.close_oldest(|e| mine(e));
        }
        if self.entries.iter().filter(|e| e.kind == kind).count() >= all {
            self.close_oldest(|e| e.kind == kind);
        }
    }

    fn close_oldest(&mut self, which: impl Fn(&Entry) -> bool) {
        if let Some(i) = self.entries.iter().position(which) {
            if let Some(e) = self.entries.remove(i) {
                // Its thread sees the end of the stream and returns.
                let _ = e.stream.shutdown(Shutdown::Both);
            }
        }
    }
}

impl Ticket {
    /// The request head was read: the connection is no longer pending.
    pub fn served(&self) {
        let mut inner = self.admission.lock();
        if let Some(i) = inner.entries.iter().position(|e| e.id == self.id) {
            inner.entries.remove(i);
        }
    }

    /// The connection holds an `/events` stream: counted among the streams.
    pub fn streaming(&self) {
        let mut inner = self.admission.lock();
        let Some(i) = inner.entries.iter().position(|e| e.id == self.id) else {
            return;
        };
        let Some(mut entry) = inner.entries.remove(i) else {
            return;
        };
        inner.make_room(entry.client, Kind::Stream);
        entry.kind = Kind::Stream;
        inner.entries.push_back(entry);
    }
}

impl Drop for Ticket {
    fn drop(&mut self) {
        self.served();
    }
}
