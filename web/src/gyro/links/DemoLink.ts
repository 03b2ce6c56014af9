// The demo device: the virtual sensor in a Worker (demoWorker.ts), so the whole pipeline runs
// with no hardware. Its bytes are the firmware's own: the worker runs firmware/core and the host
// port's motion and sensor models, compiled to WebAssembly.
import { LinkConnectError, type ByteLink, type LinkEvents } from './ByteLink.ts';
import type { DemoSettings } from './DemoSensor.ts';
import type { DemoMessage, DemoStart } from './demoWorker.ts';

/** Interval between chunks, ms: 50 ms carries 5 samples at 100 Hz. */
const DEMO_TICK_MS = 50;
/** The worker must have loaded the virtual sensor within this time. */
const DEMO_START_TIMEOUT_MS = 15_000;

export interface DemoLinkOptions extends DemoSettings {
  /** URL of pitatto_demo.wasm; default the one bundled with the page. */
  wasmUrl?: string;
}

export class DemoLink implements ByteLink {
  readonly kind = 'demo' as const;
  private readonly options: DemoLinkOptions;
  private readonly events: LinkEvents;
  private worker: Worker | null = null;
  private open = false;

  constructor(options: DemoLinkOptions, events: LinkEvents) {
    this.options = options;
    this.events = events;
  }

  get connected(): boolean {
    return this.open;
  }

  /** Starts the worker; resolves once the virtual sensor is running. */
  async connect(signal?: AbortSignal): Promise<void> {
    if (this.worker) throw new Error('[demo] connect() while connected');
    const wasmUrl = this.options.wasmUrl ?? new URL((await import('../wasm/pitatto_demo.wasm?url')).default, globalThis.location?.href).href;
    const worker = new Worker(new URL('./demoWorker.ts', import.meta.url), { type: 'module', name: 'pitatto-demo' });
    this.worker = worker;
    await new Promise<void>((resolve, reject) => {
      const fail = (message: string, kind: LinkConnectError['kind'] = 'open-failed'): void => {
        clearTimeout(timer);
        this.stop();
        reject(new LinkConnectError(kind, message));
      };
      const timer = setTimeout(() => fail('The demo device did not start in time.'), DEMO_START_TIMEOUT_MS);
      signal?.addEventListener('abort', () => fail('Connecting was cancelled.', 'cancelled'), { once: true });
      worker.onerror = (ev) => {
        ev.preventDefault();
        if (this.open) this.lost(`the demo worker failed: ${ev.message}`);
        else fail(`The demo device could not start: ${ev.message || 'the worker failed to load'}.`);
      };
      worker.onmessage = (ev: MessageEvent<DemoMessage>) => {
        const m = ev.data;
        if (m.type === 'bytes') {
          if (this.open && m.bytes.length > 0) this.events.onChunk(m.bytes);
        } else if (m.type === 'ready') {
          clearTimeout(timer);
          if (signal?.aborted) return;
          this.open = true;
          console.info('[demo] virtual sensor running');
          resolve();
        } else if (this.open) {
          this.lost(m.message);
        } else {
          fail(`The demo device could not start: ${m.message}.`);
        }
      };
      const start: DemoStart = { type: 'start', wasmUrl, settings: this.options, tick_ms: DEMO_TICK_MS };
      worker.postMessage(start);
    });
  }

  async disconnect(): Promise<void> {
    if (!this.open) return;
    this.stop();
    this.events.onClose('closed');
  }

  dispose(): void {
    void this.disconnect();
    this.stop();
  }

  private lost(detail: string): void {
    console.warn(`[demo] ${detail}`);
    this.stop();
    this.events.onClose('error', detail);
  }

  private stop(): void {
    this.open = false;
    this.worker?.terminate();
    this.worker = null;
  }
}
