// The demo device's worker: the virtual sensor (DemoSensor) paced in real time. Every tick it
// makes the samples the wall clock says are due, 100 Hz, and posts their bytes as one chunk.
import { DEMO_RATE_HZ, DemoSensor, type DemoSettings } from './DemoSensor.ts';

/** main -> worker */
export interface DemoStart {
  type: 'start';
  wasmUrl: string;
  settings: DemoSettings;
  /** Interval between chunks, ms. */
  tick_ms: number;
}
/** worker -> main */
export type DemoMessage = { type: 'ready' } | { type: 'bytes'; bytes: Uint8Array } | { type: 'error'; message: string };

/** A tab in the background gets few timer ticks: never make more than this at once (the rest is skipped). */
const MAX_CATCH_UP_S = 1;

/** The worker scope's part used here (typed locally: this file is also checked with the DOM lib). */
interface WorkerScope {
  onmessage: ((ev: MessageEvent<DemoStart>) => void) | null;
  postMessage(message: DemoMessage, transfer: Transferable[]): void;
}
const scope = self as unknown as WorkerScope;

function post(m: DemoMessage, transfer: Transferable[] = []): void {
  scope.postMessage(m, transfer);
}

scope.onmessage = async (ev: MessageEvent<DemoStart>) => {
  if (ev.data?.type !== 'start') return;
  const { wasmUrl, settings, tick_ms } = ev.data;
  let sensor: DemoSensor;
  try {
    const response = await fetch(wasmUrl);
    if (!response.ok) throw new Error(`${wasmUrl}: HTTP ${response.status}`);
    sensor = new DemoSensor(await WebAssembly.compile(await response.arrayBuffer()), settings);
  } catch (err) {
    post({ type: 'error', message: `the virtual sensor did not load: ${(err as Error)?.message ?? err}` });
    return;
  }
  post({ type: 'ready' });
  const boot = sensor.takeBoot();
  post({ type: 'bytes', bytes: boot }, [boot.buffer]);
  const start_ms = performance.now();
  let made = 0; // samples made, counted from start_ms
  setInterval(() => {
    const due = Math.floor(((performance.now() - start_ms) / 1000) * DEMO_RATE_HZ);
    if (due - made > MAX_CATCH_UP_S * DEMO_RATE_HZ) made = due - MAX_CATCH_UP_S * DEMO_RATE_HZ;
    if (due <= made) return;
    const bytes = sensor.step(due - made);
    made = due;
    post({ type: 'bytes', bytes }, [bytes.buffer]);
  }, tick_ms);
};
