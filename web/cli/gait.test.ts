// `pitatto gait` as a real process (node + tsx, the WASM build) on the virtual sensor's walks:
// the JSON, the options, a session it cannot analyse, and bad command lines (gzip and the CSV
// reader's own refusals are covered by reconstruct.test.ts: the same samples-csv.ts).
import { spawnSync } from 'node:child_process';
import { mkdtempSync, writeFileSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { dirname, join } from 'node:path';
import { fileURLToPath } from 'node:url';
import { runCli, type CliRun } from './run-cli.ts';
import { describe, expect, it } from 'vitest';
import type { GaitResult } from '../src/gyro/index.ts';

const web = join(dirname(fileURLToPath(import.meta.url)), '..');
const root = join(web, '..');
const scratch = mkdtempSync(join(tmpdir(), 'pitatto-gait-'));

type Run = CliRun;

function cli(args: string[]): Promise<Run> {
  return runCli(['gait', ...args], { cwd: scratch });
}

/** pitatto-sim --format csv with `args`, as text. */
function simCsv(args: string[]): string {
  spawnSync('make', ['-s', '-C', join(root, 'firmware'), 'sim']);
  const r = spawnSync(join(root, 'firmware', 'build', 'pitatto-sim'), [...args, '--format', 'csv'], { maxBuffer: 1 << 28, encoding: 'utf8' });
  if (r.status !== 0) throw new Error(`pitatto-sim ${args.join(' ')}: ${r.stderr}`);
  return r.stdout;
}

function file(name: string, content: string | Uint8Array): string {
  const path = join(scratch, name);
  writeFileSync(path, content);
  return path;
}

const walk = simCsv(['--scenario', 'walk-twist', '--twist', '10', '--seed', '3']);
const walkPath = file('walk.csv', walk);
/** The same walk without the accelerometer columns. */
const gyroOnly = walk.trimEnd().split('\n').map((l) => l.split(',').slice(0, 4).join(',')).join('\n');

describe('gait CLI: results', () => {
  it('the walk-twist protocol with --compare 1,0: two bouts, 10 deg twist in the first, told apart; rounded to 1e-4', async () => {
    const r = await cli(['--in', walkPath, '--compare', '1,0']);
    expect(r.code, r.stderr).toBe(0);
    const g = JSON.parse(r.stdout) as GaitResult;
    expect(g.bouts.length).toBe(2);
    expect(Math.abs(g.bouts[0]!.twist_deg.mean - 10)).toBeLessThan(2);
    expect(Math.abs(g.bouts[1]!.twist_deg.mean)).toBeLessThan(2);
    expect([g.comparison!.a, g.comparison!.b]).toEqual([1, 0]);
    expect(g.comparison!.twistDiff_deg, 'bout 1 minus bout 0').toBeLessThan(-8);
    expect(g.comparison!.distinct).toBe(true);
    const s = g.bouts[0]!.steps[0]!;
    for (const x of [s.toeOff_s, s.heelStrike_s, s.twist_deg, s.swingRange_deg]) expect(Math.abs(x * 1e4 - Math.round(x * 1e4))).toBeLessThan(1e-6);
    expect(g.findings).toEqual([]);
  });

  it('gyro only: a finding without --long-axis, the analysis with it', async () => {
    const path = file('gyro.csv', gyroOnly);
    const without = JSON.parse((await cli(['--in', path])).stdout) as GaitResult;
    expect(without.bouts).toEqual([]);
    expect(without.findings.join(' ')).toMatch(/no accelerometer.*--long-axis/);
    const r = await cli(['--in', path, '--long-axis=1,0,0']);
    const g = JSON.parse(r.stdout) as GaitResult;
    expect(g.mounting!.source).toBe('user');
    expect(g.bouts.length).toBe(2);
  });

  it('standing only: exit 0, JSON with "no walking bouts found"', async () => {
    const r = await cli(['--in', file('still.csv', simCsv(['--scenario', 'standstill', '--seconds', '10']))]);
    expect(r.code).toBe(0);
    expect((JSON.parse(r.stdout) as GaitResult).findings).toContain('no walking bouts found');
  });
});

describe.concurrent('gait CLI: bad command lines and files (exit 2, one line naming the problem)', () => {
  // [args, message pattern, why]
  const cases: [string[], RegExp, string][] = [
    [[], /--in FILE is required/, 'no input'],
    [['--in', 'walk.csv', '--long-axis', '1,0'], /--long-axis '1,0' is not 3 numbers/, 'two numbers for the axis'],
    [['--in', 'walk.csv', '--compare', '0,x'], /--compare '0,x' is not 2 bout indices/, 'a non-number bout'],
    [['--in', 'walk.csv', '--twist'], /unknown option '--twist'/, 'an unknown option'],
  ];
  for (const [args, pattern, why] of cases) {
    it(why, async () => {
      const r = await cli(args);
      expect(r.code).toBe(2);
      expect(r.stdout).toBe('');
      expect(r.stderr).toMatch(pattern);
      expect(r.stderr.trimEnd().split('\n').length).toBe(1);
    });
  }

  it('time going backwards names the line', async () => {
    const path = file('back.csv', 't,gx,gy,gz\n0,0,0,0\n0.01,0,0,0\n0.005,0,0,0\n');
    const r = await cli(['--in', path, '--long-axis', '1,0,0']);
    expect(r.code).toBe(2);
    expect(r.stderr).toMatch(/back\.csv:4/);
  });
});
