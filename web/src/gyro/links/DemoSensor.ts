// The virtual sensor compiled to WebAssembly (firmware/ports/wasm/demo.c, built by
// web/tools/build-demo.mjs): the host port's motion and sensor models run through the real
// firmware core, and each step returns protocol v1 bytes. Runs in a worker (DemoLink) or in Node.

/** Motion scenarios, as firmware/ports/host/motion.h numbers them. */
export const DEMO_SCENARIOS = { standstill: 0, 'walk-normal': 1, 'walk-twist': 2 } as const;
export type DemoScenario = keyof typeof DEMO_SCENARIOS;

/** The demo device's sample rate, Hz (DEMO_RATE_HZ in demo.c). */
export const DEMO_RATE_HZ = 100;

export interface DemoSettings {
  /** Default 'walk-twist'. */
  scenario?: DemoScenario;
  /** Stride variability, sensor bias and noise; default 1 (each pass of the looped walk adds 1). */
  seed?: number;
  /** walk-twist: twist at heel strike in the first bout, deg; default 10. */
  twist_deg?: number;
}

interface DemoExports {
  memory: WebAssembly.Memory;
  demo_init(scenario: number, seed: number, twist_mdeg: number): number;
  demo_step(n: number): number;
  demo_buffer(): number;
  demo_buffer_size(): number;
  demo_step_max(): number;
  demo_time_us(): number;
}

export class DemoSensor {
  private readonly x: DemoExports;
  private readonly stepMax: number;
  private bootBytes: Uint8Array | null = null;

  /** Instantiates the module (it imports nothing) and boots the device. Throws on bad settings. */
  constructor(module: WebAssembly.Module, settings: DemoSettings = {}) {
    const instance = new WebAssembly.Instance(module, {});
    this.x = instance.exports as unknown as DemoExports;
    this.stepMax = this.x.demo_step_max();
    const scenario = DEMO_SCENARIOS[settings.scenario ?? 'walk-twist'];
    const n = this.x.demo_init(scenario ?? -1, (settings.seed ?? 1) >>> 0, Math.round((settings.twist_deg ?? 10) * 1000));
    if (n < 0) throw new Error('[demo] the virtual sensor rejected its settings');
    this.bootBytes = this.view(n).slice();
  }

  /** The boot bytes (a lone 00, the info frame, the boot event), once; then an empty array. */
  takeBoot(): Uint8Array {
    const b = this.bootBytes ?? new Uint8Array(0);
    this.bootBytes = null;
    return b;
  }

  /** Device time of the next sample, s. */
  get time_s(): number {
    return this.x.demo_time_us() / 1e6;
  }

  /**
   * The bytes of the next `samples` samples (and the info frames that fall due), as a fresh
   * array the caller owns (a worker transfers it).
   */
  step(samples: number): Uint8Array {
    const parts: Uint8Array[] = [];
    let total = 0;
    for (let left = Math.max(0, Math.floor(samples)); left > 0; ) {
      const n = Math.min(left, this.stepMax);
      const len = this.x.demo_step(n);
      if (len < 0) throw new Error('[demo] demo_step failed');
      parts.push(this.view(len).slice());
      total += len;
      left -= n;
    }
    if (parts.length === 1) return parts[0];
    const out = new Uint8Array(total);
    let at = 0;
    for (const p of parts) {
      out.set(p, at);
      at += p.length;
    }
    return out;
  }

  private view(len: number): Uint8Array {
    return new Uint8Array(this.x.memory.buffer, this.x.demo_buffer(), len);
  }
}
