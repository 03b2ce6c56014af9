// Loads the WebAssembly build of core-wasm. The only file that imports the generated
// bindings and the generated contract (web/src/gyro/wasm/, written by `node web/tools/build-wasm.mjs`).
/// <reference path="./assets.d.ts" />
import init, {
  initSync,
  contract as coreContract,
  CoreError,
  analyseGait as coreAnalyseGait,
  reconstruct as coreReconstruct,
  reconstructUncertainty as coreReconstructUncertainty,
  registerSeries as coreRegisterSeries,
  relativeAttitude as coreRelativeAttitude,
  StreamDecoder,
  StreamReconstructor,
  type InitOutput,
} from './wasm/pitatto_core.js';

export { coreReconstructUncertainty };
export { StreamDecoder, StreamReconstructor, coreReconstruct, coreRegisterSeries, coreRelativeAttitude, coreAnalyseGait, coreContract };
export { DECODER, STAT_SLOTS, RECON, type StatSlot } from './wasm/contract.ts';

/** What the core refused: the 0-based sample that is wrong (null for an error of the call itself) and the problem. */
export interface CoreProblem {
  index: number | null;
  problem: string;
}

/**
 * The `{ index, problem }` of a value the core threw (freeing its WASM side). Anything else the
 * core cannot have meant as an answer (a trap, a JS error) is rethrown as it is.
 */
export function coreProblem(err: unknown): CoreProblem {
  if (!(err instanceof CoreError)) throw err;
  const problem: CoreProblem = { index: err.index ?? null, problem: err.problem };
  err.free();
  return problem;
}

let _core: InitOutput | null = null;
let _loading: Promise<void> | null = null;

/**
 * Loads and instantiates the core once; later calls return at once (whatever their argument).
 *
 * - Browser, no argument: fetches the .wasm bundled next to this module (a Vite `?url` asset).
 * - `URL` or string: fetched (browser, or Node for `http(s):` URLs).
 * - Bytes or a compiled `WebAssembly.Module`: instantiated directly; Node callers pass the
 *   bytes of `web/src/gyro/wasm/pitatto_core_bg.wasm`.
 *
 * Rejects if the module cannot be fetched or instantiated; a later call may try again.
 */
export async function loadCore(source?: URL | string | BufferSource | WebAssembly.Module): Promise<void> {
  if (_core) return;
  _loading ??= (async () => {
    const input = source ?? (await import('./wasm/pitatto_core_bg.wasm?url')).default;
    const core = await init({ module_or_path: input });
    _core ??= core;
  })();
  try {
    await _loading;
  } catch (err) {
    _loading = null;
    throw err;
  }
}

/** Loads the core synchronously from its bytes (Node, tests, workers); idempotent like {@link loadCore}. */
export function loadCoreSync(bytes: BufferSource): void {
  if (_core) return;
  _core = initSync({ module: bytes });
}

/** True once {@link loadCore} or {@link loadCoreSync} has finished. */
export function coreLoaded(): boolean {
  return _core !== null;
}

/** The core's linear memory, for typed-array views over its buffers. Throws before loading. */
export function coreMemory(): WebAssembly.Memory {
  if (!_core) throw new Error('gyro: the core is not loaded: await loadCore() (or loadCoreSync(bytes)) first');
  return _core.memory;
}
