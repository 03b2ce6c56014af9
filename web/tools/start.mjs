// `npm start`: installs what is missing, builds core-wasm and the firmware's host programs,
// then serves the page on http://localhost:5173.
//   npm start -- --prod   serve the production build (web/dist) instead of the dev server
//   npm start -- --host   also listen on the LAN, for a phone or tablet on the same Wi-Fi
import { spawn } from 'node:child_process';
import { join } from 'node:path';
import { web, setupForStart, SetupError, run } from './setup.mjs';

const PORT = 5173;
const args = process.argv.slice(2);
const unknown = args.filter((a) => a !== '--prod' && a !== '--host');
if (unknown.length > 0) {
  process.stderr.write(`pitatto: start: unknown option '${unknown[0]}' (use --prod or --host)\n`);
  process.exit(2);
}

try {
  setupForStart();
} catch (err) {
  if (!(err instanceof SetupError)) throw err;
  process.stderr.write(`pitatto: setup: ${err.message}\n`);
  process.exit(1);
}

const vite = join(web, 'node_modules', '.bin', 'vite');
const prod = args.includes('--prod');
if (prod && run(vite, ['build'], { cwd: web }).status !== 0) {
  process.stderr.write('pitatto: start: the production build failed (see above)\n');
  process.exit(1);
}
const viteArgs = [...(prod ? ['preview'] : []), '--port', String(PORT), '--strictPort', ...(args.includes('--host') ? ['--host'] : [])];
process.stdout.write(`\nPitatto is at http://localhost:${PORT}/  (Ctrl+C stops it)\n\n`);
const child = spawn(vite, viteArgs, { cwd: web, stdio: 'inherit' });
child.on('exit', (code, signal) => process.exit(signal ? 0 : code ?? 0));
for (const sig of ['SIGINT', 'SIGTERM']) process.on(sig, () => child.kill(sig));
