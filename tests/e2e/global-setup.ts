// Playwright global setup: records the virtual sensor (firmware/build/pitatto-sim), derives the
// damaged recordings from it, and asks the CLI (`pitatto decode`) what each one holds, so the
// specs compare the page against an independent decode of the very same bytes.
import { spawnSync } from 'node:child_process';
import { existsSync, mkdirSync, writeFileSync } from 'node:fs';
import { join } from 'node:path';
import { concat } from '../../web/src/gyro/test/helpers.ts';
import {
  DATA_DIR,
  REPO_ROOT,
  SHOTS_DIR,
  expectedPath,
  recordingPath,
  walkSamplesPath,
  type CliTotals,
  type Expected,
  type RecordingName,
} from './recordings.ts';

const SIM = join(REPO_ROOT, 'firmware', 'build', 'pitatto-sim');
const WEB = join(REPO_ROOT, 'web');
const SCENARIO = 'walk-twist';
const SECONDS = 10;

function run(cmd: string, args: string[], cwd: string, what: string): { stdout: Buffer; stderr: string } {
  const r = spawnSync(cmd, args, { cwd, maxBuffer: 256 * 1024 * 1024 });
  if (r.error || r.status !== 0) {
    const why = r.error ? r.error.message : `exit ${r.status}: ${r.stderr?.toString().trim().slice(-2000)}`;
    throw new Error(`[e2e setup] ${what} failed (${cmd} ${args.join(' ')}): ${why}`);
  }
  return { stdout: r.stdout, stderr: r.stderr.toString() };
}

/** The protocol bytes split after each 0x00 delimiter: [leading bytes…, frame+00, frame+00, …]. */
function segments(bytes: Uint8Array): Uint8Array[] {
  const out: Uint8Array[] = [];
  let start = 0;
  for (let i = 0; i < bytes.length; i++) {
    if (bytes[i] === 0) {
      out.push(bytes.subarray(start, i + 1));
      start = i + 1;
    }
  }
  if (start < bytes.length) out.push(bytes.subarray(start));
  return out;
}

/** Deterministic noise (xorshift32), so a failing run can be repeated byte for byte. */
function noise(length: number, seed: number): Uint8Array {
  const out = new Uint8Array(length);
  let x = seed >>> 0 || 1;
  for (let i = 0; i < length; i++) {
    x ^= x << 13;
    x >>>= 0;
    x ^= x >>> 17;
    x ^= x << 5;
    x >>>= 0;
    out[i] = x & 0xff;
  }
  return out;
}

/** The segments up to the first whose decoded sample is later than `t_s`, by the CLI's own decode. */
function prefixUntil(parts: Uint8Array[], sampleTimes: (number | null)[], t_s: number): Uint8Array[] {
  const end = sampleTimes.findIndex((t) => t !== null && t > t_s);
  return parts.slice(0, end < 0 ? parts.length : end);
}

interface CliFrame {
  type: string;
  t: number;
  e123?: number[];
  name?: string;
  firmware?: string;
  rate_hz?: number;
  kind?: string;
}

function decode(file: string): { frames: CliFrame[]; totals: CliTotals } {
  const r = run('node', ['--import', 'tsx', join('cli', 'main.ts'), 'decode', file], WEB, `pitatto decode ${file}`);
  const frames = r.stdout
    .toString()
    .split('\n')
    .filter((l) => l.trim() !== '')
    .map((l) => JSON.parse(l) as CliFrame);
  const last = r.stderr.trim().split('\n').pop() ?? '';
  return { frames, totals: JSON.parse(last) as CliTotals };
}

/** Writes a recording and the CLI's account of it; returns the frames the CLI decoded. */
function writeRecording(name: RecordingName, bytes: Uint8Array): CliFrame[] {
  writeFileSync(recordingPath(name), bytes);
  const { frames, totals } = decode(recordingPath(name));
  const samples = frames.filter((f) => f.type === 'sample' || f.type === 'compact');
  const info = frames.filter((f) => f.type === 'info').pop();
  const event = frames.filter((f) => f.type === 'event').pop();
  const expected: Expected = {
    totals,
    firstSampleT: samples.length > 0 ? samples[0].t : null,
    lastSampleT: samples.length > 0 ? samples[samples.length - 1].t : null,
    lastE123: samples.length > 0 ? samples[samples.length - 1].e123! : null,
    lastEventKind: event ? event.kind! : null,
    info: info ? { name: info.name!, firmware: info.firmware!, rate_hz: info.rate_hz! } : null,
  };
  writeFileSync(expectedPath(name), `${JSON.stringify(expected, null, 1)}\n`);
  return frames;
}

export default function globalSetup(): void {
  mkdirSync(DATA_DIR, { recursive: true });
  mkdirSync(SHOTS_DIR, { recursive: true });
  // incremental: the demo device (web/tools/build-demo.mjs, run by the page's build) compiles the
  // same firmware sources, so the sim must be current for the demo spec to compare the two
  run('make', ['-s', '-C', join(REPO_ROOT, 'firmware'), 'sim'], REPO_ROOT, 'building the virtual sensor');
  if (!existsSync(SIM)) throw new Error(`[e2e setup] ${SIM} was not built`);

  const walk = new Uint8Array(run(SIM, ['--scenario', SCENARIO, '--seconds', String(SECONDS)], REPO_ROOT, 'the virtual sensor').stdout);
  if (walk.length === 0) throw new Error('[e2e setup] the virtual sensor wrote no bytes');
  const frames = writeRecording('walk-twist', walk);
  // every sample's E123, by the CLI: the demo device (the same virtual sensor in WebAssembly) must match
  const walkE123 = frames.filter((f) => f.type === 'sample').map((f) => f.e123!);
  writeFileSync(walkSamplesPath(), `${JSON.stringify(walkE123)}\n`);

  // each segment's sample time: the clean recording has one frame per delimited segment, so the
  // CLI's frames map onto the segments in order
  const parts = segments(walk);
  const times: (number | null)[] = [];
  let next = 0;
  for (const part of parts) {
    // a segment yields a frame when it ends in a delimiter and has bytes before it
    const isFrame = part.length > 1 && part[part.length - 1] === 0;
    const f = isFrame ? frames[next++] : undefined;
    times.push(f && (f.type === 'sample' || f.type === 'compact') ? f.t : null);
  }
  if (next !== frames.length) throw new Error(`[e2e setup] ${parts.length} segments but ${frames.length} frames: the recording has damaged frames`);
  const t0 = frames.find((f) => f.type === 'sample')?.t ?? 0;

  // two seconds of walking, then noise: the page must keep the last good attitude
  writeRecording('good-then-noise', concat([...prefixUntil(parts, times, t0 + 2), noise(6000, 0x5eed)]));

  // one second of walking, then a hundred frames with one byte changed in each (CRC errors)
  const good = prefixUntil(parts, times, t0 + 1);
  const damaged = parts.slice(good.length, good.length + 100).map((p) => {
    const copy = p.slice();
    const at = Math.max(0, Math.floor((copy.length - 1) / 2));
    copy[at] = copy[at] ^ 0x55 || 0xaa; // never 0x00: the delimiters stay where they were
    return copy;
  });
  writeRecording('flipped-bytes', concat([...good, ...damaged]));

  // nothing but noise: no attitude at all, and no crash
  writeRecording('noise-only', noise(8000, 0xbad5eed));
}
