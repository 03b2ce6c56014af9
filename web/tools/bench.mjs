// `npm run bench -- <name> [args]`: the benchmarks. Each prints its figures; none asserts a time.
//   accuracy [DIR]   reconstruction error on the BROAD trials, with plain integration and VQF side by side; then on
//                    recordings unlike BROAD (cut in motion, rests removed, the virtual sensor's long walks)
//   firmware [DIR] [--seconds N]  the AVR firmware in simavr on BROAD: cycles, sizes, accuracy, auto-ranging,
//                    and the Arduino library's example beside the make build
//   core             reconstruction throughput: WASM in Node, native Rust, plain TypeScript
//   web              the page in headless Chromium on the production build: latency, main-thread work, initial JS
//   room             the classroom room server under 10, 40, 100 WebSocket viewers on loopback, and a stalled one
//   gait             gait analysis on the virtual sensor (seeds 1-20, twist 0-15 deg) against its truth; 10-minute speed
//   import           other apps' recordings: one hour imported in Node and in the page (main-thread blocking), a 2 GB stream
//   phone [DIR]      the page's phone source under CDP sensor overrides: a BROAD trial and the virtual walk at 60 and 100 Hz
//   sessions [DIR]   share links on the BROAD trials through cli share/unshare (size, error, QR fit, codec time);
//                    then the page part (bench/sessions-page.ts: recording and link opening) when present
//   soak [--minutes 60]  an hour live: the demo device recording in headless Chromium; heap, DOM nodes,
//                    dropped samples, the stored session and frame work, printed each minute
import { spawnSync } from 'node:child_process';
import { existsSync, mkdtempSync, rmSync } from 'node:fs';
import { homedir, tmpdir } from 'node:os';
import { join, resolve } from 'node:path';
import { pathToFileURL } from 'node:url';
import { root, web, ensureNpm, ensureRust, buildWasm, buildFirmwareHost, SetupError } from './setup.mjs';

/** Where BROAD is looked for when no folder is given: beside the checkout, as on the team's machines. */
const DEFAULT_BROAD = resolve(root, '..', 'shared', 'data', 'broad');
const VQF_VENV = join(homedir(), '.cache', 'pitatto', 'vqf-venv');
const VQF_PACKAGES = ['vqf==2.1.2', 'numpy'];

function say(message) {
  process.stderr.write(`[bench] ${message}\n`);
}

function runOrFail(cmd, args, what, opts = {}) {
  const r = spawnSync(cmd, args, { stdio: ['ignore', 'inherit', 'inherit'], ...opts });
  if (r.error?.code === 'ENOENT') throw new SetupError(`${what}: '${cmd}' is not installed`);
  if (r.status !== 0) throw new SetupError(`${what} failed (exit ${r.status})`);
}

/** VQF from PyPI, in a venv of its own so nothing touches the system Python. */
function ensureVqf() {
  const python = join(VQF_VENV, 'bin', 'python');
  const probe = spawnSync(python, ['-c', 'import vqf, numpy'], { stdio: 'ignore' });
  if (probe.status === 0) {
    say(`VQF venv: present (${VQF_VENV})`);
    return python;
  }
  say(`VQF venv: creating ${VQF_VENV} with ${VQF_PACKAGES.join(', ')}`);
  runOrFail('python3', ['-m', 'venv', VQF_VENV], 'python3 -m venv');
  runOrFail(join(VQF_VENV, 'bin', 'pip'), ['install', '--quiet', ...VQF_PACKAGES], 'pip install vqf');
  return python;
}

