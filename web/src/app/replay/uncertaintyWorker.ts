// The replay's uncertainty worker: the core's offline 6d uncertainty of a session's raw samples,
// off the UI thread (ReplayUncertainty.ts starts it once the offline reconstruction is ready, so
// it never competes with the first frame). One request at a time; the page terminates it to cancel.
import { GAP_MAX_S, loadCore, reconstructUncertainty, UNCERTAINTY_STRIDE } from '../../gyro/index.ts';
import { strictlyIncreasing } from './coreTime.ts';

/** main -> worker */
export interface UncertaintyRequest {
  type: 'run';
  /** n device times (s), 3n rad/s, 3n m/s². */
  t_s: Float64Array;
  gyro_rad_s: Float32Array;
  accel_m_s2: Float32Array;
  /** URL of the core's .wasm, resolved by the page. */
  wasmUrl: string;
}
/** worker -> main: every sample's 1-sigma inclination (deg), and the samples that follow a gap. */
export type UncertaintyReply =
  | { type: 'done'; inclination_deg: Float32Array; gaps: number[] }
  | { type: 'error'; message: string };

interface WorkerScope {
  onmessage: ((ev: MessageEvent<UncertaintyRequest>) => void) | null;
  postMessage(message: UncertaintyReply, transfer: Transferable[]): void;
}
const scope = self as unknown as WorkerScope;

scope.onmessage = async (ev: MessageEvent<UncertaintyRequest>) => {
  const r = ev.data;
  if (r?.type !== 'run') return;
  try {
    await loadCore(r.wasmUrl);
    const n = r.t_s.length;
    const time = strictlyIncreasing(r.t_s);
    const gaps: number[] = [];
    for (let i = 1; i < n; i++) if (r.t_s[i] - r.t_s[i - 1] > GAP_MAX_S) gaps.push(i);
    const u = reconstructUncertainty(time, Float64Array.from(r.gyro_rad_s), Float64Array.from(r.accel_m_s2), 'offline');
    const out = new Float32Array(n);
    for (let i = 0; i < n; i++) out[i] = u[i * UNCERTAINTY_STRIDE];
    scope.postMessage({ type: 'done', inclination_deg: out, gaps }, [out.buffer]);
  } catch (err) {
    scope.postMessage({ type: 'error', message: err instanceof Error ? err.message : String(err) }, []);
  }
};
