// Shared steps of the specs: open the page, watch for errors, open a recording, read pixels.
import { expect, type Page } from '@playwright/test';
import type { LinkStats } from '../../web/src/gyro/index.ts';

/** What `window.__pitatto` returns (see web/src/app/testHook.ts). */
export interface HookReading {
  ready: boolean;
  stats: LinkStats;
  lastE123: number[] | null;
  samples: number;
}

/** Collects uncaught page errors and console errors; a spec ends with expect(errors).toEqual([]). */
export function watchErrors(page: Page): string[] {
  const errors: string[] = [];
  page.on('pageerror', (e) => errors.push(`pageerror: ${e.message}`));
  page.on('console', (m) => {
    if (m.type() === 'error') errors.push(`console.error: ${m.text()}`);
  });
  return errors;
}

/** Loads the page and waits until the decoder is loaded and the first frame drawn. */
export async function openPage(page: Page): Promise<void> {
  await page.goto('/');
  await page.waitForFunction(() => window.__pitatto?.ready === true, null, { timeout: 20_000 });
}

/**
 * Resolves once the page has run `n` more animation frames. A check that nothing more happens (after
 * Stop, while paused) gives the page that many chances to show it, counted in its own frames rather
 * than in wall time, so a loaded machine stretches the window instead of shortening it; 2 frames
 * also see a redraw asked for before the call on screen.
 */
export async function framesPass(page: Page, n: number): Promise<void> {
  await page.evaluate(
    (k) => new Promise<void>((resolve) => {
      let left = k;
      const tick = (): void => {
        if (--left <= 0) resolve();
        else requestAnimationFrame(tick);
      };
      requestAnimationFrame(tick);
    }),
    n,
  );
}

export async function readHook(page: Page): Promise<HookReading> {
  return page.evaluate(() => {
    const h = window.__pitatto!;
    return { ready: h.ready, stats: h.stats(), lastE123: h.lastE123(), samples: h.samples() };
  });
}

/** The connection state the page shows (data-state of the status heading). */
export async function connectionState(page: Page): Promise<string | null> {
  return page.locator('#connection').getAttribute('data-state');
}

/** Opens a recording the way a user does: the "Open recording" button and the file chooser. */
export async function openRecording(page: Page, path: string): Promise<void> {
  const chooser = page.waitForEvent('filechooser');
  await page.locator('#open').click();
  await (await chooser).setFiles(path);
}

/** Waits until a replay has played to its end. */
export async function waitForReplayEnd(page: Page, timeout_ms: number): Promise<void> {
  await expect(page.locator('#connection')).toHaveAttribute('data-state', 'finished', { timeout: timeout_ms });
}

/** Colour statistics of a PNG screenshot of the 3D view. */
export interface PixelStats {
  width: number;
  height: number;
  /** Fraction of pixels that are not the view's background colour. */
  drawn: number;
  /** Pixels of each arrow's hue: strongly saturated red, green, blue. */
  red: number;
  green: number;
  blue: number;
  /** Fraction of pixels that differ from the other image (when one was given). */
  changed: number | null;
}

/**
 * Decodes PNGs in a blank page of the same browser (its image decoder, no PNG library needed)
 * and counts pixels. The background is the view's clear colour, #f3f5f8.
 */
export async function pixelStats(page: Page, png: Buffer, other?: Buffer): Promise<PixelStats> {
  const tool = await page.context().newPage();
  try {
    return await tool.evaluate(
      async ([a, b]) => {
        async function pixels(b64: string): Promise<ImageData> {
          const img = new Image();
          img.src = `data:image/png;base64,${b64}`;
          await img.decode();
          const canvas = document.createElement('canvas');
          canvas.width = img.naturalWidth;
          canvas.height = img.naturalHeight;
          const g = canvas.getContext('2d')!;
          g.drawImage(img, 0, 0);
          return g.getImageData(0, 0, canvas.width, canvas.height);
        }
        const p = await pixels(a);
        const q = b ? await pixels(b) : null;
        const d = p.data;
        let drawn = 0;
        let red = 0;
        let green = 0;
        let blue = 0;
        let changed = 0;
        const n = p.width * p.height;
        for (let i = 0; i < d.length; i += 4) {
          const r = d[i];
          const gr = d[i + 1];
          const bl = d[i + 2];
          if (Math.abs(r - 0xf3) + Math.abs(gr - 0xf5) + Math.abs(bl - 0xf8) > 24) drawn++;
          const max = Math.max(r, gr, bl);
          const min = Math.min(r, gr, bl);
          if (max > 70 && max - min > 0.55 * max) {
            if (max === r && gr < 0.5 * r && bl < 0.5 * r) red++;
            else if (max === gr && r < 0.6 * gr && bl < 0.75 * gr) green++;
            else if (max === bl && r < 0.5 * bl && gr < 0.8 * bl) blue++;
          }
          if (q && q.width === p.width && q.height === p.height) {
            const e = q.data;
            if (Math.abs(r - e[i]) + Math.abs(gr - e[i + 1]) + Math.abs(bl - e[i + 2]) > 24) changed++;
          }
        }
        return {
          width: p.width,
          height: p.height,
          drawn: drawn / n,
          red,
          green,
          blue,
          changed: q ? (q.width === p.width && q.height === p.height ? changed / n : 1) : null,
        };
      },
      [png.toString('base64'), other ? other.toString('base64') : null] as const,
    );
  } finally {
    await tool.close();
  }
}
