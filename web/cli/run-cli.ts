// For the CLI's tests: runs `pitatto <args>` as a real process (node + tsx, as `npm run cli`
// does) and collects its exit status and output.
import { spawn, type ChildProcess } from 'node:child_process';
import { dirname, join } from 'node:path';
import { fileURLToPath, pathToFileURL } from 'node:url';

const web = join(dirname(fileURLToPath(import.meta.url)), '..');
const tsx = pathToFileURL(join(web, 'node_modules', 'tsx', 'dist', 'loader.mjs')).href;
const main = join(web, 'cli', 'main.ts');

export interface CliRun {
  code: number | null;
  stdout: string;
  stderr: string;
}

export interface CliRunOptions {
  /** The working directory (relative paths in `args` resolve against it). */
  cwd: string;
  /** Fed on stdin, then closed; without it stdin is empty. */
  stdin?: Uint8Array | string;
  /** Called on every stdout chunk, e.g. to cut the pipe early. */
  onStdout?: (child: ChildProcess) => void;
}

export function runCli(args: readonly string[], o: CliRunOptions): Promise<CliRun> {
  return new Promise((resolve, reject) => {
    const child = spawn(process.execPath, ['--import', tsx, main, ...args], { cwd: o.cwd, stdio: ['pipe', 'pipe', 'pipe'] });
    let stdout = '';
    let stderr = '';
    child.stdout.setEncoding('utf8').on('data', (d: string) => {
      stdout += d;
      o.onStdout?.(child);
    });
    child.stderr.setEncoding('utf8').on('data', (d: string) => (stderr += d));
    child.stdin.on('error', () => {}); // the CLI may exit before reading everything
    child.on('error', reject);
    child.on('close', (code) => resolve({ code, stdout, stderr }));
    child.stdin.end(o.stdin ?? new Uint8Array(0));
  });
}
