// The bridge: forwards a serial port, or the virtual sensor paced in real time, to every page
// connected to ws://HOST:PORT (the page's "Bridge" source, WebSocketLink). For browsers without
// Web Serial (Safari, Firefox, iPad) on the same machine or, with --host, the same network.
//
//   npm run bridge -- --serial /dev/ttyUSB0 [--baud 115200]
//   npm run bridge -- --sim [--scenario walk-twist] [--seed 1]
//   options: --port 8765, --host 127.0.0.1 (0.0.0.0 to let other devices in)
//
// Bytes are forwarded as they come, one binary message per chunk; nothing is decoded except, for
// --sim, to pace pitatto-sim's output by its sample timestamps (it writes as fast as it can).
import { spawn, type ChildProcess } from 'node:child_process';
import { existsSync, readFileSync } from 'node:fs';
import { dirname, join } from 'node:path';
import { fileURLToPath } from 'node:url';
import { WebSocketServer, type WebSocket } from 'ws';
import { FrameStream, loadCoreSync } from '../src/gyro/index.ts';

const here = dirname(fileURLToPath(import.meta.url));
const SIM = join(here, '..', '..', 'firmware', 'build', 'pitatto-sim');
const CORE_WASM = join(here, '..', 'src', 'gyro', 'wasm', 'pitatto_core_bg.wasm');

/** A page that lags this far behind (bytes queued in its socket) is dropped rather than buffered forever. */
const MAX_BUFFERED_BYTES = 1 << 20;
/** How often the sim pacer releases due bytes, ms. */
const PACE_TICK_MS = 10;
/** Queue size at which the sim's pipe is paused, bytes. */
const PACE_HIGH_WATER = 1 << 16;
/** Seconds of simulation asked of pitatto-sim: endless, in practice (11.5 days). */
const SIM_SECONDS = 1e6;
/** After the serial port closes, try to reopen it this often, ms. */
const REOPEN_MS = 1000;

const USAGE = `usage: npm run bridge -- (--serial PATH [--baud N] | --sim [--scenario NAME] [--seed S]) [--port N] [--host H]

Forwards a serial port, or the virtual sensor in real time, to ws://HOST:PORT (default ws://127.0.0.1:8765).
Open the page, choose Source: Bridge and Connect.
  --serial PATH   the sensor's port, e.g. /dev/ttyUSB0, /dev/tty.usbserial-1410 or COM3
  --baud N        its line speed (default 115200)
  --sim           firmware/build/pitatto-sim instead of a port, paced by its timestamps
  --scenario S    for --sim: standstill | walk-normal | walk-twist (default walk-twist)
  --seed S        for --sim (default 1)
  --port N        WebSocket port (default 8765)
  --host H        address to listen on (default 127.0.0.1: this machine only)
`;

export interface BridgeOptions {
  serial: string | null;
  baud_bps: number;
  sim: boolean;
  scenario: string;
  seed: number;
  port: number;
  host: string;
}

class UsageError extends Error {}

