// WalkEdit's collaboration server: Hocuspocus 3.4.4 (Yjs over WebSocket), configured.
//
//   node server/server.mjs [--config F] [--host H] [--port P] [--sqlite F] [--tokens F]
//                          [--redis redis://HOST:PORT] [--debounce MS]
//
// Settings come from config.json beside this file (or --config F): host, port, sqlite,
// tokens, redis, debounce_ms, max_debounce_ms and max_message_bytes; a flag overrides its
// setting. Relative paths in the config file are relative to the config file's folder, those
// given as flags to the current directory. Documents persist in SQLite (write-ahead log),
// stored debounce_ms after a change, and an update is acknowledged (SyncStatus) only once it
// is stored; with `redis` set, several instances share their documents through Redis.
// Clients authenticate with a token from the tokens file (`TOKEN [USER]` a line, `#`
// comments; `"tokens": null` lets anyone in). Once listening it prints one line,
// `walkedit-server: listening on HOST:PORT`, to stdout; everything else goes to stderr.
// SIGTERM and SIGINT store every open document, then exit 0. Bad settings exit 2.

import { readFileSync } from "node:fs";
import { dirname, isAbsolute, resolve } from "node:path";
import { fileURLToPath } from "node:url";
import { parseArgs } from "node:util";
import { Server } from "@hocuspocus/server";
import { SQLite, upsertQuery } from "@hocuspocus/extension-sqlite";
import { Redis } from "@hocuspocus/extension-redis";

const log = (message) => console.error(`walkedit-server: ${message}`);
const fail = (message) => {
  log(message);
  process.exit(2);
};

// Settings: config file, then flags.
let flags;
try {
  flags = parseArgs({
    options: {
      config: { type: "string" },
      host: { type: "string" },
      port: { type: "string" },
      sqlite: { type: "string" },
      tokens: { type: "string" },
      redis: { type: "string" },
      debounce: { type: "string" },
    },
  }).values;
} catch (error) {
  fail(`${error.message}
usage: node server.mjs [--config F] [--host H] [--port P] [--sqlite F] [--tokens F] [--redis URL] [--debounce MS]`);
}
const configFile = resolve(flags.config ?? resolve(dirname(fileURLToPath(import.meta.url)), "config.json"));
const DEFAULTS = {
  host: "127.0.0.1",
  port: 1234,
  sqlite: "walkedit.sqlite",
  tokens: "tokens.txt",
  redis: null,
  debounce_ms: 0,
  max_debounce_ms: 10000,
  max_message_bytes: 32 * 1024 * 1024,
};
let config;
try {
  config = JSON.parse(readFileSync(configFile, "utf8"));
} catch (error) {
  fail(`cannot read config file ${configFile}: ${error.message}`);
}
if (config === null || typeof config !== "object" || Array.isArray(config)) {
  fail(`config file ${configFile}: expected a JSON object`);
}
for (const key of Object.keys(config)) {
  if (!(key in DEFAULTS)) {
    fail(`config file ${configFile}: unknown setting "${key}" (known: ${Object.keys(DEFAULTS).join(", ")})`);
  }
}
const fromConfig = (path) => (path === null ? null : resolve(dirname(configFile), path));
const settings = { ...DEFAULTS, ...config };
settings.sqlite = fromConfig(settings.sqlite);
settings.tokens = fromConfig(settings.tokens);
for (const key of ["host", "sqlite", "tokens", "redis"]) {
  if (flags[key] !== undefined) settings[key] = key === "sqlite" || key === "tokens" ? resolve(flags[key]) : flags[key];
}
if (flags.port !== undefined) settings.port = Number(flags.port);
if (flags.debounce !== undefined) settings.debounce_ms = Number(flags.debounce);
for (const key of ["port", "debounce_ms", "max_debounce_ms", "max_message_bytes"]) {
  const value = settings[key];
  if (!Number.isInteger(value) || value < 0 || (key === "port" && value > 65535)) {
    fail(`${key}: expected a whole number${key === "port" ? " from 0 to 65535" : " ≥ 0"}, got ${JSON.stringify(value)}`);
  }
}
if (typeof settings.host !== "string" || settings.host === "") fail(`host: expected an address`);
if (settings.sqlite === null || !isAbsolute(settings.sqlite)) fail(`sqlite: expected a file name`);

