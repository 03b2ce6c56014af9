// Byte-level pieces of the share-link codec: a growable writer, a bounded reader that never
// reads past its end, LEB128 varints (unsigned and zig-zag, exact up to 2^53 via Number
// arithmetic, not 32-bit bit operations) and CRC-32 (IEEE 802.3, the one zlib and PNG use).

export class ByteWriter {
  private _b = new Uint8Array(256);
  length = 0;

  private room(k: number): void {
    if (this.length + k <= this._b.length) return;
    let size = this._b.length * 2;
    while (size < this.length + k) size *= 2;
    const b = new Uint8Array(size);
    b.set(this._b.subarray(0, this.length));
    this._b = b;
  }

  byte(x: number): void {
    this.room(1);
    this._b[this.length++] = x & 0xff;
  }

  bytes(x: Uint8Array): void {
    this.room(x.length);
    this._b.set(x, this.length);
    this.length += x.length;
  }

  /** Unsigned LEB128; precondition: 0 <= x <= 2^53, an integer. */
  uvar(x: number): void {
    while (x >= 128) {
      this.byte((x % 128) | 128);
      x = Math.floor(x / 128);
    }
    this.byte(x);
  }

  /** Zig-zag then LEB128: 0, -1, 1, -2 … as 0, 1, 2, 3 …; precondition: |x| <= 2^52, an integer. */
  svar(x: number): void {
    this.uvar(x < 0 ? -2 * x - 1 : 2 * x);
  }

  u32le(x: number): void {
    this.byte(x); this.byte(x >>> 8); this.byte(x >>> 16); this.byte(x >>> 24);
  }

  /** The bytes written (a view: copy before writing more). */
  view(): Uint8Array {
    return this._b.subarray(0, this.length);
  }
}

/** Reads from a byte array; `ok` turns false (and reads return 0) on any overrun or overlong varint. */
export class ByteReader {
  pos = 0;
  ok = true;

  constructor(private readonly _b: Uint8Array) {}

  get remaining(): number {
    return this._b.length - this.pos;
  }

  byte(): number {
    if (this.pos >= this._b.length) {
      this.ok = false;
      return 0;
    }
    return this._b[this.pos++]!;
  }

  bytes(n: number): Uint8Array {
    if (n > this.remaining) {
      this.ok = false;
      return new Uint8Array(0);
    }
    const out = this._b.subarray(this.pos, this.pos + n);
    this.pos += n;
    return out;
  }

  /** Unsigned LEB128 of at most 8 bytes (< 2^56 would overflow exactness; 2^53 is the limit kept). */
  uvar(): number {
    let x = 0;
    let scale = 1;
    for (let i = 0; i < 8; i++) {
      const b = this.byte();
      x += (b & 127) * scale;
      if (b < 128) {
        if (x > Number.MAX_SAFE_INTEGER) this.ok = false;
        return this.ok ? x : 0;
      }
      scale *= 128;
    }
    this.ok = false;
    return 0;
  }

  svar(): number {
    const u = this.uvar();
    return u % 2 === 1 ? -(u + 1) / 2 : u / 2;
  }

  u32le(): number {
    return (this.byte() | (this.byte() << 8) | (this.byte() << 16) | (this.byte() << 24)) >>> 0;
  }
}

const _crcTable = new Uint32Array(256);
for (let n = 0; n < 256; n++) {
  let c = n;
  for (let k = 0; k < 8; k++) c = c & 1 ? 0xedb88320 ^ (c >>> 1) : c >>> 1;
  _crcTable[n] = c >>> 0;
}

/** CRC-32 (IEEE, reflected, init and final xor 0xffffffff) of `bytes`, continuing from `crc`. */
export function crc32(bytes: Uint8Array, crc = 0): number {
  let c = ~crc >>> 0;
  for (let i = 0; i < bytes.length; i++) c = _crcTable[(c ^ bytes[i]!) & 0xff]! ^ (c >>> 8);
  return ~c >>> 0;
}
