// `npm run room`: the classroom room server. It serves the page to every phone on the LAN and
// relays one sensor's stream to all of them, each watching from its own viewpoint.
//
//   npm run room -- --sim                       the virtual sensor, in a room of its own
//   npm run room -- --serial /dev/ttyUSB0       a sensor on this machine's serial port
//   npm run room                                the teacher's page publishes (Classroom panel)
//
// stdout: first line the page's address; with a source, then `room CODE` and the teacher's link.
import { existsSync } from 'node:fs';
import { networkInterfaces, tmpdir } from 'node:os';
import { dirname, join, resolve } from 'node:path';
import { createInterface } from 'node:readline';
import { fileURLToPath } from 'node:url';
import { SIM_SCENARIOS, parseServerArgs, serverArgs, startSource, UsageError, type ServerOptions } from '../source.ts';
import { RoomRegistry } from './Rooms.ts';
import { RoomServer } from './RoomServer.ts';

const here = dirname(fileURLToPath(import.meta.url));
const DEFAULT_DIST = join(here, '..', '..', 'dist');

const USAGE = `usage: npm run room -- [--serial PATH [--baud N] | --sim [--scenario S] [--seed N]] [--port 8080] [--host 0.0.0.0]

The classroom room server: serves the page on http://HOST:PORT/ and relays one sensor to every
viewer who opens the room's link (scan the QR code on the teacher's page, or type its code).
  (no source)     the teacher's page publishes: open the page from this server, Classroom, Start room
  --serial PATH   a sensor on this machine's serial port (reopened when it comes back)
  --baud N        its line speed (default 115200)
  --sim           the virtual sensor (firmware/build/pitatto-sim) in real time
  --scenario S    for --sim: ${SIM_SCENARIOS.join(' | ')} (default walk-twist)
  --seed N        for --sim (default 1)
  --port N        HTTP and WebSocket port (default 8080; 0 picks a free one)
  --host H        address to listen on (default 0.0.0.0: the whole LAN; 127.0.0.1: this machine only)
  --dist DIR      the page to serve (default web/dist: npm run build)
  --state FILE    where rooms' codes and tokens are kept across restarts (default: the temp
                  folder, per port; 'none' keeps nothing)
  --allow-origin O  another origin whose pages may use the rooms (repeatable), e.g. http://localhost:5173
  --stats         answer 'stats' lines on stdin with a JSON line of CPU time and memory (the bench)
`;

export interface RoomOptions extends ServerOptions {
  dist: string;
  state: string | null | undefined;
  allowOrigins: string[];
  stats: boolean;
}

export function parseArgs(argv: string[]): RoomOptions {
  const o: RoomOptions = {
    serial: null, baud_bps: 115200, sim: false, scenario: 'walk-twist', seed: 1, port: 8080, host: '0.0.0.0',
    dist: DEFAULT_DIST, state: undefined, allowOrigins: [], stats: false,
  };
  parseServerArgs(argv, o, (a, value) => {
    switch (a) {
      case '--dist': o.dist = resolve(value()); return true;
      case '--state': { const v = value(); o.state = v === 'none' ? null : resolve(v); return true; }
      case '--allow-origin': {
        const v = value();
        if (!/^https?:\/\/[^/\s]+$/.test(v)) throw new UsageError(`--allow-origin: '${v}' is not an origin like http://host:port`);
        o.allowOrigins.push(v);
        return true;
      }
      case '--stats': o.stats = true; return true;
      default: return false;
    }
  });
  if (o.serial !== null && o.sim) throw new UsageError('give at most one of --serial PATH or --sim');
  if (!existsSync(join(o.dist, 'index.html'))) throw new UsageError(`${o.dist} has no index.html: build the page first (npm run build)`);
  return o;
}

function log(message: string): void {
  process.stderr.write(`[room] ${message}\n`);
}

/** This machine's LAN addresses (IPv4, not loopback), for the links viewers open. */
function lanAddresses(): string[] {
  const out: string[] = [];
  for (const list of Object.values(networkInterfaces())) {
    for (const a of list ?? []) if (a.family === 'IPv4' && !a.internal) out.push(a.address);
  }
  return out;
}

export async function main(argv: string[]): Promise<void> {
  const o = serverArgs('room', USAGE, argv, parseArgs);
  if (o === null) return;
  const statePath = o.state === undefined ? (o.port === 0 ? null : join(tmpdir(), `pitatto-room-${o.port}.json`)) : o.state;
  const registry = new RoomRegistry(statePath, log);
  let port = o.port;
  const viewerUrls = (): string[] => {
    const hosts = o.host === '0.0.0.0' || o.host === '::' ? lanAddresses() : [o.host];
    return hosts.map((h) => `http://${h.includes(':') ? `[${h}]` : h}:${port}/`);
  };
  const server = new RoomServer({ dist: o.dist, registry, allowOrigins: o.allowOrigins, viewerUrls, log });
  await new Promise<void>((resolve, reject) => {
    server.http.once('listening', resolve);
    server.http.once('error', reject);
    server.http.listen(o.port, o.host);
  }).catch((err: Error) => {
    process.stderr.write(`room: cannot listen on ${o.host}:${o.port}: ${err.message}\n`);
    process.exit(1);
  });
  const addr = server.http.address();
  port = typeof addr === 'object' && addr ? addr.port : o.port;
  const local = `http://${o.host === '0.0.0.0' || o.host === '::' ? '127.0.0.1' : o.host}:${port}/`;
  // the first line on stdout is the page's address, for scripts and tests
  process.stdout.write(`${local}\n`);
  log(`serving ${o.dist} on ${local}${statePath ? `; rooms kept in ${statePath}` : ''}`);
  for (const u of viewerUrls()) log(`viewers on the LAN open ${u}`);

  let stop = (): void => undefined;
  if (o.sim || o.serial) {
    const room = registry.serverRoom();
    if (!room) throw new Error('no room for the source');
    process.stdout.write(`room ${room.code}\nteacher ${local}#teach=${room.code}.${room.token}\n`);
    log(`room ${room.code}: viewers open ${viewerUrls()[0] ?? local}#room=${room.code}`);
    try {
      stop = await startSource(o, {
        chunk: (bytes) => room.publish(bytes),
        ended: () => room.setSensor(false),
        log,
      });
    } catch (err) {
      process.stderr.write(`room: ${(err as Error).message}\n`);
      await server.close();
      process.exitCode = 2;
      return;
    }
  }
  if (o.stats) {
    createInterface({ input: process.stdin }).on('line', (line) => {
      if (line.trim() !== 'stats') return;
      const cpu = process.cpuUsage();
      const rooms = [...registry.all()];
      process.stdout.write(`${JSON.stringify({
        cpu_us: cpu.user + cpu.system, rss_bytes: process.memoryUsage().rss, connections: server.connections,
        dropped: rooms.reduce((n, r) => n + r.droppedTotal, 0), terminated: server.terminated,
        relay: rooms.map((r) => r.relayQuantiles()).sort((a, b) => b.n - a.n)[0] ?? null,
      })}\n`);
    });
  }
  const quit = (): void => {
    log('stopping');
    stop();
    void server.close().then(() => process.exit(0));
    setTimeout(() => process.exit(0), 500).unref();
  };
  process.on('SIGINT', quit);
  process.on('SIGTERM', quit);
}

if (process.argv[1] && fileURLToPath(import.meta.url) === process.argv[1]) void main(process.argv.slice(2));
