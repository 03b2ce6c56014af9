// `pitatto unshare LINK [--out FILE.csv]`: the motion in a share link as t,qw,qx,qy,qz, through
// the same codec as the page (src/gyro/session/share-link.ts).
import { createWriteStream } from 'node:fs';
import { once } from 'node:events';
import { decodeShareFragment, ShareLinkError } from '../src/gyro/index.ts';
import { CliError } from './cli-error.ts';
import { writeOut } from './output.ts';

export const summary = 'write the motion in a share link as CSV (t,qw,qx,qy,qz)';

export const usage = `usage: pitatto unshare LINK [--out FILE.csv]

Decodes a link made by the page or by 'pitatto share' (the whole URL, its #share=… fragment,
or '-' to read it from stdin) and writes one row per sample:
  t,qw,qx,qy,qz
t in s (device time, to the microsecond); the quaternion (Hamilton, w >= 0) maps sensor to frame.
A damaged or cut link is an error (exit 1), never made-up motion.

options:
  --out FILE    write the CSV to FILE instead of stdout
  -h, --help    show this help
`;

async function readStdin(): Promise<string> {
  let text = '';
  process.stdin.setEncoding('utf8');
  for await (const chunk of process.stdin) {
    text += chunk as string;
    if (text.length > 16 * 1024 * 1024) throw new CliError('unshare: stdin holds more than 16 MB: that is not a share link', 1);
  }
  return text;
}

/** Runs `unshare`; returns the exit status. */
export async function main(args: string[]): Promise<number> {
  let link: string | null = null;
  let out: string | null = null;
  for (let i = 0; i < args.length; i++) {
    const arg = args[i]!;
    if (arg === '-h' || arg === '--help') {
      await writeOut(usage);
      return 0;
    }
    if (arg === '--out' || arg.startsWith('--out=')) {
      const v = arg === '--out' ? args[++i] : arg.slice(6);
      if (v === undefined || v === '') throw new CliError('unshare: --out needs a value');
      out = v;
    } else if (arg.startsWith('--')) {
      throw new CliError(`unshare: unknown option '${arg}' (see pitatto unshare --help)`);
    } else if (link !== null) {
      throw new CliError('unshare: give one LINK (quote it: a shell reads & and # specially)');
    } else link = arg;
  }
  if (link === null) throw new CliError('unshare: LINK is required (see pitatto unshare --help)');
  if (link === '-') link = await readStdin();

  let clip;
  try {
    clip = await decodeShareFragment(link);
  } catch (err) {
    if (err instanceof ShareLinkError) throw new CliError(`unshare: ${err.message}`, 1);
    throw err;
  }
  const n = clip.t_s.length;
  const rows: string[] = ['t,qw,qx,qy,qz'];
  for (let i = 0; i < n; i++) {
    const q = clip.quat;
    rows.push(`${clip.t_s[i]!.toFixed(6)},${q[4 * i]!.toFixed(9)},${q[4 * i + 1]!.toFixed(9)},${q[4 * i + 2]!.toFixed(9)},${q[4 * i + 3]!.toFixed(9)}`);
  }
  const text = `${rows.join('\n')}\n`;
  if (out === null) {
    await writeOut(text);
  } else {
    const file = createWriteStream(out);
    try {
      await Promise.race([new Promise<never>((_, reject) => file.on('error', reject)), (async () => {
        file.end(text);
        await once(file, 'finish');
      })()]);
    } catch (err) {
      throw new CliError(`unshare: cannot write '${out}': ${(err as Error).message}`, 1);
    }
    process.stderr.write(`unshare: ${n} samples of '${clip.name}' written to ${out}\n`);
  }
  return 0;
}
