// Share links on real motion, through the real CLI: for the sim walk and every BROAD trial (CSVs with the
// truth quaternions qw,qx,qy,qz), the first 60 s that have truth, resampled to 100 Hz, go
// through `pitatto share` and `pitatto unshare` as processes; the table prints the link length
// and the largest attitude error against the same resampled truth, beside the targets
// (<= 16 KB of link text, <= 0.05 deg). Then the 10 s QR fit (qrcode-generator, byte mode, level
// L: the smallest version that holds the whole link) and the codec's encode/decode time in
// process. Prints; asserts nothing.
//   (in web/) node --import tsx bench/sessions.ts [BROAD_DIR]
import { spawnSync } from 'node:child_process';
import { existsSync, mkdtempSync, readdirSync, readFileSync, rmSync, writeFileSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { basename, dirname, join, resolve } from 'node:path';
import { fileURLToPath, pathToFileURL } from 'node:url';
import qrcode from 'qrcode-generator';
import { decodeShareFragment, encodeShareFragment, quatAngle, resampleQuat, SHARE_RATE_HZ } from '../src/gyro/index.ts';
import { readSamplesCsv } from '../cli/samples-csv.ts';
import { DEFAULT_BASE } from '../cli/share.ts';

const here = dirname(fileURLToPath(import.meta.url));
const web = resolve(here, '..');
const tsx = pathToFileURL(join(web, 'node_modules', 'tsx', 'dist', 'loader.mjs')).href;
const cliMain = join(web, 'cli', 'main.ts');
const TARGET_CHARS = 16 * 1024;
const TARGET_DEG = 0.05;
const QR_BYTES_40L = 2953;

const dir = resolve(process.argv[2] ?? join(web, '..', '..', 'shared', 'data', 'broad'));
const scratch = mkdtempSync(join(tmpdir(), 'pitatto-bench-sessions-'));
// the virtual sensor's walk (truth quaternions) first, then every BROAD trial
const simPath = join(scratch, 'sim_walk-twist.csv');
{
  spawnSync('make', ['-s', '-C', join(web, '..', 'firmware'), 'sim']);
  const r = spawnSync(join(web, '..', 'firmware', 'build', 'pitatto-sim'), ['--scenario', 'walk-twist', '--seconds', '60', '--format', 'csv'], { maxBuffer: 1 << 28 });
  if (r.status === 0) writeFileSync(simPath, r.stdout);
}
const trials = [...(existsSync(simPath) ? [simPath] : []), ...readdirSync(dir).filter((f) => /\.csv(\.gz)?$/.test(f)).sort().map((f) => join(dir, f))];

function cli(args: string[]): string {
  const r = spawnSync(process.execPath, ['--import', tsx, cliMain, ...args], { encoding: 'utf8', maxBuffer: 1 << 26 });
  if (r.status !== 0) throw new Error(`pitatto ${args[0]} failed (exit ${r.status}): ${r.stderr.trim()}`);
  return r.stdout;
}

/** The smallest QR version (1..40) that holds `text` in byte mode at level L, or null. */
function qrVersion(text: string): number | null {
  try {
    const qr = qrcode(0, 'L');
    qr.addData(text, 'Byte');
    qr.make();
    return (qr.getModuleCount() - 17) / 4;
  } catch {
    return null;
  }
}

const pad = (s: string | number, n: number) => String(s).padStart(n);
const median = (xs: number[]) => [...xs].sort((a, b) => a - b)[xs.length >> 1]!;

interface Row { trial: string; samples: number; chars: number; errDeg: number; qr: number | null; qrChars: number; encMs: number; decMs: number }
const rows: Row[] = [];
try {
  process.stderr.write(`[bench] sessions: the sim walk and the trials in ${dir}, through pitatto share / unshare\n`);
  for (const path of trials) {
    const f = basename(path);
    const csv = await readSamplesCsv(path, 'bench', { quat: true });
    if (csv.quat === null) {
      process.stderr.write(`[bench] ${f}: no qw,qx,qy,qz columns: skipped\n`);
      continue;
    }
    const q = csv.quat;
    let first = 0;
    while (first < csv.count && q[4 * first] !== q[4 * first]) first++;
    const from = csv.t[first]!, to = from + 60;
    // the truth, as the CLI sees it: rows with a quaternion in [from, to], resampled
    const keep: number[] = [];
    for (let k = first; k < csv.count && csv.t[k]! <= to; k++) if (q[4 * k] === q[4 * k]) keep.push(k);
    const truth = resampleQuat(Float64Array.from(keep, (k) => csv.t[k]!), Float64Array.from(keep.flatMap((k) => Array.from(q.subarray(4 * k, 4 * k + 4)))), SHARE_RATE_HZ);

    const link = cli(['share', '--in', path, '--from', String(from), '--to', String(to)]).trim();
    const out = join(scratch, `${basename(f)}.back.csv`);
    cli(['unshare', link, '--out', out]);
    const lines = readFileSync(out, 'utf8').trim().split('\n').slice(1);
    let err = 0;
    if (lines.length !== truth.t_s.length) err = Infinity;
    else lines.forEach((l, i) => (err = Math.max(err, quatAngle(truth.quat, 4 * i, l.split(',').slice(1).map(Number), 0))));
    const fragment = link.slice(link.indexOf('#share=') + 7);

    // the 10 s clip as a whole link, and the codec's time in process
    const ten = resampleQuat(truth.t_s.subarray(0, 1001), truth.quat.subarray(0, 4 * 1001), SHARE_RATE_HZ);
    const tenLink = `${DEFAULT_BASE}#share=${await encodeShareFragment({ name: basename(f).replace(/\.csv(\.gz)?$/, ''), t_s: ten.t_s, quat: ten.quat })}`;
    const enc: number[] = [], dec: number[] = [];
    const clip = { name: f, t_s: truth.t_s, quat: truth.quat };
    for (let r = 0; r < 5; r++) {
      const t0 = performance.now();
      const frag = await encodeShareFragment(clip);
      const t1 = performance.now();
      await decodeShareFragment(frag);
      enc.push(t1 - t0);
      dec.push(performance.now() - t1);
    }
    rows.push({ trial: f.replace(/\.csv(\.gz)?$/, ''), samples: lines.length, chars: fragment.length, errDeg: (err * 180) / Math.PI, qr: qrVersion(tenLink), qrChars: tenLink.length, encMs: median(enc), decMs: median(dec) });
    const r = rows[rows.length - 1]!;
    process.stderr.write(`[bench] ${r.trial}: ${r.chars} chars, ${r.errDeg.toFixed(4)} deg\n`);
  }
} finally {
  rmSync(scratch, { recursive: true, force: true });
}

const w = Math.max(5, ...rows.map((r) => r.trial.length));
console.log(`\nShare links: first 60 s of the sim walk and of each BROAD trial, resampled to ${SHARE_RATE_HZ} Hz, through pitatto share | pitatto unshare`);
console.log(`targets: link text <= ${TARGET_CHARS} chars (16 KB), max error <= ${TARGET_DEG} deg; a 10 s clip fits one QR code (byte mode, L: version <= 40, ${QR_BYTES_40L} bytes)\n`);
console.log(`${'trial'.padEnd(w)}  samples  link chars   max err deg  ok   10 s link chars  QR version   encode ms  decode ms`);
for (const r of rows) {
  const ok = r.chars <= TARGET_CHARS && r.errDeg <= TARGET_DEG;
  console.log(`${r.trial.padEnd(w)}  ${pad(r.samples, 7)}  ${pad(r.chars, 10)}   ${pad(r.errDeg.toFixed(4), 11)}  ${ok ? 'yes' : 'NO '}  ${pad(r.qrChars, 15)}  ${pad(r.qr === null ? 'none' : r.qr, 10)}   ${pad(r.encMs.toFixed(1), 9)}  ${pad(r.decMs.toFixed(1), 9)}`);
}
const all = rows.length > 0 && rows.every((r) => r.chars <= TARGET_CHARS && r.errDeg <= TARGET_DEG);
const allQr = rows.every((r) => r.qr !== null);
console.log(`\nlink chars: max ${Math.max(...rows.map((r) => r.chars))}, median ${median(rows.map((r) => r.chars))}; max error ${Math.max(...rows.map((r) => r.errDeg)).toFixed(4)} deg`);
console.log(`every trial within the targets: ${all ? 'yes' : 'NO'} (${rows.length} clips); every 10 s clip fits one QR code: ${allQr ? 'yes' : 'NO'}`);
