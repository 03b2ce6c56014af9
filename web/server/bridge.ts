// The bridge: forwards a serial port, or the virtual sensor paced in real time, to every page
// connected to ws://HOST:PORT (the page's "Bridge" source, WebSocketLink). For browsers without
// Web Serial (Safari, Firefox, iPad) on the same machine or, with --host, the same network.
//
//   npm run bridge -- --serial /dev/ttyUSB0 [--baud 115200]
//   npm run bridge -- --sim [--scenario walk-twist] [--seed 1]
//   options: --port 8765, --host 127.0.0.1 (0.0.0.0 to let other devices in), --allow-origin O
//
// Bytes are forwarded as they come, one binary message per chunk; nothing is decoded except, for
// --sim, to pace pitatto-sim's output by its sample timestamps (it writes as fast as it can).
// Any web page in the same browser can try ws://127.0.0.1:8765, so only pages from localhost (and
// --allow-origin) get the sensor; pages send nothing that matters (1 KB at most), and few connect.
import type { IncomingMessage } from 'node:http';
import { fileURLToPath } from 'node:url';
import { WebSocketServer, type WebSocket } from 'ws';
import { parseServerArgs, serverArgs, startSource, UsageError, type ServerOptions } from './source.ts';

/** A page that lags this far behind (bytes queued in its socket) is dropped rather than buffered forever. */
const MAX_BUFFERED_BYTES = 1 << 20;
/** Largest message a page may send, bytes (pages send nothing the bridge uses). */
export const BRIDGE_MAX_PAYLOAD = 1024;
/** Pages connected at once. */
export const BRIDGE_MAX_CONNECTIONS = 8;

const USAGE = `usage: npm run bridge -- (--serial PATH [--baud N] | --sim [--scenario NAME] [--seed S]) [--port N] [--host H] [--allow-origin O]

Forwards a serial port, or the virtual sensor in real time, to ws://HOST:PORT (default ws://127.0.0.1:8765).
Open the page, choose Source: Bridge and Connect.
  --serial PATH   the sensor's port, e.g. /dev/ttyUSB0, /dev/tty.usbserial-1410 or COM3
  --baud N        its line speed (default 115200)
  --sim           firmware/build/pitatto-sim instead of a port, paced by its timestamps
  --scenario S    for --sim: standstill | walk-normal | walk-twist | wave (default walk-twist)
  --seed S        for --sim (default 1)
  --port N        WebSocket port (default 8765)
  --host H        address to listen on (default 127.0.0.1: this machine only)
  --allow-origin O  a page origin besides localhost's that may connect (repeatable), e.g. http://192.168.1.5:5173
`;

export interface BridgeOptions extends ServerOptions {
  allowOrigins: string[];
}

export function parseArgs(argv: string[]): BridgeOptions {
  const o: BridgeOptions = { serial: null, baud_bps: 115200, sim: false, scenario: 'walk-twist', seed: 1, port: 8765, host: '127.0.0.1', allowOrigins: [] };
  parseServerArgs(argv, o, (a, value) => {
    if (a !== '--allow-origin') return false;
    const v = value();
    if (!/^https?:\/\/[^/\s]+$/.test(v)) throw new UsageError(`--allow-origin: '${v}' is not an origin like http://host:port`);
    o.allowOrigins.push(v);
    return true;
  });
  if ((o.serial === null) === !o.sim) throw new UsageError('give exactly one of --serial PATH or --sim');
  return o;
}

/** Page origins on this machine: http(s)://localhost, 127.0.0.1 or [::1], on any port. */
const LOCAL_ORIGIN = /^https?:\/\/(localhost|127\.0\.0\.1|\[::1\])(:\d{1,5})?$/;

/**
 * Whether a connection may have the sensor: a page from this machine or from an allowed origin.
 * A client without an Origin is not a web page (browsers always send one) and may.
 */
export function bridgeOriginAllowed(origin: string | undefined, allowed: readonly string[]): boolean {
  if (origin === undefined) return true;
  return LOCAL_ORIGIN.test(origin) || allowed.includes(origin);
}

function log(message: string): void {
  process.stderr.write(`[bridge] ${message}\n`);
}

/** Sends a chunk to every open page; drops pages that cannot keep up. */
function broadcast(server: WebSocketServer, chunk: Uint8Array): void {
  for (const client of server.clients) {
    if (client.readyState !== 1) continue;
    if (client.bufferedAmount > MAX_BUFFERED_BYTES) {
      log('a page fell too far behind; closing it');
      client.close(1008, 'too far behind');
      continue;
    }
    client.send(chunk, { binary: true });
  }
}

export async function main(argv: string[]): Promise<void> {
  const o = serverArgs('bridge', USAGE, argv, parseArgs);
  if (o === null) return;
  const server = new WebSocketServer({
    port: o.port, host: o.host, maxPayload: BRIDGE_MAX_PAYLOAD, perMessageDeflate: false,
    verifyClient: ({ origin, req }, done) => {
      const from = req.socket.remoteAddress;
      if (!bridgeOriginAllowed(req.headers.origin === undefined ? undefined : origin, o.allowOrigins)) {
        log(`refused a page from origin ${origin} (${from}): only localhost pages, or --allow-origin`);
        return done(false, 403, 'Forbidden');
      }
      if (server.clients.size >= BRIDGE_MAX_CONNECTIONS) {
        log(`refused a connection from ${from}: ${BRIDGE_MAX_CONNECTIONS} pages are connected already`);
        return done(false, 503, 'Service Unavailable');
      }
      done(true);
    },
  });
  await new Promise<void>((resolve, reject) => {
    server.on('listening', resolve);
    server.on('error', reject);
  }).catch((err: Error) => {
    process.stderr.write(`bridge: cannot listen on ${o.host}:${o.port}: ${err.message}\n`);
    process.exit(1);
  });
  const addr = server.address();
  const port = typeof addr === 'object' && addr ? addr.port : o.port;
  // the first line on stdout is the address, for scripts and tests
  process.stdout.write(`ws://${o.host}:${port}\n`);
  server.on('connection', (socket: WebSocket, req: IncomingMessage) => {
    log(`page connected from ${req.socket.remoteAddress} (${server.clients.size} open)`);
    socket.on('error', () => undefined); // a close follows (e.g. 1009: a message over BRIDGE_MAX_PAYLOAD)
    socket.on('close', () => log(`page left (${server.clients.size} open)`));
  });
  let sourceOpen = o.sim;
  server.on('connection', (socket) => {
    if (!sourceOpen) socket.close(1013, `the serial port ${o.serial} is not open`);
  });
  let stop: () => void;
  try {
    stop = await startSource(o, {
      chunk: (bytes) => broadcast(server, bytes),
      opened: () => (sourceOpen = true),
      ended: (detail) => {
        sourceOpen = false;
        // the pages see the link end (their banner offers Reconnect); a serial port is reopened when it comes back
        for (const c of server.clients) c.close(1011, detail);
      },
      log,
    });
  } catch (err) {
    process.stderr.write(`bridge: ${(err as Error).message}\n`);
    server.close();
    process.exitCode = 2;
    return;
  }
  const quit = (): void => {
    log('stopping');
    stop();
    for (const c of server.clients) c.close(1001, 'the bridge stopped');
    server.close(() => process.exit(0));
    setTimeout(() => process.exit(0), 500).unref();
  };
  process.on('SIGINT', quit);
  process.on('SIGTERM', quit);
}

if (process.argv[1] && fileURLToPath(import.meta.url) === process.argv[1]) void main(process.argv.slice(2));
