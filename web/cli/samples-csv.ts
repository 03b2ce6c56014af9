// Reads a recording as CSV (`t,gx,gy,gz[,ax,ay,az]`: s, rad/s, m/s²; a header names the
// columns, extra columns are ignored; gzip is detected by its magic bytes, not the name).
// Every problem is a CliError that names the file, the line and what is wrong.
import { createReadStream } from 'node:fs';
import { open, stat } from 'node:fs/promises';
import { createInterface } from 'node:readline';
import { createGunzip } from 'node:zlib';
import { Readable } from 'node:stream';
import { CliError } from './cli-error.ts';

/** Raw samples as columns; `accel` is null when the file has no accelerometer columns. */
export interface SamplesCsv {
  count: number;
  t: Float64Array;
  /** gx gy gz interleaved, rad/s */
  gyro: Float64Array;
  /** ax ay az interleaved, m/s², or null */
  accel: Float64Array | null;
}

const REQUIRED = ['t', 'gx', 'gy', 'gz'] as const;
const ACCEL = ['ax', 'ay', 'az'] as const;

/** A growable Float64Array: amortised doubling, so reading allocates O(log n) times. */
class Column {
  data = new Float64Array(1 << 14);
  length = 0;

  push(x: number): void {
    if (this.length === this.data.length) {
      const bigger = new Float64Array(this.data.length * 2);
      bigger.set(this.data);
      this.data = bigger;
    }
    this.data[this.length++] = x;
  }

  done(): Float64Array {
    return this.data.slice(0, this.length);
  }
}

async function openText(path: string, command: string): Promise<Readable> {
  let magic = Buffer.alloc(2);
  try {
    const s = await stat(path);
    if (!s.isFile()) throw new CliError(`${command}: '${path}' is not a file`);
    if (s.size === 0) throw new CliError(`${command}: '${path}' is empty (expected a header t,gx,gy,gz[,ax,ay,az])`);
    const fh = await open(path, 'r');
    try {
      magic = (await fh.read(magic, 0, 2, 0)).buffer;
    } finally {
      await fh.close();
    }
  } catch (err) {
    if (err instanceof CliError) throw err;
    throw new CliError(`${command}: cannot read '${path}': no such file`);
  }
  const raw = createReadStream(path);
  // 1f 8b is gzip, whatever the file is called.
  if (magic[0] === 0x1f && magic[1] === 0x8b) {
    const gunzip = createGunzip();
    raw.on('error', (e) => gunzip.destroy(e));
    return raw.pipe(gunzip);
  }
  return raw;
}

/** Reads the whole recording. `command` prefixes the error messages. */
export async function readSamplesCsv(path: string, command: string): Promise<SamplesCsv> {
  const input = await openText(path, command);
  const lines = createInterface({ input, crlfDelay: Infinity });
  const where = (line: number) => `${command}: ${path}:${line}`;
  let header: string[] | null = null;
  let index: number[] = [];
  let hasAccel = false;
  const t = new Column();
  const gyro = new Column();
  const accel = new Column();
  let lineNo = 0;
  try {
    for await (const text of lines) {
      lineNo++;
      if (text.trim() === '') continue;
      const cells = text.split(',');
      if (header === null) {
        header = cells.map((c) => c.trim().toLowerCase());
        const missing = REQUIRED.filter((name) => !header!.includes(name));
        if (missing.length > 0) {
          throw new CliError(`${where(lineNo)}: the header lacks column${missing.length > 1 ? 's' : ''} ${missing.join(', ')} (need t,gx,gy,gz[,ax,ay,az])`);
        }
        const accelFound = ACCEL.filter((name) => header!.includes(name));
        if (accelFound.length !== 0 && accelFound.length !== 3) {
          throw new CliError(`${where(lineNo)}: the header has ${accelFound.join(', ')} but not all of ax, ay, az`);
        }
        hasAccel = accelFound.length === 3;
        index = [...REQUIRED, ...(hasAccel ? ACCEL : [])].map((name) => header!.indexOf(name));
        continue;
      }
      for (let k = 0; k < index.length; k++) {
        const cell = cells[index[k]];
        const name = k < 4 ? REQUIRED[k] : ACCEL[k - 4];
        if (cell === undefined) throw new CliError(`${where(lineNo)}: the row has no '${name}' value (${cells.length} cells, header has ${header.length})`);
        const x = Number(cell);
        if (cell.trim() === '' || !Number.isFinite(x)) {
          throw new CliError(`${where(lineNo)}: '${name}' is ${JSON.stringify(cell.trim())}, not a finite number`);
        }
        if (k === 0) {
          if (t.length > 0) {
            const prev = t.data[t.length - 1];
            if (x === prev) throw new CliError(`${where(lineNo)}: time ${x} s repeats the previous row`);
            if (x < prev) throw new CliError(`${where(lineNo)}: time goes backwards, ${prev} s then ${x} s`);
          }
          t.push(x);
        } else if (k < 4) gyro.push(x);
        else accel.push(x);
      }
    }
  } catch (err) {
    if (err instanceof CliError) throw err;
    throw new CliError(`${command}: cannot read '${path}': ${err instanceof Error ? err.message : String(err)}`, 1);
  }
  if (header === null) throw new CliError(`${command}: '${path}' is empty (expected a header t,gx,gy,gz[,ax,ay,az])`);
  if (t.length === 0) throw new CliError(`${command}: '${path}' has a header but no samples`);
  return { count: t.length, t: t.done(), gyro: gyro.done(), accel: hasAccel ? accel.done() : null };
}
