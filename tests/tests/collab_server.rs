//! The collaboration server, `server/server.mjs` (issue 20): where it listens, how it refuses a
//! bad configuration, and several instances sharing one Redis. Documents converging between
//! clients are tested with the client.

use std::io::{Read, Write};
use std::net::TcpStream;
use std::time::{Duration, Instant};

use walkedit_tests::collab_server::{
    run_until_exit, server_command, write_tokens, HocuspocusServer, RedisServer, ScratchDir,
    ServerOptions,
};

fn options(dir: &std::path::Path) -> ServerOptions {
    ServerOptions {
        port: None,
        sqlite: dir.join("docs.sqlite"),
        tokens: write_tokens(dir, &[("secret-a", "alice"), ("secret-b", "")]),
        redis: None,
        host: None,
    }
}

/// The LISTEN sockets of `/proc/net/tcp` or `tcp6` on `port`, as their hex local addresses.
fn listeners(table: &str, port: u16) -> Vec<String> {
    let text = std::fs::read_to_string(table).unwrap_or_default();
    text.lines()
        .skip(1)
        .filter_map(|line| {
            let fields: Vec<&str> = line.split_whitespace().collect();
            let (address, hex_port) = fields.get(1)?.split_once(':')?;
            let listening = fields.get(3) == Some(&"0A");
            (listening && u16::from_str_radix(hex_port, 16).ok()? == port)
                .then(|| address.to_string())
        })
        .collect()
}

#[test]
fn server_with_the_default_host_listens_on_loopback_only() {
    let dir = ScratchDir::new("loopback");
    let server = HocuspocusServer::start(&options(&dir)).unwrap_or_else(|e| panic!("{e}"));
    let port = server.port();
    assert_eq!(server.host(), "127.0.0.1", "log:\n{}", server.log());
    assert_eq!(server.url("hall"), format!("ws://127.0.0.1:{port}/hall"));

    let v4 = listeners("/proc/net/tcp", port);
    let v6 = listeners("/proc/net/tcp6", port);
    // 127.0.0.1 in /proc/net/tcp's byte order.
    assert_eq!(v4, ["0100007F"], "IPv4 listeners on {port}: {v4:?}");
    assert!(
        !v4.iter().any(|a| a == "00000000"),
        "listening on 0.0.0.0:{port}"
    );
    assert!(v6.is_empty(), "IPv6 listeners on {port}: {v6:?}");

    // The SQLite file is made at start-up, and the log names the settings, never a token.
    assert!(dir.join("docs.sqlite").exists(), "no SQLite file");
    let log = server.log();
    assert!(!log.contains("secret-a"), "a token in the log:\n{log}");
}

/// A lib0 varUint.
fn var_uint(out: &mut Vec<u8>, mut n: usize) {
    while n > 0x7f {
        out.push((n & 0x7f) as u8 | 0x80);
        n >>= 7;
    }
    out.push(n as u8);
}

/// Opens a WebSocket to `port`, sends Hocuspocus's Auth/Token message for `doc` with `token`
/// and returns the Auth sub-type of the answer (2 authenticated, 1 permission denied).
fn authenticate(port: u16, doc: &str, token: &str) -> u8 {
    let mut socket = TcpStream::connect(("127.0.0.1", port)).expect("connect");
    socket
        .set_read_timeout(Some(Duration::from_secs(5)))
        .unwrap();
    write!(
        socket,
        "GET /{doc} HTTP/1.1\r\nHost: 127.0.0.1:{port}\r\nUpgrade: websocket\r\n\
         Connection: Upgrade\r\nSec-WebSocket-Key: dGhlIHNhbXBsZSBub25jZQ==\r\n\
         Sec-WebSocket-Version: 13\r\n\r\n"
    )
    .unwrap();
    let mut head = Vec::new();
    let mut byte = [0u8];
    while !head.ends_with(b"\r\n\r\n") {
        socket.read_exact(&mut byte).expect("handshake answer");
        head.push(byte[0]);
    }
    let head = String::from_utf8_lossy(&head);
    assert!(head.starts_with("HTTP/1.1 101"), "no upgrade: {head}");

    // varString(doc), Auth = 2, Token = 0, varString(token), in one masked binary frame.
    let mut message = Vec::new();
    var_uint(&mut message, doc.len());
    message.extend(doc.as_bytes());
    message.extend([2, 0]);
    var_uint(&mut message, token.len());
    message.extend(token.as_bytes());
    assert!(message.len() < 126);
    let mask = [0x12, 0x34, 0x56, 0x78];
    let mut frame = vec![0x82, 0x80 | message.len() as u8];
    frame.extend(mask);
    frame.extend(message.iter().enumerate().map(|(i, b)| b ^ mask[i % 4]));
    socket.write_all(&frame).unwrap();

    // Frames from the server are unmasked; look for the Auth answer.
    loop {
        let mut header = [0u8; 2];
        socket.read_exact(&mut header).expect("an answer");
        let len = match header[1] & 0x7f {
            126 => {
                let mut n = [0u8; 2];
                socket.read_exact(&mut n).unwrap();
                usize::from(u16::from_be_bytes(n))
            }
            127 => panic!("a huge frame"),
            n => usize::from(n),
        };
        let mut payload = vec![0; len];
        socket.read_exact(&mut payload).unwrap();
        let name_len = usize::from(payload.first().copied().unwrap_or(0));
        if header[0] & 0x0f == 2 && payload.get(name_len + 1) == Some(&2) {
            return payload[name_len + 2];
        }
    }
}

