//! [`Connection`]: the WebSocket to the server, on a thread of its own, reconnecting with
//! backoff. It only moves bytes: the editor's frame never waits on the network, and the
//! protocol (authentication, sync, acknowledgements) is the [`crate::Client`]'s.
//!
//! The thread connects (`ws://`, or `wss://` through rustls with the web's root
//! certificates), tells the client [`Event::Open`], then reads with a short timeout so that
//! what the client queued is written within a millisecond or two. When the socket fails it
//! says [`Event::Closed`] with why, waits — 100 ms, doubling to 5 s, with a per-client
//! jitter — and tries again, until the client drops the connection. Messages queued while no
//! socket is open are dropped: the client re-syncs the document on every open.

use std::io::ErrorKind;
use std::net::{TcpStream, ToSocketAddrs};
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::mpsc::{channel, Receiver, Sender, TryRecvError};
use std::sync::Arc;
use std::thread::JoinHandle;
use std::time::Duration;

use tungstenite::protocol::WebSocketConfig;
use tungstenite::stream::MaybeTlsStream;
use tungstenite::{Message, WebSocket};

use crate::protocol::MAX_MESSAGE;

/// The first wait before reconnecting.
const FIRST_BACKOFF: Duration = Duration::from_millis(100);
/// The longest wait before reconnecting.
const LAST_BACKOFF: Duration = Duration::from_secs(5);
/// How long a read waits before the thread looks at what is queued to write.
const READ_SLICE: Duration = Duration::from_millis(1);
/// How long connecting and the handshake may take.
const CONNECT_TIMEOUT: Duration = Duration::from_secs(5);

/// What the connection thread tells the client.
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum Event {
    /// A socket is open (the first, or again after a failure).
    Open,
    /// A binary message from the server.
    Message(Vec<u8>),
    /// The socket failed or was closed, with why; the thread will try again.
    Closed(String),
}

/// A server address: `ws://host:port` or `wss://host:port`, and the path after it.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct ServerUrl {
    /// The URL without the document (`ws://127.0.0.1:1234`).
    pub base: String,
    /// Whether it is `wss://`.
    pub secure: bool,
    /// The host.
    pub host: String,
    /// The port (80 or 443 when not given).
    pub port: u16,
    /// The document's name (the URL's path, without its leading `/`).
    pub doc: String,
}

impl ServerUrl {
    /// Reads `ws://HOST:PORT/DOC` (or `wss://`).
    ///
    /// # Errors
    /// Another scheme, no host, a bad port, or no document.
    pub fn parse(url: &str) -> Result<Self, String> {
        let bad = |why: &str| format!("--join {url}: {why} (expected ws://HOST:PORT/DOC)");
        let (secure, rest) = if let Some(rest) = url.strip_prefix("ws://") {
            (false, rest)
        } else if let Some(rest) = url.strip_prefix("wss://") {
            (true, rest)
        } else {
            return Err(bad("not a ws:// or wss:// URL"));
        };
        let (authority, doc) = rest.split_once('/').unwrap_or((rest, ""));
        if doc.is_empty() {
            return Err(bad("no document named after the address"));
        }
        if doc.len() > 256 || doc.contains(['?', '#']) {
            return Err(bad(
                "the document's name must be a plain path of at most 256 bytes",
            ));
        }
        let (host, port) = match authority.rsplit_once(':') {
            Some((host, port)) => (
                host,
                port.parse::<u16>()
                    .map_err(|_| bad(&format!("bad port `{port}`")))?,
            ),
            None => (authority, if secure { 443 } else { 80 }),
        };
        if host.is_empty() {
            return Err(bad("no host"));
        }
        Ok(Self {
            base: format!("{}://{authority}", if secure { "wss" } else { "ws" }),
            secure,
            host: host.to_owned(),
            port,
            doc: doc.to_owned(),
        })
    }
}

/// The WebSocket thread's handle (see the module docs).
#[derive(Debug)]
pub struct Connection {
    outgoing: Sender<Vec<u8>>,
    events: Receiver<Event>,
    stop: Arc<AtomicBool>,
    thread: Option<JoinHandle<()>>,
}

