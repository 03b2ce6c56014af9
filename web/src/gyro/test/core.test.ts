// Loading the core: before, during and after; idempotent; a failed load can be retried.
import { describe, expect, it } from 'vitest';
import { coreLoaded, FrameStream, loadCore, loadCoreSync } from '../index.ts';
import { vectors, hex, wasmBytes } from './helpers.ts';

describe('loadCore', () => {
  it('a FrameStream before loading throws, naming the fix', () => {
    expect(coreLoaded()).toBe(false);
    expect(() => new FrameStream()).toThrow(/loadCore/);
  });

  it('rejects bytes that are not WebAssembly, and stays unloaded', async () => {
    await expect(loadCore(new Uint8Array([1, 2, 3, 4]))).rejects.toThrow();
    expect(coreLoaded()).toBe(false);
  });

  it('loads from bytes; later calls (async or sync, any argument) do nothing', async () => {
    await loadCore(wasmBytes());
    expect(coreLoaded()).toBe(true);
    await loadCore(new Uint8Array([1, 2, 3])); // not even looked at
    loadCoreSync(new Uint8Array([1, 2, 3]));
    const s = new FrameStream();
    const seqs: number[] = [];
    s.push(hex(vectors('sample.tsv')[1]!.wire_hex), (f) => seqs.push(f.seq));
    expect(seqs).toEqual([1]);
    s.dispose();
  });
});
