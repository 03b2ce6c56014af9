// The sources the bridge and the room server forward: the virtual sensor paced in real time, or a
// serial port reopened after it closes. Each emits protocol bytes as chunks and says when it ends.
import { spawn, type ChildProcess } from 'node:child_process';
import { existsSync, readFileSync } from 'node:fs';
import { dirname, join } from 'node:path';
import { fileURLToPath } from 'node:url';
import { FrameStream, loadCoreSync } from '../src/gyro/index.ts';

const here = dirname(fileURLToPath(import.meta.url));
export const SIM = join(here, '..', '..', 'firmware', 'build', 'pitatto-sim');
const CORE_WASM = join(here, '..', 'src', 'gyro', 'wasm', 'pitatto_core_bg.wasm');

/** How often the sim pacer releases due bytes, ms. */
const PACE_TICK_MS = 10;
/** Queue size at which the sim's pipe is paused, bytes. */
const PACE_HIGH_WATER = 1 << 16;
/** Seconds of simulation asked of pitatto-sim: endless, in practice (11.5 days). */
const SIM_SECONDS = 1e6;
/** After the serial port closes, try to reopen it this often, ms. */
const REOPEN_MS = 1000;

export const SIM_SCENARIOS = ['standstill', 'walk-normal', 'walk-twist', 'wave'];

/** A source's settings, as the bridge and the room take them from their command lines. */
export interface SourceOptions {
  serial: string | null;
  baud_bps: number;
  sim: boolean;
  scenario: string;
  seed: number;
}

/** A command-line mistake: the servers print it with their usage and exit 2. */
export class UsageError extends Error {}

/** What both servers take on their command lines: a source, and where to listen. */
export interface ServerOptions extends SourceOptions {
  port: number;
  host: string;
}

/**
 * Parses `argv` into `o`: the shared options (--serial --baud --sim --scenario --seed --port
 * --host) here, any other through `extra(name, value)`, which returns false for an option it does
 * not know (`value()` takes the option's argument). Checks the scenario; the caller checks the
 * combination of sources it allows.
 */
export function parseServerArgs<T extends ServerOptions>(argv: readonly string[], o: T, extra: (name: string, value: () => string) => boolean = () => false): T {
  let i = 0;
  const value = (): string => {
    const v = argv[i + 1];
    if (v === undefined || v.startsWith('--')) throw new UsageError(`${argv[i]} needs a value`);
    i++;
    return v;
  };
  const int = (name: string, min: number, max: number): number => {
    const v = value();
    const n = Number(v);
    if (!Number.isInteger(n) || n < min || n > max) throw new UsageError(`${name}: '${v}' is not an integer in ${min}..${max}`);
    return n;
  };
  for (; i < argv.length; i++) {
    const a = argv[i]!;
    switch (a) {
      case '--serial': o.serial = value(); break;
      case '--baud': o.baud_bps = int(a, 300, 4_000_000); break;
      case '--sim': o.sim = true; break;
      case '--scenario': o.scenario = value(); break;
      case '--seed': o.seed = int(a, 0, 2 ** 32 - 1); break;
      case '--port': o.port = int(a, 0, 65535); break;
      case '--host': o.host = value(); break;
      default: if (!extra(a, value)) throw new UsageError(`unknown option '${a}'`);
    }
  }
  if (!SIM_SCENARIOS.includes(o.scenario)) throw new UsageError(`--scenario: unknown '${o.scenario}'`);
  return o;
}

/**
 * A server's command line: its usage on --help (null: nothing to run), its options from `parse`,
 * or on a usage mistake the message and the usage on stderr with exit status 2 (null).
 */
export function serverArgs<T>(name: string, usage: string, argv: string[], parse: (argv: string[]) => T): T | null {
  if (argv.includes('--help') || argv.includes('-h')) {
    process.stdout.write(usage);
    return null;
  }
  try {
    return parse(argv);
  } catch (err) {
    if (!(err instanceof UsageError)) throw err;
    process.stderr.write(`${name}: ${err.message}\n\n${usage}`);
    process.exitCode = 2;
    return null;
  }
}

/** What a source tells its server. */
export interface SourceEvents {
  chunk(bytes: Uint8Array): void;
  /** The source is (again) producing bytes: a port opened. */
  opened?(): void;
  /** It stopped: the port closed (unplugged?) or pitatto-sim ended. */
  ended(detail: string): void;
  log(message: string): void;
}

/** A source that cannot start, with a message fit for the command line. */
export class SourceError extends Error {}

/**
 * Releases pitatto-sim's bytes at the pace of their sample timestamps: bytes up to and including
 * each delimiter are one segment; a segment that decodes to a sample waits for its device time.
 */
export class SimPacer {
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

export function startSim(o: SourceOptions, ev: SourceEvents): () => void {
  if (!existsSync(SIM)) throw new SourceError(`${SIM} is missing: build it with 'npm run sim -- --help' or 'make -C firmware sim'`);
  loadCoreSync(readFileSync(CORE_WASM));
  const child = spawn(SIM, ['--scenario', o.scenario, '--seed', String(o.seed), '--seconds', String(SIM_SECONDS)], { stdio: ['ignore', 'pipe', 'inherit'] });
  const pacer = new SimPacer(child, ev.chunk);
  let stopping = false;
  child.on('exit', (code, signal) => {
    ev.log(`pitatto-sim ended (${signal ?? `exit ${code}`})`);
    pacer.stop();
    if (!stopping) ev.ended('the virtual sensor stopped');
  });
  ev.log(`virtual sensor: pitatto-sim --scenario ${o.scenario} --seed ${o.seed}, paced in real time`);
  return () => {
    stopping = true;
    pacer.stop();
    child.kill();
  };
}

/** Opens the port, and reopens it every REOPEN_MS after it closes or fails to open; returns stop(). */
export async function startSerial(o: SourceOptions, ev: SourceEvents): Promise<() => void> {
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
        if (!warned) ev.log(`cannot open ${o.serial}: ${err.message}; retrying every ${REOPEN_MS / 1000} s`);
        warned = true;
        if (!stopped) retry = setTimeout(open, REOPEN_MS);
        return;
      }
      warned = false;
      port = p;
      ev.log(`serial: ${o.serial} at ${o.baud_bps} baud`);
      ev.opened?.();
      p.on('data', (data: Buffer) => ev.chunk(new Uint8Array(data.buffer, data.byteOffset, data.byteLength)));
      p.on('close', () => {
        port = null;
        ev.log(`serial: ${o.serial} closed`);
        ev.ended('the serial port closed (unplugged?)');
        if (!stopped) retry = setTimeout(open, REOPEN_MS);
      });
      p.on('error', (e) => ev.log(`serial: ${e.message}`));
    });
  };
  open();
  return () => {
    stopped = true;
    if (retry) clearTimeout(retry);
    (port as InstanceType<typeof SerialPort> | null)?.close();
  };
}

/** Starts the source `o` names. */
export async function startSource(o: SourceOptions, ev: SourceEvents): Promise<() => void> {
  return o.sim ? startSim(o, ev) : startSerial(o, ev);
}