impl Connection {
    /// Starts the thread connecting to `url`; `jitter` (the client id) spreads the
    /// reconnections of many clients.
    #[must_use]
    pub fn open(url: &ServerUrl, jitter: u64) -> Self {
        let (outgoing, to_send) = channel::<Vec<u8>>();
        let (tell, events) = channel::<Event>();
        let stop = Arc::new(AtomicBool::new(false));
        let url = url.clone();
        let stopping = Arc::clone(&stop);
        let thread = std::thread::Builder::new()
            .name("walkedit-collab".into())
            .spawn(move || run(&url, jitter, &to_send, &tell, &stopping))
            .ok();
        Self {
            outgoing,
            events,
            stop,
            thread,
        }
    }

    /// Queues a binary message.
    pub fn send(&self, bytes: Vec<u8>) {
        let _ = self.outgoing.send(bytes);
    }

    /// The events since the last call.
    #[must_use]
    pub fn poll(&self) -> Vec<Event> {
        let mut out = Vec::new();
        loop {
            match self.events.try_recv() {
                Ok(e) => out.push(e),
                Err(TryRecvError::Empty | TryRecvError::Disconnected) => return out,
            }
        }
    }

    /// The next event, waiting at most `timeout`.
    #[must_use]
    pub fn wait(&self, timeout: Duration) -> Option<Event> {
        self.events.recv_timeout(timeout).ok()
    }
}

impl Drop for Connection {
    fn drop(&mut self) {
        self.stop.store(true, Ordering::Relaxed);
        if let Some(thread) = self.thread.take() {
            let _ = thread.join();
        }
    }
}

type Socket = WebSocket<MaybeTlsStream<TcpStream>>;

/// The thread: connect, pump, back off, again.
fn run(
    url: &ServerUrl,
    jitter: u64,
    to_send: &Receiver<Vec<u8>>,
    tell: &Sender<Event>,
    stop: &AtomicBool,
) {
    let mut failures = 0u32;
    while !stop.load(Ordering::Relaxed) {
        match connect(url) {
            Ok(mut socket) => {
                failures = 0;
                // What was queued for an older socket is stale: the client re-syncs.
                while to_send.try_recv().is_ok() {}
                if tell.send(Event::Open).is_err() {
                    return;
                }
                let why = pump(&mut socket, to_send, tell, stop);
                let _ = socket.close(None);
                let _ = socket.flush();
                if tell.send(Event::Closed(why)).is_err() {
                    return;
                }
            }
            Err(why) => {
                failures += 1;
                if tell.send(Event::Closed(why)).is_err() {
                    return;
                }
            }
        }
        let wait = backoff(failures, jitter);
        let mut waited = Duration::ZERO;
        while waited < wait && !stop.load(Ordering::Relaxed) {
            std::thread::sleep(Duration::from_millis(10));
            waited += Duration::from_millis(10);
        }
    }
}

/// The wait after `failures` failed tries in a row: 100 ms doubling to 5 s, plus up to a
/// quarter more by `jitter`.
#[must_use]
pub fn backoff(failures: u32, jitter: u64) -> Duration {
    let base = FIRST_BACKOFF
        .saturating_mul(1u32 << failures.min(6))
        .min(LAST_BACKOFF);
    let spread = (jitter.wrapping_mul(0x9e37_79b9_7f4a_7c15) >> 54) % 256;
    base + base.mul_f64(spread as f64 / 1024.0)
}