#[test]
fn unknown_token_is_refused_and_logged_without_the_token() {
    let dir = ScratchDir::new("tokens");
    let server = HocuspocusServer::start(&options(&dir)).unwrap_or_else(|e| panic!("{e}"));
    assert_eq!(
        authenticate(server.port(), "hall", "secret-a"),
        2,
        "{}",
        server.log()
    );
    assert_eq!(
        authenticate(server.port(), "hall", "secret-b"),
        2,
        "{}",
        server.log()
    );
    assert_eq!(
        authenticate(server.port(), "hall", "wrong-token"),
        1,
        "{}",
        server.log()
    );
    // The refusal reaches the log a moment after the answer.
    let deadline = Instant::now() + Duration::from_secs(5);
    while !server.log().contains("refused") && Instant::now() < deadline {
        std::thread::sleep(Duration::from_millis(20));
    }
    let log = server.log();
    assert!(log.contains("refused"), "no refusal logged:\n{log}");
    assert!(!log.contains("wrong-token"), "the token in the log:\n{log}");
    assert!(!log.contains("secret-"), "a token in the log:\n{log}");
}

#[test]
fn server_stops_on_sigterm_with_status_zero() {
    let dir = ScratchDir::new("sigterm");
    let mut server = HocuspocusServer::start(&options(&dir)).unwrap_or_else(|e| panic!("{e}"));
    let status = server.stop().expect("an exit status");
    assert!(status.success(), "{status}; log:\n{}", server.log());
}

#[test]
fn config_naming_a_missing_tokens_file_exits_2_naming_the_file() {
    let dir = ScratchDir::new("missing-tokens");
    let config = dir.join("config.json");
    std::fs::write(
        &config,
        r#"{ "port": 0, "sqlite": "docs.sqlite", "tokens": "no-such-tokens.txt" }"#,
    )
    .unwrap();
    let mut command = server_command().unwrap_or_else(|e| panic!("{e}"));
    command.arg("--config").arg(&config);
    let (status, stdout, stderr) =
        run_until_exit(command, Duration::from_secs(20)).unwrap_or_else(|e| panic!("{e}"));
    assert_eq!(
        status.code(),
        Some(2),
        "stdout:\n{stdout}\nstderr:\n{stderr}"
    );
    // Relative to the config file's folder, and named in the message.
    let missing = dir.join("no-such-tokens.txt");
    assert!(
        stderr.contains(&missing.display().to_string()),
        "the error does not name {}:\n{stderr}",
        missing.display()
    );
    assert!(!stdout.contains("listening"), "it listened:\n{stdout}");
}

#[test]
fn unreadable_config_exits_2_naming_the_file() {
    let dir = ScratchDir::new("missing-config");
    let config = dir.join("absent.json");
    let mut command = server_command().unwrap_or_else(|e| panic!("{e}"));
    command.arg("--config").arg(&config);
    let (status, _, stderr) =
        run_until_exit(command, Duration::from_secs(20)).unwrap_or_else(|e| panic!("{e}"));
    assert_eq!(status.code(), Some(2), "stderr:\n{stderr}");
    assert!(stderr.contains(&config.display().to_string()), "{stderr}");
}

#[test]
fn two_instances_with_one_redis_both_listen_and_connect_to_it() {
    let redis = RedisServer::start().unwrap_or_else(|e| panic!("{e}"));
    let dir = ScratchDir::new("redis");
    let opts = ServerOptions {
        redis: Some(redis.url()),
        ..options(&dir)
    };
    let first = HocuspocusServer::start(&opts).unwrap_or_else(|e| panic!("{e}"));
    let second = HocuspocusServer::start(&opts).unwrap_or_else(|e| panic!("{e}"));
    assert_ne!(first.port(), second.port());

    // Each instance opens two connections to Redis (publish and subscribe), so with ours
    // there are at least five clients.
    let deadline = Instant::now() + Duration::from_secs(10);
    let mut clients = 0;
    while Instant::now() < deadline {
        clients = redis
            .query(&["CLIENT", "LIST"])
            .map(|list| list.lines().count())
            .unwrap_or(0);
        if clients >= 5 {
            break;
        }
        std::thread::sleep(Duration::from_millis(50));
    }
    assert!(
        clients >= 5,
        "{clients} Redis clients; logs:\n{}\n{}",
        first.log(),
        second.log()
    );
    for server in [&first, &second] {
        let log = server.log();
        assert!(log.contains(&redis.url()), "{log}");
        assert!(!log.contains("redis error"), "{log}");
    }
}
