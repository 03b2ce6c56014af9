import type { LinkStats } from '../gyro/index.ts';

/**
 * `window.__pitatto`: a small read-only window into the page, for the Playwright specs in
 * tests/e2e and for anyone poking at the page from the console. Documented in app/README.md.
 *
 * - `ready`: true once the WASM decoder is loaded, the controls are live and (when WebGL works)
 *   the first 3D frame has been drawn.
 * - `stats()`: a copy of the current session's decoder counters (LinkStats: bytes, frames, samples,
 *   lost, restarts, crcErrors, resyncs, rejects). A session starts at each connect or open; before
 *   the first one the counters are all zero.
 * - `lastE123()`: the attitude on screen, 9 direction cosines column-major (e1x e1y e1z e2x … e3z),
 *   or null before any sample. It survives the end of a session, as the view does.
 * - `samples()`: the number of samples shown in the current session.
 */
export interface PitattoTestHook {
  ready: boolean;
  stats(): LinkStats;
  lastE123(): number[] | null;
  samples(): number;
}

declare global {
  interface Window {
    __pitatto?: PitattoTestHook;
  }
}

/** What the hook reads from; the page implements it. */
export interface TestHookSource {
  stats(): LinkStats;
  lastE123(): number[] | null;
  samples(): number;
}

/** Defines `window.__pitatto` (not ready yet) and returns it, so the page can set `ready`. */
export function installTestHook(source: TestHookSource): PitattoTestHook {
  const hook: PitattoTestHook = {
    ready: false,
    stats: () => source.stats(),
    lastE123: () => source.lastE123(),
    samples: () => source.samples(),
  };
  window.__pitatto = hook;
  return hook;
}
