// A QR code as an SVG element (qrcode-generator, MIT), built with DOM calls: no markup strings.
import qrcode from 'qrcode-generator';

/** Byte-mode capacity of the largest QR code (version 40) at error correction L and M, characters. */
export const QR_MAX_CHARS = 2953;
const QR_MAX_CHARS_M = 2331;
/** Light modules around the code, as the standard asks. */
const QUIET_MODULES = 4;
const SVG_NS = 'http://www.w3.org/2000/svg';

/** True when `text` fits one QR code. */
export function fitsQr(text: string): boolean {
  return text.length <= QR_MAX_CHARS && /^[\x20-\x7e]*$/.test(text);
}

/**
 * `text` (printable ASCII, e.g. a URL) as a scalable SVG QR code: error correction M when it
 * fits, else L; the smallest version that holds it. Null when it does not fit one code.
 */
export function qrSvg(text: string, label: string): SVGSVGElement | null {
  if (!fitsQr(text)) return null;
  const code = qrcode(0, text.length <= QR_MAX_CHARS_M ? 'M' : 'L');
  code.addData(text, 'Byte');
  code.make();
  const n = code.getModuleCount();
  const size = n + 2 * QUIET_MODULES;
  const parts: string[] = [];
  for (let r = 0; r < n; r++) {
    for (let c = 0; c < n; c++) if (code.isDark(r, c)) parts.push(`M${c + QUIET_MODULES} ${r + QUIET_MODULES}h1v1h-1z`);
  }
  const svg = document.createElementNS(SVG_NS, 'svg');
  svg.setAttribute('viewBox', `0 0 ${size} ${size}`);
  svg.setAttribute('shape-rendering', 'crispEdges');
  svg.setAttribute('role', 'img');
  svg.setAttribute('aria-label', label);
  svg.dataset.modules = String(n);
  const bg = document.createElementNS(SVG_NS, 'rect');
  bg.setAttribute('width', String(size));
  bg.setAttribute('height', String(size));
  bg.setAttribute('fill', '#fff');
  const path = document.createElementNS(SVG_NS, 'path');
  path.setAttribute('d', parts.join(''));
  path.setAttribute('fill', '#000');
  svg.append(bg, path);
  return svg;
}