function accuracy(args) {
  const dir = args.find((a) => !a.startsWith('-')) ?? (existsSync(DEFAULT_BROAD) ? DEFAULT_BROAD : null);
  if (!dir) {
    throw new SetupError(
      'name the folder of BROAD trials: npm run bench -- accuracy DIR. BROAD is the Berlin Robust Orientation ' +
        'Estimation Assessment Dataset (Laidig et al., Data 2021, CC BY 4.0), from the dlaidig/broad repository; ' +
        'convert each trial to CSV with columns t,gx,gy,gz,ax,ay,az,qw,qx,qy,qz,moving (see README.md).',
    );
  }
  if (!existsSync(dir)) throw new SetupError(`no such folder: ${dir}`);
  ensureRust();
  buildFirmwareHost();
  const python = ensureVqf();
  const out = mkdtempSync(join(tmpdir(), 'pitatto-vqf-'));
  const derived = join(out, 'derived');
  const sim = join(root, 'firmware', 'build', 'pitatto-sim');
  const cargo = (extra, what) =>
    runOrFail('cargo', ['run', '--quiet', '--release', '--example', 'accuracy', '--', dir, '--sim', sim, ...extra], what, {
      cwd: join(root, 'core-wasm'),
    });
  try {
    say('recordings unlike BROAD: cut in motion, rests removed, long walks, waves (issue 17)');
    cargo(['--write-derived', derived], 'the derived recordings');
    say(`VQF online and offline on ${dir} and on the derived recordings`);
    runOrFail(python, [join(web, 'bench', 'vqf_baseline.py'), dir, out], 'the VQF baseline');
    runOrFail(python, [join(web, 'bench', 'vqf_baseline.py'), derived, out], 'the VQF baseline (derived)');
    say('reconstruction, every mode (cargo run --release --example accuracy)');
    cargo(['--vqf', out], 'the accuracy bench');
  } finally {
    rmSync(out, { recursive: true, force: true });
  }
}

function core(args) {
  ensureNpm();
  ensureRust();
  buildWasm();
  const tsx = pathToFileURL(join(web, 'node_modules', 'tsx', 'dist', 'loader.mjs')).href;
  runOrFail('node', ['--import', tsx, join(web, 'bench', 'core.ts'), ...args], 'the core bench', { cwd: web });
}

function webBench(args) {
  ensureNpm();
  buildWasm();
  // the share link of the start-up measure is the virtual sensor's walk
  buildFirmwareHost();
  runOrFail('node', [join(web, 'node_modules', 'vite', 'bin', 'vite.js'), 'build', '--logLevel', 'warn'], 'vite build', { cwd: web });
  const tsx = pathToFileURL(join(web, 'node_modules', 'tsx', 'dist', 'loader.mjs')).href;
  runOrFail('node', ['--import', tsx, join(web, 'bench', 'web.ts'), ...args], 'the web bench', { cwd: web });
}

function firmware(args) {
  const dir = args.find((a, k) => !a.startsWith('-') && args[k - 1] !== '--seconds') ?? (existsSync(DEFAULT_BROAD) ? DEFAULT_BROAD : null);
  if (!dir) throw new SetupError('name the folder of BROAD trials: npm run bench -- firmware DIR (see README.md for where to get BROAD)');
  if (!existsSync(dir)) throw new SetupError(`no such folder: ${dir}`);
  // --seconds N: only the first N s of each trial (the full set takes long on a shared machine)
  const i = args.indexOf('--seconds');
  const extra = i >= 0 && args[i + 1] ? [`BENCH_ARGS=--seconds ${Number(args[i + 1])}`] : [];
  runOrFail('make', ['-s', '-C', join(root, 'firmware'), 'bench-avr', `BROAD=${resolve(dir)}`, ...extra], 'the firmware bench');
}

function gait(args) {
  ensureNpm();
  ensureRust();
  buildWasm();
  buildFirmwareHost();
  const tsx = pathToFileURL(join(web, 'node_modules', 'tsx', 'dist', 'loader.mjs')).href;
  runOrFail('node', ['--import', tsx, join(web, 'bench', 'gait.ts'), ...args], 'the gait bench', { cwd: web });
}

