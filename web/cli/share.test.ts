// `pitatto share` and `pitatto unshare` as real processes (node + tsx): round trips within the
// share-link targets from quaternion columns and from raw gyro, ranges and options, the link
// from stdin, and bad command lines (exit 2, one line) and damaged links (exit 1).
import { mkdtempSync, readFileSync, writeFileSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { dirname, join } from 'node:path';
import { fileURLToPath } from 'node:url';
import { runCli, type CliRun } from './run-cli.ts';
import { describe, expect, it } from 'vitest';
import { quatAngle, resampleQuat } from '../src/gyro/index.ts';
import { broadTrack, csvColumns, simTrack } from '../src/gyro/test/session-fixtures.ts';
import { CliError } from './cli-error.ts';

const web = join(dirname(fileURLToPath(import.meta.url)), '..');
const scratch = mkdtempSync(join(tmpdir(), 'pitatto-share-'));
const excerpt = join(web, '..', 'tests', 'vectors', 'broad07_excerpt.csv.gz');

type Run = CliRun;

function cli(args: string[], stdin?: string): Promise<Run> {
  return runCli(args, { cwd: scratch, stdin });
}

/** unshare's CSV as times and quaternions (header checked). */
function readBack(text: string): { t: Float64Array; quat: Float64Array } {
  expect(text.split('\n')[0]).toBe('t,qw,qx,qy,qz');
  const c = csvColumns(text);
  const n = c.get('t')!.length;
  const quat = new Float64Array(4 * n);
  for (let i = 0; i < n; i++) ['qw', 'qx', 'qy', 'qz'].forEach((k, j) => (quat[4 * i + j] = c.get(k)![i]!));
  return { t: c.get('t')!, quat };
}

function maxDeg(a: ArrayLike<number>, b: ArrayLike<number>): number {
  let m = 0;
  for (let i = 0; 4 * i < a.length; i++) m = Math.max(m, quatAngle(a, 4 * i, b, 4 * i));
  return (m * 180) / Math.PI;
}

/** A CSV of the track with quaternion columns (and a header with extra columns, as the sim writes). */
function quatCsv(track: { t: Float64Array; quat: Float64Array }, nanRows: (i: number) => boolean = () => false): string {
  let s = 't,gx,gy,gz,qw,qx,qy,qz,step\n';
  for (let i = 0; i < track.t.length; i++) {
    const q = nanRows(i) ? 'nan,nan,nan,nan' : Array.from(track.quat.subarray(4 * i, 4 * i + 4)).join(',');
    s += `${track.t[i]},0,0,0,${q},0\n`;
  }
  return s;
}

describe.concurrent('pitatto share / unshare: round trips', { timeout: 120_000 }, () => {
  it('the sim walk, 60 s of truth quaternions: one link <= 16 KB on stdout, back within 0.05 deg at the same times', async () => {
    const track = simTrack(['--scenario', 'walk-twist', '--seconds', '60']);
    const path = join(scratch, 'walk.csv');
    writeFileSync(path, quatCsv(track));
    const share = await cli(['share', '--in', path]);
    expect(share.code, share.stderr).toBe(0);
    const link = share.stdout.trimEnd();
    expect(share.stdout.split('\n').length).toBe(2); // one line
    expect(link.startsWith('http://localhost:5173/#share=v1.')).toBe(true);
    expect(link.length - 'http://localhost:5173/#share='.length).toBeLessThanOrEqual(16 * 1024);
    const out = join(scratch, 'walk-back.csv');
    const un = await cli(['unshare', link, '--out', out]);
    expect(un.code, un.stderr).toBe(0);
    expect(un.stdout).toBe('');
    const back = readBack(readFileSync(out, 'utf8'));
    expect(Array.from(back.t)).toEqual(Array.from(track.t, (x) => Math.round(x * 1e6) / 1e6));
    expect(maxDeg(track.quat, back.quat)).toBeLessThanOrEqual(0.05);
  });

  it('a gyro-only gzip CSV (the BROAD excerpt, 286 Hz): reconstructed by the core, resampled to 100 Hz, back within 0.05 deg', async () => {
    const share = await cli(['share', '--in', excerpt]);
    expect(share.code, share.stderr).toBe(0);
    expect(share.stderr).toMatch(/100 Hz/);
    const un = await cli(['unshare', share.stdout.trim()]);
    expect(un.code, un.stderr).toBe(0);
    const back = readBack(un.stdout);
    const b = broadTrack();
    const want = resampleQuat(b.t, b.quat, 100);
    expect(back.t.length).toBe(want.t_s.length);
    expect(maxDeg(want.quat, back.quat)).toBeLessThanOrEqual(0.05);
  });

  it('--from/--to/--base/--name and the link on stdin: the range at 100 Hz, rows with nan quaternions skipped', async () => {
    const track = simTrack(['--scenario', 'walk-normal', '--seconds', '10']);
    const path = join(scratch, 'nan.csv');
    writeFileSync(path, quatCsv(track, (i) => i >= 300 && i < 310)); // 3.00..3.09 s: no attitude (under 0.5 s: slerped over)
    const share = await cli(['share', '--in', path, '--from', '2', '--to', '4.5', '--base', 'https://example.org/pitatto/', '--name', 'range <1>']);
    expect(share.code, share.stderr).toBe(0);
    expect(share.stdout.startsWith('https://example.org/pitatto/#share=v1.')).toBe(true);
    const un = await cli(['unshare', '-', '--out', join(scratch, 'range.csv')], share.stdout);
    expect(un.code, un.stderr).toBe(0);
    expect(un.stderr).toMatch(/251 samples of 'range <1>'/);
    const back = readBack(readFileSync(join(scratch, 'range.csv'), 'utf8'));
    expect(back.t[0]).toBe(2);
    expect(back.t[back.t.length - 1]).toBe(4.5);
    expect(maxDeg(track.quat.subarray(4 * 200, 4 * 300), back.quat.subarray(0, 400))).toBeLessThanOrEqual(0.05);
  });
});

// (why, command, arguments, exit code, what the message says): in-process, so the table is fast;
// the first two rows also run as real processes below, for the exit code and the one line
const errors: [string, 'share' | 'unshare', string[], number, RegExp][] = [
  ['share without --in', 'share', [], 2, /--in FILE is required/],
  ['unshare, a link cut when copied: exit 1, never made-up motion', 'unshare', ['http://localhost:5173/#share=v1.6QdtVjGSJEUMVEqq3sMDDN7CK_gBBjYX'], 1, /damaged or incomplete/],
  ['share --from that is not a number', 'share', ['--in', excerpt, '--from', 'soon'], 2, /--from 'soon' is not a number/],
  ['share --from after --to', 'share', ['--in', excerpt, '--from', '5', '--to', '2'], 2, /--from 5 is not before --to 2/],
  ['share --base with its own #fragment', 'share', ['--in', excerpt, '--base', 'http://x/#a'], 2, /must not have a #fragment/],
  ['share --base that is not a URL', 'share', ['--in', excerpt, '--base', 'localhost'], 2, /is not a URL/],
  ['share --rate out of range', 'share', ['--in', excerpt, '--rate', '0'], 2, /--rate '0'/],
  ['share, a range outside the recording', 'share', ['--in', excerpt, '--from', '100', '--to', '200'], 2, /no sample with an attitude from 100 to 200 s/],
  ['share, an unknown option', 'share', ['--in', excerpt, '--fast'], 2, /unknown option '--fast'/],
  ['share, a missing file', 'share', ['--in', join(scratch, 'nope.csv')], 2, /cannot read '.*nope.csv'/],
  ['share, a file with neither quaternion nor gyro columns', 'share', ['--in', join(scratch, 'bad.csv')], 2, /lacks columns? .*need t,qw,qx,qy,qz or t,gx,gy,gz/],
  ['unshare without a link', 'unshare', [], 2, /LINK is required/],
  ['unshare with two links (an unquoted & split it)', 'unshare', ['a', 'b'], 2, /give one LINK/],
  ['unshare, not a link', 'unshare', ['hello'], 1, /not a Pitatto share link/],
];
writeFileSync(join(scratch, 'bad.csv'), 't,x\n0,1\n');

describe('pitatto share / unshare: errors', { timeout: 60_000 }, () => {
  for (const [why, command, args, code, message] of errors) {
    it(why, async () => {
      const mod = command === 'share' ? await import('./share.ts') : await import('./unshare.ts');
      const err = await mod.main(args).then(() => null, (e: unknown) => e);
      expect(err).toBeInstanceOf(CliError);
      expect((err as CliError).code).toBe(code);
      expect((err as CliError).message).toMatch(message);
      expect((err as CliError).message).not.toMatch(/\n/);
    });
  }

  for (const [why, command, args, code, message] of errors.slice(0, 2)) {
    it(`as a process: ${why}: exit ${code}, one line on stderr, nothing on stdout`, async () => {
      const r = await cli([command, ...args]);
      expect(r.code).toBe(code);
      expect(r.stdout).toBe('');
      expect(r.stderr.trimEnd().split('\n').length).toBe(1);
      expect(r.stderr).toMatch(message);
    });
  }
});
