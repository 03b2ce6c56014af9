// The demo device's virtual sensor (firmware/ports/wasm/demo.c in WebAssembly, via DemoSensor):
// the same motion model, sensor model and firmware core as pitatto-sim, so its samples are
// pitatto-sim's, count for count; it loops past the end of the walk and survives any step size.
import { spawnSync } from 'node:child_process';
import { existsSync, readFileSync } from 'node:fs';
import { join } from 'node:path';
import { beforeAll, describe, expect, it } from 'vitest';
import { DEMO_RATE_HZ, DemoSensor, FrameStream, loadCoreSync, type DemoSettings } from '../index.ts';
import { repoRoot, wasmBytes } from './helpers.ts';

const demoWasm = join(repoRoot, 'web', 'src', 'gyro', 'wasm', 'pitatto_demo.wasm');
let module: WebAssembly.Module;

beforeAll(() => {
  loadCoreSync(wasmBytes());
  // incremental: a no-op when up to date
  const r = spawnSync(process.execPath, [join(repoRoot, 'web', 'tools', 'build-demo.mjs')], { encoding: 'utf8' });
  if (r.status !== 0 || !existsSync(demoWasm)) throw new Error(`build-demo.mjs failed: ${r.stderr}`);
  module = new WebAssembly.Module(readFileSync(demoWasm));
}, 120_000); // a rebuild (clang + wasm-opt) on two busy cores

interface Decoded {
  samples: { t: number; e123: number[]; counts: number[] }[];
  info: { name: string; rateHz: number }[];
  stats: FrameStream['stats'];
}

function decode(chunks: Uint8Array[]): Decoded {
  const s = new FrameStream();
  const out: Decoded = { samples: [], info: [], stats: s.stats };
  for (const c of chunks) {
    s.push(c, (f) => {
      if (f.type === 'sample') out.samples.push({ t: f.t, e123: Array.from(f.e123), counts: [...f.gyroCounts, ...f.accelCounts] });
      else if (f.type === 'info') out.info.push({ name: f.name, rateHz: f.rateHz });
    });
  }
  out.stats = s.stats;
  return out;
}

function sim(args: string[]): Uint8Array {
  const bin = join(repoRoot, 'firmware', 'build', 'pitatto-sim');
  spawnSync('make', ['-s', '-C', join(repoRoot, 'firmware'), 'sim']); // incremental: the same sources as the demo module
  const r = spawnSync(bin, args, { maxBuffer: 1 << 26 });
  if (r.status !== 0) throw new Error(`pitatto-sim ${args.join(' ')}: ${r.stderr}`);
  return new Uint8Array(r.stdout);
}

function run(settings: DemoSettings, seconds: number, step: number): Decoded {
  const d = new DemoSensor(module, settings);
  const chunks = [d.takeBoot()];
  for (let made = 0; made < seconds * DEMO_RATE_HZ; made += step) chunks.push(d.step(Math.min(step, seconds * DEMO_RATE_HZ - made)));
  return decode(chunks);
}

describe('DemoSensor', () => {
  // (why, settings, pitatto-sim arguments)
  it.each([
    ['the default demo is the walk with a twist, seed 1', {}, ['--scenario', 'walk-twist', '--seed', '1']],
    ['another scenario and seed reach the C models', { scenario: 'walk-normal', seed: 7 } as DemoSettings, ['--scenario', 'walk-normal', '--seed', '7']],
    ['the twist setting reaches the motion model (in millidegrees)', { twist_deg: 25 }, ['--scenario', 'walk-twist', '--twist', '25']],
  ])('%s: the same counts and E123 as pitatto-sim for 12 s', (_why, settings, args) => {
    const demo = run(settings, 12, 37);
    const ref = decode([sim([...args, '--seconds', '12'])]);
    expect(demo.samples.length).toBe(1200);
    expect(demo.samples).toEqual(ref.samples);
    // the walk starts at 3 s: the attitude really moves
    const spread = Math.max(...demo.samples.map((s) => Math.abs(s.e123[0] - demo.samples[0].e123[0])));
    expect(spread).toBeGreaterThan(0.1);
    expect(demo.info.every((i) => i.name === 'pitatto-demo' && i.rateHz === 100)).toBe(true);
    expect(demo.stats.crcErrors + demo.stats.lost + demo.stats.resyncs).toBe(0);
  });

  it('step sizes do not change the output (the worker makes however many are due)', () => {
    expect(run({}, 6, 1).samples).toEqual(run({}, 6, 250).samples);
  });

  it('loops past the end of the walk with no gap, no jump in time and no lost frames', () => {
    const d = run({ scenario: 'walk-normal' }, 120, 50); // the walk is about 47 s
    expect(d.samples.length).toBe(12_000);
    expect(d.stats.lost).toBe(0);
    expect(d.stats.restarts).toBe(0);
    for (let i = 1; i < d.samples.length; i++) {
      if (Math.abs(d.samples[i].t - d.samples[i - 1].t - 0.01) > 1e-9) throw new Error(`time step at sample ${i}`);
    }
    // still walking in the third pass: the shank swings in the last 10 s
    const last = d.samples.slice(-1000).map((s) => s.e123[0]);
    expect(Math.max(...last) - Math.min(...last)).toBeGreaterThan(0.1);
  });

  it('rejects a scenario it does not have', () => {
    expect(() => new DemoSensor(module, { scenario: 'moonwalk' as DemoSettings['scenario'] })).toThrow(/rejected its settings/);
  });
});
