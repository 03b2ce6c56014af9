// The bridge (web/server/bridge.ts) end to end in Node: `--sim` spawns pitatto-sim, paces it by
// its timestamps and forwards it over a real WebSocket; the page's WebSocketLink (with the `ws`
// client in place of the browser's WebSocket) receives what pitatto-sim wrote, in real time.
/// <reference path="../../../server/ws.d.ts" />
import { spawn, spawnSync, type ChildProcess } from 'node:child_process';
import { join } from 'node:path';
import { createInterface } from 'node:readline';
import { WebSocket } from 'ws';
import { afterAll, beforeAll, describe, expect, it } from 'vitest';
import { FrameStream, WebSocketLink, loadCoreSync, type LinkCloseReason, type WebSocketLike } from '../index.ts';
import { repoRoot, wasmBytes } from './helpers.ts';

const web = join(repoRoot, 'web');
let bridge: ChildProcess;
let url = '';

beforeAll(async () => {
  loadCoreSync(wasmBytes());
  spawnSync('make', ['-s', '-C', join(repoRoot, 'firmware'), 'sim']); // incremental
  bridge = spawn(process.execPath, ['--import', 'tsx', join('server', 'bridge.ts'), '--sim', '--port', '0'], { cwd: web, stdio: ['ignore', 'pipe', 'pipe'] });
  url = await new Promise<string>((resolve, reject) => {
    createInterface({ input: bridge.stdout! }).once('line', resolve);
    bridge.once('exit', (code) => reject(new Error(`the bridge exited (${code})`)));
  });
}, 30_000);

afterAll(() => {
  bridge?.kill('SIGTERM');
});

function simSamples(seconds: number): number[][] {
  const r = spawnSync(join(repoRoot, 'firmware', 'build', 'pitatto-sim'), ['--scenario', 'walk-twist', '--seed', '1', '--seconds', String(seconds)], { maxBuffer: 1 << 26 });
  const s = new FrameStream();
  const out: number[][] = [];
  s.push(new Uint8Array(r.stdout), (f) => {
    if (f.type === 'sample') out.push(Array.from(f.e123));
  });
  return out;
}

describe('bridge --sim', () => {
  it('prints its address, then streams the virtual sensor at 100 Hz to a WebSocketLink', async () => {
    expect(url).toMatch(/^ws:\/\/127\.0\.0\.1:\d+$/);
    const stream = new FrameStream();
    const e123: number[][] = [];
    const seqs: number[] = [];
    const closes: LinkCloseReason[] = [];
    const link = new WebSocketLink({ url, open: (u) => new WebSocket(u) as unknown as WebSocketLike }, {
      onChunk: (c) => stream.push(c, (f) => {
        if (f.type === 'sample') {
          e123.push(Array.from(f.e123));
          seqs.push(f.seq);
        }
      }),
      onClose: (r) => closes.push(r),
    });
    await link.connect();
    const t0 = performance.now();
    await new Promise((r) => setTimeout(r, 1500));
    const elapsed_s = (performance.now() - t0) / 1000;
    await link.disconnect();
    expect(closes).toEqual(['closed']);
    // paced: about 100 samples per second of wall time, not the whole walk at once
    expect(e123.length / elapsed_s).toBeGreaterThan(60);
    expect(e123.length / elapsed_s).toBeLessThan(140);
    expect(stream.stats.crcErrors).toBe(0);
    expect(stream.stats.lost).toBe(0);
    // pitatto-sim's own samples, in order, none skipped (a page joining late starts mid-stream)
    const ref = simSamples(5);
    expect(seqs).toEqual(seqs.map((_, k) => seqs[0] + k));
    expect(e123).toEqual(ref.slice(seqs[0], seqs[0] + e123.length));
  }, 20_000);

  it('refuses bad arguments with a usage line and exit code 2', () => {
    const r = spawnSync(process.execPath, ['--import', 'tsx', join('server', 'bridge.ts'), '--serial', '/dev/null', '--sim'], { cwd: web, encoding: 'utf8' });
    expect(r.status).toBe(2);
    expect(r.stderr).toContain('give exactly one of --serial PATH or --sim');
  });
});
