// Loads the WASM core in Node from the build in web/src/gyro/wasm/.
import { readFileSync } from 'node:fs';
import { fileURLToPath } from 'node:url';
import { loadCoreSync } from '../src/gyro/index.ts';
import { CliError } from './cli-error.ts';

const wasmUrl = new URL('../src/gyro/wasm/pitatto_core_bg.wasm', import.meta.url);

/** Loads the core once; a missing build is a CliError (exit 1) naming the build command. */
export function loadNodeCore(command: string): void {
  let bytes: Uint8Array<ArrayBuffer>;
  try {
    bytes = new Uint8Array(readFileSync(wasmUrl));
  } catch {
    throw new CliError(`${command}: the WASM core is not built (${fileURLToPath(wasmUrl)}): run 'node web/tools/build-wasm.mjs'`, 1);
  }
  loadCoreSync(bytes);
}