// Tokens: `TOKEN [USER]` a line; blank lines and `#` comments are ignored.
const tokens = new Map();
if (settings.tokens === null) {
  log("no tokens file configured: anyone who can reach the server may join");
} else {
  let text;
  try {
    text = readFileSync(settings.tokens, "utf8");
  } catch (error) {
    fail(`cannot read tokens file ${settings.tokens}: ${error.message} (write one \`TOKEN [USER]\` a line, or pass --tokens FILE)`);
  }
  for (const line of text.split("\n")) {
    const [token, user] = line.replace(/#.*/, "").trim().split(/\s+/);
    if (token) tokens.set(token, user ?? null);
  }
  if (tokens.size === 0) log(`tokens file ${settings.tokens} has no tokens: every client will be refused`);
}

// Redis, for several instances: redis://HOST:PORT.
let redis = null;
if (settings.redis !== null) {
  let url;
  try {
    url = new URL(settings.redis);
    if (url.protocol !== "redis:" || !url.hostname) throw new Error("not redis://HOST:PORT");
  } catch (error) {
    fail(`redis: expected redis://HOST:PORT, got ${JSON.stringify(settings.redis)} (${error.message})`);
  }
  redis = new Redis({
    host: url.hostname.replace(/^\[(.*)\]$/, "$1"),
    port: url.port ? Number(url.port) : 6379,
    options: {
      username: url.username ? decodeURIComponent(url.username) : undefined,
      password: url.password ? decodeURIComponent(url.password) : undefined,
    },
  });
  redis.pub.on("error", (error) => log(`redis error (${settings.redis}): ${error.message}`));
  redis.sub.on("error", () => {});
}

const database = {};
database.ready = new Promise((opened, failed) => Object.assign(database, { opened, failed }));

// The SQLite extension's own `store` does not wait for the write; this one does, so that a
// store awaited at shutdown is on disk before the process exits.
const sqlite = new SQLite({
  database: settings.sqlite,
  store: ({ documentName, state }) =>
    new Promise((done, failed) =>
      sqlite.db.run(upsertQuery, { $name: documentName, $data: state }, (error) => (error ? failed(error) : done())),
    ),
});

// A frame is varString(document name), varUint(type), payload; SyncStatus is type 8.
const encodeVarString = (text) => {
  const bytes = Buffer.from(text, "utf8");
  const length = [];
  for (let n = bytes.length; ; n >>>= 7) {
    length.push(n > 0x7f ? (n & 0x7f) | 0x80 : n);
    if (n <= 0x7f) break;
  }
  return Buffer.concat([Buffer.from(length), bytes]);
};
const isSyncStatus = (message, prefix) =>
  message instanceof Uint8Array &&
  message.length > prefix.length &&
  message[prefix.length] === 8 &&
  Buffer.from(message.buffer, message.byteOffset, prefix.length).equals(prefix);

const peer = (request) => `${request?.socket?.remoteAddress ?? "?"}:${request?.socket?.remotePort ?? "?"}`;
const server = new Server(
  {
    name: "walkedit-server",
    quiet: true,
    stopOnSignals: false,
    address: settings.host,
    port: settings.port,
    debounce: settings.debounce_ms,
    maxDebounce: settings.max_debounce_ms,
    extensions: [
      ...(redis ? [redis] : []),
      sqlite,
      {
        // After the SQLite extension has opened its file: wait until it is open, then switch
        // to write-ahead logging, where a commit is a write() without fsync, in the file (the
        // OS's cache) a fraction of a millisecond after the update arrives.
        async onConfigure() {
          const db = sqlite.db;
          try {
            await new Promise((done, failed) => {
              db.on("error", (error) => (db.open ? log(`sqlite ${settings.sqlite}: ${error.message}`) : failed(error)));
              if (db.open) done();
              else db.once("open", done);
            });
            await new Promise((done, failed) =>
              db.exec("PRAGMA journal_mode = WAL; PRAGMA synchronous = NORMAL", (error) => (error ? failed(error) : done())),
            );
            database.opened();
          } catch (error) {
            database.failed(error);
          }
        },
      },
    ],
    async onAuthenticate({ token, documentName, request, socketId }) {
      if (settings.tokens === null) return { user: null };
      if (typeof token === "string" && tokens.has(token)) return { user: tokens.get(token) };
      log(`refused ${peer(request)} (socket ${socketId}) for "${documentName}": unknown token`);
      throw new Error("unknown token");
    },
    async onConnect({ documentName, request, socketId }) {
      log(`open ${peer(request)} (socket ${socketId}) "${documentName}"`);
    },
    // Hocuspocus acknowledges an update (SyncStatus) as soon as it is applied, before the
    // store it triggers has run. Hold each acknowledgement back until the document has no
    // store pending or running, so that an acknowledged update is on disk and survives a
    // kill -9. (Relies on Hocuspocus 3.4.4's Connection.send and debouncer.)
    async connected({ connection, documentName, instance }) {
      const send = connection.send.bind(connection);
      const storeId = `onStoreDocument-${documentName}`;
      const prefix = encodeVarString(documentName);
      let acks = Promise.resolve();
      connection.send = (message) => {
        if (!isSyncStatus(message, prefix)) return send(message);
        acks = acks.then(async () => {
          // While a store waits out its debounce, check every few milliseconds; while one
          // runs (a millisecond or so), at each turn of the event loop.
          for (;;) {
            if (instance.debouncer.isDebounced(storeId)) await new Promise((next) => setTimeout(next, 5));
            else if (instance.debouncer.isCurrentlyExecuting(storeId)) await new Promise(setImmediate);
            else break;
          }
          send(message);
        });
      };
    },
    async onDisconnect({ documentName, socketId, context, clientsCount }) {
      const user = context?.user ? ` user ${context.user}` : "";
      log(`close socket ${socketId}${user} "${documentName}" (${clientsCount} left)`);
    },
  },
  // The largest WebSocket message accepted; a larger one closes the connection (1009).
  { maxPayload: settings.max_message_bytes },
);
server.webSocketServer.on("error", (error) => log(`websocket server: ${error.message}`));

try {
  await database.ready;
} catch (error) {
  fail(`cannot open SQLite file ${settings.sqlite}: ${error.message}`);
}

// Hocuspocus 3.4.4's own listen() passes `address`, which node ignores, and so binds every
// interface: listen on the configured host here instead.
server.httpServer.on("error", (error) => {
  log(`cannot listen on ${settings.host}:${settings.port}: ${error.message}`);
  process.exit(1);
});
server.httpServer.listen({ host: settings.host, port: settings.port }, () => {
  const { address, port } = server.httpServer.address();
  log(
    `sqlite ${settings.sqlite}, ${settings.tokens ? `tokens ${settings.tokens}` : "no tokens"}, ` +
      `redis ${settings.redis ?? "none"}, debounce ${settings.debounce_ms} ms`,
  );
  console.log(`walkedit-server: listening on ${address.includes(":") ? `[${address}]` : address}:${port}`);
});

let stopping = false;
const stop = async (signal) => {
  if (stopping) return;
  stopping = true;
  log(`${signal}: storing open documents`);
  setTimeout(() => {
    log("documents not stored within 10 s; exiting");
    process.exit(1);
  }, 10000).unref();
  try {
    await server.destroy();
    await new Promise((done) => sqlite.db.close(done));
  } catch (error) {
    log(`shutting down: ${error.message}`);
    process.exit(1);
  }
  process.exit(0);
};
process.on("SIGTERM", () => stop("SIGTERM"));
process.on("SIGINT", () => stop("SIGINT"));
