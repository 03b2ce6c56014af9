// Base64 (RFC 4648 section 4) and base64url (section 5, no padding) over Uint8Array, without the
// DOM's btoa/atob or Node's Buffer. Decoding is strict: any other character, or a length no
// encoder makes, is null (the callers turn that into their own clear error).

const STD = 'ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/';
const URL_SAFE = 'ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789-_';
const _enc = { std: Uint8Array.from(STD, (c) => c.charCodeAt(0)), url: Uint8Array.from(URL_SAFE, (c) => c.charCodeAt(0)) };
const _dec = { std: new Int16Array(128).fill(-1), url: new Int16Array(128).fill(-1) };
for (let i = 0; i < 64; i++) {
  _dec.std[STD.charCodeAt(i)] = i;
  _dec.url[URL_SAFE.charCodeAt(i)] = i;
}
const _ascii = new TextDecoder();

/** Base64 of `bytes`; `url`: the URL alphabet without padding, else the standard one padded. */
export function base64Encode(bytes: Uint8Array, url = false): string {
  const abc = url ? _enc.url : _enc.std;
  const n = bytes.length;
  const full = Math.floor(n / 3) * 3;
  const rest = n - full;
  const out = new Uint8Array(Math.floor(n / 3) * 4 + (rest === 0 ? 0 : url ? rest + 1 : 4));
  let o = 0;
  for (let i = 0; i < full; i += 3) {
    const v = (bytes[i]! << 16) | (bytes[i + 1]! << 8) | bytes[i + 2]!;
    out[o++] = abc[v >> 18]!; out[o++] = abc[(v >> 12) & 63]!; out[o++] = abc[(v >> 6) & 63]!; out[o++] = abc[v & 63]!;
  }
  if (rest > 0) {
    const v = (bytes[full]! << 16) | (rest === 2 ? bytes[full + 1]! << 8 : 0);
    out[o++] = abc[v >> 18]!; out[o++] = abc[(v >> 12) & 63]!;
    if (rest === 2) out[o++] = abc[(v >> 6) & 63]!;
    else if (!url) out[o++] = 61; // '='
    if (!url) out[o++] = 61;
  }
  return _ascii.decode(out);
}

/** The bytes of base64 `text` (see base64Encode for `url`), or null if it is not canonical base64. */
export function base64Decode(text: string, url = false): Uint8Array | null {
  const table = url ? _dec.url : _dec.std;
  let len = text.length;
  if (!url) {
    if (len % 4 !== 0) return null;
    if (len > 0 && text.charCodeAt(len - 1) === 61) len--;
    if (len > 0 && text.charCodeAt(len - 1) === 61) len--;
  }
  if (len % 4 === 1) return null;
  const out = new Uint8Array(Math.floor((len * 3) / 4));
  let o = 0;
  let acc = 0;
  let bits = 0;
  for (let i = 0; i < len; i++) {
    const c = text.charCodeAt(i);
    const v = c < 128 ? table[c]! : -1;
    if (v < 0) return null;
    acc = ((acc << 6) | v) & 0xffffff;
    bits += 6;
    if (bits >= 8) {
      bits -= 8;
      out[o++] = (acc >> bits) & 0xff;
    }
  }
  if ((acc & ((1 << bits) - 1)) !== 0) return null; // non-zero padding bits: not what an encoder makes
  return out;
}