/** Node part (bench/sessions.ts, H6a), then the browser part (bench/sessions-page.ts) if it exists. */
function sessions(args) {
  const dir = args.find((a) => !a.startsWith('-')) ?? (existsSync(DEFAULT_BROAD) ? DEFAULT_BROAD : null);
  if (!dir) throw new SetupError('name the folder of BROAD trials: npm run bench -- sessions DIR (see README.md for where to get BROAD)');
  if (!existsSync(dir)) throw new SetupError(`no such folder: ${dir}`);
  ensureNpm();
  buildWasm();
  const tsx = pathToFileURL(join(web, 'node_modules', 'tsx', 'dist', 'loader.mjs')).href;
  runOrFail('node', ['--import', tsx, join(web, 'bench', 'sessions.ts'), resolve(dir)], 'the sessions bench (share links)', { cwd: web });
  const page = join(web, 'bench', 'sessions-page.ts');
  if (existsSync(page)) runOrFail('node', ['--import', tsx, page, ...args.filter((a) => a !== dir)], 'the sessions bench (page)', { cwd: web });
}

function room(args) {
  ensureNpm();
  buildWasm();
  runOrFail('make', ['-s', '-C', join(root, 'firmware'), 'sim'], 'the virtual sensor build');
  if (!existsSync(join(web, 'dist', 'index.html'))) {
    runOrFail('node', [join(web, 'node_modules', 'vite', 'bin', 'vite.js'), 'build', '--logLevel', 'warn'], 'vite build', { cwd: web });
  }
  const tsx = pathToFileURL(join(web, 'node_modules', 'tsx', 'dist', 'loader.mjs')).href;
  runOrFail('node', ['--import', tsx, join(web, 'bench', 'room.ts'), ...args], 'the room bench', { cwd: web });
}

/** Importing other apps' recordings (bench/import.ts): one hour in Node and in the page, and a 2 GB stream. */
function importBench(args) {
  ensureNpm();
  buildWasm();
  const tsx = pathToFileURL(join(web, 'node_modules', 'tsx', 'dist', 'loader.mjs')).href;
  runOrFail('node', ['--expose-gc', '--import', tsx, join(web, 'bench', 'import.ts'), ...args], 'the import bench', { cwd: web });
}

/** bench/soak.ts builds web/dist itself (unless --no-build). */
function soak(args) {
  ensureNpm();
  buildWasm();
  const tsx = pathToFileURL(join(web, 'node_modules', 'tsx', 'dist', 'loader.mjs')).href;
  runOrFail('node', ['--import', tsx, join(web, 'bench', 'soak.ts'), ...args], 'the soak bench', { cwd: web });
}

/** The page's phone source under CDP sensor overrides (bench/phone.ts): a BROAD trial and the virtual walk at 60 and 100 Hz. */
function phone(args) {
  ensureNpm();
  buildWasm();
  runOrFail('make', ['-s', '-C', join(root, 'firmware'), 'sim'], 'the virtual sensor build');
  // the first argument that is not an option or an option's value
  const dir = args.find((a, i) => !a.startsWith('-') && !(args[i - 1] ?? '').startsWith('--')) ?? DEFAULT_BROAD;
  if (!existsSync(dir)) throw new SetupError(`no BROAD trial at ${dir}: npm run bench -- phone DIR_OR_FILE (see README.md for where to get BROAD)`);
  const tsx = pathToFileURL(join(web, 'node_modules', 'tsx', 'dist', 'loader.mjs')).href;
  runOrFail('node', ['--import', tsx, join(web, 'bench', 'phone.ts'), resolve(dir), ...args.filter((a) => a !== dir)], 'the phone bench', { cwd: web });
}

const benches = { accuracy, core, web: webBench, firmware, room, gait, sessions, import: importBench, soak, phone };

const [name, ...args] = process.argv.slice(2);
if (!name || !Object.hasOwn(benches, name)) {
  process.stderr.write(
    `pitatto: bench: ${name ? `unknown benchmark '${name}'` : 'name a benchmark'} (known: ${Object.keys(benches).join(', ')})\n`,
  );
  process.exit(2);
}
try {
  benches[name](args);
} catch (err) {
  if (!(err instanceof SetupError)) throw err;
  process.stderr.write(`pitatto: bench ${name}: ${err.message}\n`);
  process.exit(1);
}
