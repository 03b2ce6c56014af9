// Builds core-wasm to WebAssembly for the gyro library: cargo (wasm32, release), then
// wasm-bindgen --target web into web/src/gyro/wasm/, then binaryen's wasm-opt -Oz from
// web/node_modules (never a system wasm-opt: Debian's binaryen 108 corrupts this output).
// Skips everything when the outputs are newer than every input. Progress goes to stderr.
//   node web/tools/build-wasm.mjs [--force]
import { spawnSync } from 'node:child_process';
import { existsSync, readdirSync, renameSync, statSync } from 'node:fs';
import { homedir } from 'node:os';
import { dirname, join } from 'node:path';
import { fileURLToPath } from 'node:url';

const WASM_BINDGEN_VERSION = '0.2.130'; // must equal the crate's pinned `wasm-bindgen = "=…"`

const here = dirname(fileURLToPath(import.meta.url));
const web = join(here, '..');
const crate = join(web, '..', 'core-wasm');
const outDir = join(web, 'src', 'gyro', 'wasm');
const cargoWasm = join(crate, 'target', 'wasm32-unknown-unknown', 'release', 'pitatto_core.wasm');
const outputs = ['pitatto_core.js', 'pitatto_core.d.ts', 'pitatto_core_bg.wasm'].map((f) => join(outDir, f));
const wasmOpt = join(web, 'node_modules', '.bin', 'wasm-opt');
// The features rustc enables by default for wasm32-unknown-unknown; wasm-opt must accept them.
const WASM_FEATURES = ['--enable-bulk-memory', '--enable-mutable-globals', '--enable-nontrapping-float-to-int',
  '--enable-sign-ext', '--enable-reference-types', '--enable-multivalue'];

function log(message) {
  process.stderr.write(`[wasm] ${message}\n`);
}

function fail(message) {
  log(`error: ${message}`);
  process.exit(1);
}

/** Newest modification time of a file or of every file under a directory. */
function newest(path) {
  if (!existsSync(path)) return 0;
  const st = statSync(path);
  if (!st.isDirectory()) return st.mtimeMs;
  let t = 0;
  for (const entry of readdirSync(path)) t = Math.max(t, newest(join(path, entry)));
  return t;
}

function oldestOutput() {
  let t = Infinity;
  for (const f of outputs) t = Math.min(t, existsSync(f) ? statSync(f).mtimeMs : 0);
  return t;
}

/** Runs a tool with its output on stderr; exits with a message naming it if it fails. */
function run(cmd, args, what, opts = {}) {
  const r = spawnSync(cmd, args, { stdio: ['ignore', process.stderr, process.stderr], ...opts });
  if (r.error?.code === 'ENOENT') fail(`${what}: '${cmd}' not found`);
  if (r.status !== 0) fail(`${what} failed (${cmd} exited ${r.status ?? r.signal})`);
}

function capture(cmd, args) {
  const r = spawnSync(cmd, args, { encoding: 'utf8' });
  return r.status === 0 ? r.stdout.trim() : null;
}

/** wasm-bindgen from PATH, else from ~/.cargo/bin; must be the pinned version. */
function findWasmBindgen() {
  for (const cmd of ['wasm-bindgen', join(homedir(), '.cargo', 'bin', 'wasm-bindgen')]) {
    const v = capture(cmd, ['--version']);
    if (v === `wasm-bindgen ${WASM_BINDGEN_VERSION}`) return cmd;
    if (v) log(`${cmd} is '${v}', not ${WASM_BINDGEN_VERSION}`);
  }
  return fail(`wasm-bindgen ${WASM_BINDGEN_VERSION} is missing: run 'cargo install wasm-bindgen-cli --version ${WASM_BINDGEN_VERSION}' (or node web/tools/setup.mjs via npm start)`);
}

function main() {
  const force = process.argv.includes('--force');
  const unknown = process.argv.slice(2).filter((a) => a !== '--force');
  if (unknown.length > 0) fail(`unknown option '${unknown[0]}' (only --force)`);

  const inputs = [join(crate, 'src'), join(crate, 'Cargo.toml'), join(crate, 'Cargo.lock'), fileURLToPath(import.meta.url)];
  const inputTime = Math.max(...inputs.map(newest));
  if (!force && oldestOutput() > inputTime) {
    log('core-wasm: up to date');
    return;
  }

  if (!capture('cargo', ['--version'])) fail("cargo is missing: install Rust with rustup, then 'rustup target add wasm32-unknown-unknown'");
  const targets = capture('rustup', ['target', 'list', '--installed']);
  if (targets !== null && !targets.split('\n').includes('wasm32-unknown-unknown')) {
    fail("the wasm32-unknown-unknown target is missing: run 'rustup target add wasm32-unknown-unknown'");
  }
  const wasmBindgen = findWasmBindgen();
  if (!existsSync(wasmOpt)) fail(`${wasmOpt} is missing: run 'npm ci' in web/ (binaryen is a dev dependency)`);

  log('cargo build --release --target wasm32-unknown-unknown');
  run('cargo', ['build', '--release', '--target', 'wasm32-unknown-unknown', '--quiet'], 'cargo build', { cwd: crate });

  log(`wasm-bindgen --target web -> ${outDir}`);
  run(wasmBindgen, ['--target', 'web', '--out-dir', outDir, '--out-name', 'pitatto_core', cargoWasm], 'wasm-bindgen');

  const bg = join(outDir, 'pitatto_core_bg.wasm');
  const before = statSync(bg).size;
  log('wasm-opt -Oz (binaryen from web/node_modules)');
  run(wasmOpt, ['-Oz', ...WASM_FEATURES, bg, '-o', `${bg}.opt`], 'wasm-opt');
  renameSync(`${bg}.opt`, bg);
  log(`core-wasm: built (${(before / 1024).toFixed(1)} KB -> ${(statSync(bg).size / 1024).toFixed(1)} KB after wasm-opt)`);
}

main();