export function parseArgs(argv: string[]): BridgeOptions {
  const o: BridgeOptions = { serial: null, baud_bps: 115200, sim: false, scenario: 'walk-twist', seed: 1, port: 8765, host: '127.0.0.1' };
  const value = (i: number, name: string): string => {
    const v = argv[i + 1];
    if (v === undefined || v.startsWith('--')) throw new UsageError(`${name} needs a value`);
    return v;
  };
  const int = (v: string, name: string, min: number, max: number): number => {
    const n = Number(v);
    if (!Number.isInteger(n) || n < min || n > max) throw new UsageError(`${name}: '${v}' is not an integer in ${min}..${max}`);
    return n;
  };
  for (let i = 0; i < argv.length; i++) {
    const a = argv[i];
    switch (a) {
      case '--serial': o.serial = value(i++, a); break;
      case '--baud': o.baud_bps = int(value(i++, a), a, 300, 4_000_000); break;
      case '--sim': o.sim = true; break;
      case '--scenario': o.scenario = value(i++, a); break;
      case '--seed': o.seed = int(value(i++, a), a, 0, 2 ** 32 - 1); break;
      case '--port': o.port = int(value(i++, a), a, 0, 65535); break;
      case '--host': o.host = value(i++, a); break;
      default: throw new UsageError(`unknown option '${a}'`);
    }
  }
  if ((o.serial === null) === !o.sim) throw new UsageError('give exactly one of --serial PATH or --sim');
  if (!['standstill', 'walk-normal', 'walk-twist'].includes(o.scenario)) throw new UsageError(`--scenario: unknown '${o.scenario}'`);
  return o;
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

/**
 * Releases pitatto-sim's bytes at the pace of their sample timestamps: bytes up to and including
 * each delimiter are one segment; a segment that decodes to a sample waits for its device time.
 */
class SimPacer {
  private readonly stream = new FrameStream();
  private readonly queue: Uint8Array[] = [];
  private queued = 0;
  private partial: Uint8Array[] = [];
  private start_ms = Number.NaN;
  private t0_s = Number.NaN;
  private timer: NodeJS.Timeout;
  private segmentTime_s = Number.NaN;

  constructor(
    private readonly child: ChildProcess,
    private readonly emit: (chunk: Uint8Array) => void,
  ) {
    child.stdout!.on('data', (data: Buffer) => this.take(new Uint8Array(data.buffer, data.byteOffset, data.byteLength)));
    this.timer = setInterval(() => this.release(), PACE_TICK_MS);
  }

  stop(): void {
    clearInterval(this.timer);
    this.stream.dispose();
  }

  private take(bytes: Uint8Array): void {
    let start = 0;
    for (let i = 0; i < bytes.length; i++) {
      if (bytes[i] !== 0) continue;
      this.partial.push(bytes.subarray(start, i + 1));
      const n = this.partial.reduce((k, p) => k + p.length, 0);
      const seg = new Uint8Array(n);
      let at = 0;
      for (const p of this.partial) {
        seg.set(p, at);
        at += p.length;
      }
      this.partial = [];
      this.queue.push(seg);
      this.queued += seg.length;
      start = i + 1;
    }
    if (start < bytes.length) this.partial.push(bytes.slice(start));
    if (this.queued > PACE_HIGH_WATER) this.child.stdout!.pause();
  }

  /** Sends every queued segment that is due, in one chunk. */
  private release(): void {
    const now_ms = performance.now();
    const due: Uint8Array[] = [];
    while (this.queue.length > 0) {
      const seg = this.queue[0];
      this.segmentTime_s = Number.NaN;
      // a fresh decode of the segment alone tells whether it is a sample, and its time
      this.stream.push(seg, (f) => {
        if (f.type === 'sample' || f.type === 'compact') this.segmentTime_s = f.t;
      });
      const t = this.segmentTime_s;
      if (Number.isFinite(t)) {
        if (Number.isNaN(this.start_ms)) {
          this.start_ms = now_ms;
          this.t0_s = t;
        }
        if ((t - this.t0_s) * 1000 > now_ms - this.start_ms) {
          // not yet: decode it again next tick (the decoder's sequence check sees a repeat, harmless here)
          this.stream.reset();
          break;
        }
      }
      due.push(seg);
      this.queue.shift();
      this.queued -= seg.length;
    }
    if (this.queued < PACE_HIGH_WATER / 2) this.child.stdout!.resume();
    if (due.length === 0) return;
    const out = new Uint8Array(due.reduce((n, s) => n + s.length, 0));
    let at = 0;
    for (const s of due) {
      out.set(s, at);
      at += s.length;
    }
    this.emit(out);
  }
}

function startSim(o: BridgeOptions, emit: (chunk: Uint8Array) => void): () => void {
  if (!existsSync(SIM)) throw new UsageError(`${SIM} is missing: build it with 'npm run sim -- --help' or 'make -C firmware sim'`);
  loadCoreSync(readFileSync(CORE_WASM));
  const child = spawn(SIM, ['--scenario', o.scenario, '--seed', String(o.seed), '--seconds', String(SIM_SECONDS)], { stdio: ['ignore', 'pipe', 'inherit'] });
  const pacer = new SimPacer(child, emit);
  child.on('exit', (code, signal) => {
    log(`pitatto-sim ended (${signal ?? `exit ${code}`})`);
    pacer.stop();
  });
  log(`virtual sensor: pitatto-sim --scenario ${o.scenario} --seed ${o.seed}, paced in real time`);
  return () => {
    pacer.stop();
    child.kill();
  };
}

async function startSerial(o: BridgeOptions, server: WebSocketServer, emit: (chunk: Uint8Array) => void): Promise<() => void> {
  const { SerialPort } = await import('serialport');
  let port: InstanceType<typeof SerialPort> | null = null;
  let stopped = false;
  let retry: NodeJS.Timeout | null = null;
  let warned = false;
  const open = (): void => {
    retry = null;
    const p = new SerialPort({ path: o.serial!, baudRate: o.baud_bps, autoOpen: false });
    p.open((err) => {
      if (err) {
        if (!warned) log(`cannot open ${o.serial}: ${err.message}; retrying every ${REOPEN_MS / 1000} s`);
        warned = true;
        if (!stopped) retry = setTimeout(open, REOPEN_MS);
        return;
      }
      warned = false;
      port = p;
      log(`serial: ${o.serial} at ${o.baud_bps} baud`);
      p.on('data', (data: Buffer) => emit(new Uint8Array(data.buffer, data.byteOffset, data.byteLength)));
      p.on('close', () => {
        port = null;
        log(`serial: ${o.serial} closed`);
        // the pages see the link end (their banner offers Reconnect); reopen when it comes back
        for (const c of server.clients) c.close(1011, 'the serial port closed (unplugged?)');
        if (!stopped) retry = setTimeout(open, REOPEN_MS);
      });
      p.on('error', (e) => log(`serial: ${e.message}`));
    });
  };
  open();
  server.on('connection', (socket) => {
    if (!port) socket.close(1013, `the serial port ${o.serial} is not open`);
  });
  return () => {
    stopped = true;
    if (retry) clearTimeout(retry);
    (port as InstanceType<typeof SerialPort> | null)?.close();
  };
}

export async function main(argv: string[]): Promise<void> {
  let o: BridgeOptions;
  try {
    if (argv.includes('--help') || argv.includes('-h')) {
      process.stdout.write(USAGE);
      return;
    }
    o = parseArgs(argv);
  } catch (err) {
    if (!(err instanceof UsageError)) throw err;
    process.stderr.write(`bridge: ${err.message}\n\n${USAGE}`);
    process.exitCode = 2;
    return;
  }
  const server = new WebSocketServer({ port: o.port, host: o.host });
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
  server.on('connection', (socket: WebSocket, req) => {
    log(`page connected from ${req.socket.remoteAddress} (${server.clients.size} open)`);
    socket.on('close', () => log(`page left (${server.clients.size} open)`));
  });
  const emit = (chunk: Uint8Array): void => broadcast(server, chunk);
  let stop: () => void;
  try {
    stop = o.sim ? startSim(o, emit) : await startSerial(o, server, emit);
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
