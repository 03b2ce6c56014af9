// Writes to stdout with backpressure, and exits quietly when the reader goes away (EPIPE),
// e.g. `pitatto decode rec.bin | head`.
import { once } from 'node:events';

let _guarded = false;

function guard(): void {
  if (_guarded) return;
  _guarded = true;
  process.stdout.on('error', (err: NodeJS.ErrnoException) => {
    if (err.code === 'EPIPE') process.exit(0);
    throw err;
  });
}

/** Writes `text` to stdout, waiting for the pipe to drain when it is full. */
export async function writeOut(text: string): Promise<void> {
  guard();
  if (text.length === 0) return;
  if (!process.stdout.write(text)) await once(process.stdout, 'drain');
}
