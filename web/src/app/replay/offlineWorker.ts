// The offline reconstruction's worker: the core's batch reconstruction (bias 'offline', 6d when
// the session has accelerometer samples) off the UI thread, aligned to the device's attitude at
// the first sample so both series share the boot frame. One request at a time; the page
// terminates the worker to cancel.
import { loadCore, reconstruct, RECORD_STRIDE, type ReconstructMode } from '../../gyro/index.ts';
import { strictlyIncreasing } from './coreTime.ts';

/** main -> worker */
export interface OfflineRequest {
  type: 'run';
  /** n device times, s, non-decreasing. */
  t_s: Float64Array;
  /** 3n rad/s and 3n m/s² (null: gyro only). */
  gyro_rad_s: Float32Array;
  accel_m_s2: Float32Array | null;
  /** The device's E123 at the first sample (column-major). */
  e0: Float64Array;
  /** URL of the core's .wasm, resolved by the page. */
  wasmUrl: string;
}
/** worker -> main */
export type OfflineReply =
  | { type: 'done'; e123: Float32Array; mode: ReconstructMode }
  | { type: 'error'; message: string };

interface WorkerScope {
  onmessage: ((ev: MessageEvent<OfflineRequest>) => void) | null;
  postMessage(message: OfflineReply, transfer: Transferable[]): void;
}
const scope = self as unknown as WorkerScope;

scope.onmessage = async (ev: MessageEvent<OfflineRequest>) => {
  const r = ev.data;
  if (r?.type !== 'run') return;
  try {
    await loadCore(r.wasmUrl);
    const n = r.t_s.length;
    const time = strictlyIncreasing(r.t_s);
    const gyro = Float64Array.from(r.gyro_rad_s);
    let accel = r.accel_m_s2 ? Float64Array.from(r.accel_m_s2) : null;
    let mode: ReconstructMode = accel ? '6d' : 'gyro';
    let records: Float64Array;
    try {
      records = reconstruct(time, gyro, accel, { mode, bias: 'offline' });
    } catch (err) {
      if (mode !== '6d') throw err;
      // accelerometer samples the core refuses (e.g. missing in compact samples): gyro alone
      mode = 'gyro';
      accel = null;
      records = reconstruct(time, gyro, null, { mode, bias: 'offline' });
    }
    const e = r.e0;
    const out = new Float32Array(9 * n);
    for (let i = 0; i < n; i++) {
      const at = i * RECORD_STRIDE;
      // column c of E0·R(i): E0 times R's column c
      for (let c = 0; c < 9; c += 3) {
        const x = records[at + c], y = records[at + c + 1], z = records[at + c + 2];
        out[9 * i + c] = e[0] * x + e[3] * y + e[6] * z;
        out[9 * i + c + 1] = e[1] * x + e[4] * y + e[7] * z;
        out[9 * i + c + 2] = e[2] * x + e[5] * y + e[8] * z;
      }
    }
    scope.postMessage({ type: 'done', e123: out, mode }, [out.buffer]);
  } catch (err) {
    scope.postMessage({ type: 'error', message: err instanceof Error ? err.message : String(err) }, []);
  }
};
