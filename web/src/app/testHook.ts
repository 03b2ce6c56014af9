import type { LinkStats } from '../gyro/index.ts';
import type { TimingSnapshot } from './FrameTiming.ts';

/**
 * `window.__pitatto`: a small read-only window into the page, for the Playwright specs in
 * tests/e2e and for anyone poking at the page from the console. Documented in app/README.md.
 *
 * - `ready`: true once the WASM decoder is loaded, the controls are live and (when WebGL works)
 *   the first 3D frame has been drawn.
 * - `stats()`: a copy of the current session's decoder counters (LinkStats: bytes, frames, samples,
 *   lost, restarts, crcErrors, resyncs, rejects). A session starts at each connect or open; before
 *   the first one the counters are all zero.
 * - `lastE123()`: the sensor's attitude as received, 9 direction cosines column-major (e1x e1y e1z
 *   e2x … e3z), or null before any sample. It survives the end of a session, as the view does.
 * - `registeredE123()`: the attitude on screen, E_ref^T E(t) after "Change viewpoint" (E_ref = the
 *   attitude at that instant; identity before any, and after "Reset"), same layout; null before any sample.
 * - `registered()`: true while a "Change viewpoint" registration is in force.
 * - `samples()`: the number of samples shown in the current session.
 * - `source()`: the current or last source: 'serial' | 'bluetooth' | 'websocket' | 'demo' | 'recording' | null.
 * - `plotPoints()`: samples in the live plots' 10 s window.
 * - `camera()`: the camera's position then its orbit target in three.js world coordinates,
 *   [px, py, pz, tx, ty, tz] (world +Y = reference x₀ up, +Z = y₀ forward, +X = z₀); null without WebGL.
 *   The presets put the camera along +Z (Front), +X (Side), +Y (Top) from the target.
 * - `leg()`: the leg sizes in force (shankLength_m, footLength_m) and the drawn boxes' extents along
 *   e1 e2 e3 in metres, read from their geometry (shank_m, foot_m); null without WebGL.
 * - `timing()`: the page's frame timing (FrameTiming.ts) for `npm run bench -- web`.
 */
export interface PitattoTestHook {
  ready: boolean;
  stats(): LinkStats;
  lastE123(): number[] | null;
  registeredE123(): number[] | null;
  registered(): boolean;
  samples(): number;
  source(): string | null;
  plotPoints(): number;
  camera(): number[] | null;
  leg(): { shankLength_m: number; footLength_m: number; shank_m: number[]; foot_m: number[] } | null;
  timing(): TimingSnapshot;
}

declare global {
  interface Window {
    __pitatto?: PitattoTestHook;
  }
}

/** What the hook reads from; the page implements it. */
export type TestHookSource = Omit<PitattoTestHook, 'ready'>;

/** Defines `window.__pitatto` (not ready yet) and returns it, so the page can set `ready`. */
export function installTestHook(source: TestHookSource): PitattoTestHook {
  const hook: PitattoTestHook = {
    ready: false,
    stats: () => source.stats(),
    lastE123: () => source.lastE123(),
    registeredE123: () => source.registeredE123(),
    registered: () => source.registered(),
    samples: () => source.samples(),
    source: () => source.source(),
    plotPoints: () => source.plotPoints(),
    camera: () => source.camera(),
    leg: () => source.leg(),
    timing: () => source.timing(),
  };
  window.__pitatto = hook;
  return hook;
}
