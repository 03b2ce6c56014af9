// Builds the demo device: the virtual sensor (firmware/core/*.c and the host port's motion,
// sensor and rng models, with firmware/ports/wasm/demo.c exporting init/step) compiled by clang
// for wasm32-wasi against Debian's wasi-libc (for libm), into web/src/gyro/wasm/pitatto_demo.wasm,
// then binaryen's wasm-opt -Oz from web/node_modules. Skips everything when the output is newer
// than every input. Needs: apt-get install -y clang lld wasi-libc libclang-rt-14-dev-wasm32. Progress goes to stderr.
//   node web/tools/build-demo.mjs [--force]
import { spawnSync } from 'node:child_process';
import { existsSync, mkdirSync, readdirSync, rmSync, statSync } from 'node:fs';
import { dirname, join } from 'node:path';
import { fileURLToPath } from 'node:url';

const here = dirname(fileURLToPath(import.meta.url));
const web = join(here, '..');
const firmware = join(web, '..', 'firmware');
const output = join(web, 'src', 'gyro', 'wasm', 'pitatto_demo.wasm');
const wasmOpt = join(web, 'node_modules', '.bin', 'wasm-opt');
const HOST_MODULES = ['motion.c', 'sensor.c', 'rng.c'].map((f) => join(firmware, 'ports', 'host', f));

function log(message) {
  process.stderr.write(`[demo] ${message}\n`);
}

function fail(message) {
  log(`error: ${message}`);
  process.exit(1);
}

function cFiles(dir) {
  return readdirSync(dir).filter((f) => f.endsWith('.c')).map((f) => join(dir, f));
}

function headers(dir) {
  return readdirSync(dir).filter((f) => f.endsWith('.h')).map((f) => join(dir, f));
}

function mtime(path) {
  return existsSync(path) ? statSync(path).mtimeMs : 0;
}

function run(cmd, args, what) {
  const r = spawnSync(cmd, args, { stdio: ['ignore', process.stderr, process.stderr] });
  if (r.error?.code === 'ENOENT') fail(`${what}: '${cmd}' not found (apt-get install -y clang lld wasi-libc libclang-rt-14-dev-wasm32)`);
  if (r.status !== 0) fail(`${what} failed (${cmd} exited ${r.status ?? r.signal})`);
}

function main() {
  const force = process.argv.includes('--force');
  const unknown = process.argv.slice(2).filter((a) => a !== '--force');
  if (unknown.length > 0) fail(`unknown option '${unknown[0]}' (only --force)`);

  const core = join(firmware, 'core');
  const sources = [...cFiles(core), ...HOST_MODULES, join(firmware, 'ports', 'wasm', 'demo.c')];
  const inputs = [...sources, ...headers(core), ...headers(join(firmware, 'ports', 'host')), fileURLToPath(import.meta.url)];
  const inputTime = Math.max(...inputs.map(mtime));
  if (!force && mtime(output) > inputTime) {
    log('virtual sensor (wasm): up to date');
    return;
  }
  if (!existsSync(wasmOpt)) fail(`${wasmOpt} is missing: run 'npm ci' in web/ (binaryen is a dev dependency)`);
  mkdirSync(dirname(output), { recursive: true });

  log('clang --target=wasm32-wasi');
  const raw = `${output}.raw`;
  run('clang', [
    '--target=wasm32-wasi', '-std=c99', '-O2', '-Wall', '-Wextra', '-Werror',
    // a library, not a program: no _start, no WASI imports (nothing here does I/O)
    '-nostartfiles', '-Wl,--no-entry', '-Wl,--strip-all',
    '-o', raw, ...sources, '-lm',
  ], 'clang');
  run(wasmOpt, ['-Oz', raw, '-o', output], 'wasm-opt');
  rmSync(raw);
  log(`virtual sensor (wasm): built (${(statSync(output).size / 1024).toFixed(1)} KB)`);
}

main();
