// The recordings the specs open, and what the CLI decoded from each (the oracle). global-setup.ts
// writes both into tests/e2e/.output/data/ before any spec runs; specs only read them.
import { readFileSync } from 'node:fs';
import { dirname, join } from 'node:path';
import { fileURLToPath } from 'node:url';

export const E2E_DIR = dirname(fileURLToPath(import.meta.url));
export const REPO_ROOT = join(E2E_DIR, '..', '..');
export const OUTPUT_DIR = join(E2E_DIR, '.output');
export const DATA_DIR = join(OUTPUT_DIR, 'data');
export const SHOTS_DIR = join(OUTPUT_DIR, 'screenshots');

/** The counts the CLI prints on stderr at the end of `pitatto decode`. */
export interface CliTotals {
  bytes: number;
  frames: number;
  samples: number;
  info: number;
  events: number;
  lost: number;
  restarts: number;
  crc_errors: number;
  resyncs: number;
  rejects: Record<string, number>;
}

/** What `pitatto decode FILE` said about one recording. */
export interface Expected {
  totals: CliTotals;
  /** Device time of the first and last sample, s (null without samples). */
  firstSampleT: number | null;
  lastSampleT: number | null;
  /** E123 of the last sample, column-major (null without samples). */
  lastE123: number[] | null;
  /** Kind of the last event frame, as the CLI names it (null without one). */
  lastEventKind: string | null;
  /** Name, firmware and rate of the last info frame (null without one). */
  info: { name: string; firmware: string; rate_hz: number } | null;
}

export interface Recording {
  name: string;
  path: string;
  expected: Expected;
}

/** Recordings made by global-setup.ts: the virtual sensor's walk, and damaged variants of it. */
export const RECORDING_NAMES = ['walk-twist', 'good-then-noise', 'flipped-bytes', 'noise-only'] as const;
export type RecordingName = (typeof RECORDING_NAMES)[number];

export function recordingPath(name: RecordingName): string {
  return join(DATA_DIR, `${name}.bin`);
}

export function expectedPath(name: RecordingName): string {
  return join(DATA_DIR, `${name}.expected.json`);
}

/** Every sample's E123 in the walk-twist recording, by the CLI (written by global-setup.ts). */
export function walkSamplesPath(): string {
  return join(DATA_DIR, 'walk-twist.samples.json');
}

export function walkSamplesE123(): number[][] {
  return JSON.parse(readFileSync(walkSamplesPath(), 'utf8')) as number[][];
}

/** A recording and its oracle; throws when global setup has not written them. */
export function recording(name: RecordingName): Recording {
  const path = recordingPath(name);
  const expected = JSON.parse(readFileSync(expectedPath(name), 'utf8')) as Expected;
  return { name, path, expected };
}

/**
 * E123 (column-major: e1 e2 e3 = the rotation's columns) of a unit quaternion w x y z: the specs'
 * own arithmetic, not the page's, so that they check the page against something it does not share.
 */
export function e123OfQuat([w, x, y, z]: number[]): number[] {
  return [
    1 - 2 * (y * y + z * z), 2 * (x * y + w * z), 2 * (x * z - w * y),
    2 * (x * y - w * z), 1 - 2 * (x * x + z * z), 2 * (y * z + w * x),
    2 * (x * z + w * y), 2 * (y * z - w * x), 1 - 2 * (x * x + y * y),
  ];
}

/** Largest difference between two equal-length number lists (Infinity if the lengths differ). */
export function maxAbsDiff(a: readonly number[], b: readonly number[]): number {
  if (a.length !== b.length) return Number.POSITIVE_INFINITY;
  let d = 0;
  for (let i = 0; i < a.length; i++) d = Math.max(d, Math.abs(a[i] - b[i]));
  return d;
}