/// Opens the socket: TCP with a timeout, then the (TLS and) WebSocket handshake.
fn connect(url: &ServerUrl) -> Result<Socket, String> {
    let address = (url.host.as_str(), url.port)
        .to_socket_addrs()
        .map_err(|e| format!("cannot resolve {}: {e}", url.host))?
        .next()
        .ok_or_else(|| format!("{} has no address", url.host))?;
    let stream = TcpStream::connect_timeout(&address, CONNECT_TIMEOUT)
        .map_err(|e| format!("cannot connect to {}: {e}", url.base))?;
    let _ = stream.set_nodelay(true);
    stream
        .set_read_timeout(Some(CONNECT_TIMEOUT))
        .map_err(|e| e.to_string())?;
    let config = WebSocketConfig::default()
        .max_message_size(Some(MAX_MESSAGE))
        .max_frame_size(Some(MAX_MESSAGE));
    let (socket, _) = tungstenite::client_tls_with_config(
        format!("{}/{}", url.base, url.doc),
        stream,
        Some(config),
        None,
    )
    .map_err(|e| format!("the handshake with {} failed: {e}", url.base))?;
    let tcp = match socket.get_ref() {
        MaybeTlsStream::Plain(s) => s,
        MaybeTlsStream::Rustls(s) => s.get_ref(),
        _ => return Err("an unknown stream".into()),
    };
    tcp.set_read_timeout(Some(READ_SLICE))
        .map_err(|e| e.to_string())?;
    Ok(socket)
}

/// Moves messages both ways until the socket fails or `stop`; returns why it ended.
fn pump(
    socket: &mut Socket,
    to_send: &Receiver<Vec<u8>>,
    tell: &Sender<Event>,
    stop: &AtomicBool,
) -> String {
    loop {
        if stop.load(Ordering::Relaxed) {
            return "closed by the client".into();
        }
        loop {
            match to_send.try_recv() {
                Ok(bytes) => {
                    if let Err(e) = socket.write(Message::Binary(bytes.into())) {
                        return format!("cannot send: {e}");
                    }
                }
                Err(TryRecvError::Empty) => break,
                Err(TryRecvError::Disconnected) => return "closed by the client".into(),
            }
        }
        match socket.flush() {
            Ok(()) => {}
            Err(tungstenite::Error::Io(e)) if is_timeout(e.kind()) => {}
            Err(e) => return format!("cannot send: {e}"),
        }
        match socket.read() {
            Ok(Message::Binary(bytes)) => {
                if tell.send(Event::Message(bytes.to_vec())).is_err() {
                    return "closed by the client".into();
                }
            }
            Ok(Message::Close(frame)) => {
                return frame.map_or_else(
                    || "the server closed the connection".into(),
                    |f| format!("the server closed the connection ({} {})", f.code, f.reason),
                );
            }
            Ok(_) => {}
            Err(tungstenite::Error::Io(e)) if is_timeout(e.kind()) => {}
            Err(e) => return format!("the connection failed: {e}"),
        }
    }
}

/// Whether an I/O error is a read timeout (nothing arrived in the slice).
fn is_timeout(kind: ErrorKind) -> bool {
    matches!(kind, ErrorKind::WouldBlock | ErrorKind::TimedOut)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn join_urls_are_read_and_bad_ones_refused() {
        let url = ServerUrl::parse("ws://127.0.0.1:1234/hall").expect("a URL");
        assert_eq!(
            (url.base.as_str(), url.port, url.doc.as_str(), url.secure),
            ("ws://127.0.0.1:1234", 1234, "hall", false)
        );
        let secure = ServerUrl::parse("wss://example.org/team/b1").expect("a URL");
        assert_eq!(
            (secure.port, secure.doc.as_str(), secure.secure),
            (443, "team/b1", true)
        );
        for bad in [
            "http://h/d",
            "ws://h:1234",
            "ws://h:1234/",
            "ws://:1/d",
            "ws://h:x/d",
        ] {
            assert!(ServerUrl::parse(bad).is_err(), "{bad}");
        }
    }

    #[test]
    fn backoff_doubles_to_a_ceiling() {
        assert!(backoff(0, 7) < backoff(1, 7));
        assert!(backoff(1, 7) < backoff(3, 7));
        assert!(backoff(30, 7) <= LAST_BACKOFF.mul_f64(1.25));
        assert!(backoff(30, 7) >= LAST_BACKOFF);
    }
}
