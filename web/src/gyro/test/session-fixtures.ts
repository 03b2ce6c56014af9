// Fixtures of the session tests: the virtual sensor's ground-truth quaternions, the committed
// BROAD excerpt reconstructed by the core, sessions made from them, and a seeded PRNG.
import { spawnSync } from 'node:child_process';
import { readFileSync } from 'node:fs';
import { join } from 'node:path';
import { gunzipSync } from 'node:zlib';
import { loadCoreSync, reconstruct, RECORD_QUAT, RECORD_STRIDE } from '../index.ts';
import { SessionBuilder } from '../session/builder.ts';
import { e123FromQuatInto } from '../session/quat.ts';
import type { Session } from '../session/schema.ts';
import { repoRoot, wasmBytes } from './helpers.ts';

export interface QuatTrack {
  t: Float64Array;
  quat: Float64Array;
  gyro: Float64Array;
  accel: Float64Array | null;
}

/** Columns of a CSV text by name (# comments and blank lines skipped). */
export function csvColumns(text: string): Map<string, Float64Array> {
  const lines = text.split('\n').filter((l) => l.trim() !== '' && !l.startsWith('#'));
  const head = lines[0]!.split(',');
  const cols = head.map(() => new Float64Array(lines.length - 1));
  for (let i = 1; i < lines.length; i++) {
    const cells = lines[i]!.split(',');
    for (let k = 0; k < head.length; k++) cols[k]![i - 1] = cells[k] === '' || cells[k] === undefined ? NaN : Number(cells[k]);
  }
  return new Map(head.map((h, k) => [h, cols[k]!]));
}

/** pitatto-sim --format csv with `args`: its times, truth quaternions, gyro and accel. */
export function simTrack(args: string[]): QuatTrack {
  spawnSync('make', ['-s', '-C', join(repoRoot, 'firmware'), 'sim']);
  const r = spawnSync(join(repoRoot, 'firmware', 'build', 'pitatto-sim'), [...args, '--format', 'csv'], { maxBuffer: 1 << 28, encoding: 'utf8' });
  if (r.status !== 0) throw new Error(`pitatto-sim ${args.join(' ')}: ${r.stderr}`);
  const c = csvColumns(r.stdout);
  const n = c.get('t')!.length;
  const quat = new Float64Array(4 * n), gyro = new Float64Array(3 * n), accel = new Float64Array(3 * n);
  for (let i = 0; i < n; i++) {
    ['qw', 'qx', 'qy', 'qz'].forEach((k, j) => (quat[4 * i + j] = c.get(k)![i]!));
    ['gx', 'gy', 'gz'].forEach((k, j) => (gyro[3 * i + j] = c.get(k)![i]!));
    ['ax', 'ay', 'az'].forEach((k, j) => (accel[3 * i + j] = c.get(k)![i]!));
  }
  return { t: c.get('t')!, quat, gyro, accel };
}

/** tests/vectors/broad07_excerpt.csv.gz (286 Hz, gyro only) reconstructed by the core (gyro, auto bias). */
export function broadTrack(): QuatTrack {
  const c = csvColumns(gunzipSync(readFileSync(join(repoRoot, 'tests', 'vectors', 'broad07_excerpt.csv.gz'))).toString('utf8'));
  const n = c.get('t')!.length;
  const gyro = new Float64Array(3 * n), accel = new Float64Array(3 * n);
  for (let i = 0; i < n; i++) {
    ['gx', 'gy', 'gz'].forEach((k, j) => (gyro[3 * i + j] = c.get(k)![i]!));
    ['ax', 'ay', 'az'].forEach((k, j) => (accel[3 * i + j] = c.get(k)![i]!));
  }
  loadCoreSync(wasmBytes());
  const rec = reconstruct(c.get('t')!, gyro, accel, { mode: 'gyro', bias: 'auto' });
  const quat = new Float64Array(4 * n);
  for (let i = 0; i < n; i++) for (let j = 0; j < 4; j++) quat[4 * i + j] = rec[i * RECORD_STRIDE + RECORD_QUAT + j]!;
  return { t: c.get('t')!, quat, gyro, accel };
}

/** A session of the track, as a recorder would build it (E123 from the quaternions). */
export function sessionOf(track: QuatTrack, name = 'walk'): Session {
  const b = new SessionBuilder();
  const e = new Float64Array(9);
  const n = track.t.length;
  for (let i = 0; i < n; i++) {
    e123FromQuatInto(e, 0, track.quat, 4 * i);
    b.append({ t: track.t[i]!, e123: e, gyro: track.gyro.subarray(3 * i, 3 * i + 3), accel: track.accel?.subarray(3 * i, 3 * i + 3) ?? null, status: i & 3 });
  }
  return b.build({ id: 'fixture', name, createdAt_ms: 1_765_000_000_000, sensor: null, source: 'demo', marks: [], gaps: [] });
}

/** Seeded PRNG (mulberry32) in [0, 1). */
export function prng(seed: number): () => number {
  let a = seed >>> 0;
  return () => {
    a = (a + 0x6d2b79f5) >>> 0;
    let t = a;
    t = Math.imul(t ^ (t >>> 15), t | 1);
    t ^= t + Math.imul(t ^ (t >>> 7), t | 61);
    return ((t ^ (t >>> 14)) >>> 0) / 4294967296;
  };
}

/** Largest rotation angle between matching quaternions of a and b, in degrees. */
export function maxAngleDeg(a: ArrayLike<number>, b: ArrayLike<number>, angle: (a: ArrayLike<number>, ao: number, b: ArrayLike<number>, bo: number) => number): number {
  let m = 0;
  for (let i = 0; 4 * i < a.length; i++) m = Math.max(m, angle(a, 4 * i, b, 4 * i));
  return (m * 180) / Math.PI;
}
