// Share links and replay: a link made by the codec (web/src/gyro/session/share-link.ts, the same
// module the page and `cli share` use) from the virtual sensor's ground truth opens in a fresh
// browser context and replays the same frames; hostile links show an error and leave the library
// as it was; the replay controls (pause, step, scrub, speed, loop) and "Change viewpoint" at an
// instant behave. The oracle is the CSV's quaternions, converted here by the textbook formula.
import { spawnSync } from 'node:child_process';
import { deflateRawSync } from 'node:zlib';
import { join } from 'node:path';
import { expect, test, type Browser, type BrowserContext, type Page } from '@playwright/test';
import { readFileSync, writeFileSync } from 'node:fs';
import { decodeShareFragment, encodeShareFragment, SHARE_FRAGMENT_PREFIX } from '../../web/src/gyro/session/share-link.ts';
import { sessionToJson } from '../../web/src/gyro/session/json-file.ts';
import type { Session } from '../../web/src/gyro/session/schema.ts';
import { loadCoreSync, reconstruct, RECORD_STRIDE } from '../../web/src/gyro/index.ts';
import { framesPass, watchErrors } from './helpers.ts';
import { DATA_DIR, e123OfQuat, REPO_ROOT, SHOTS_DIR } from './recordings.ts';

const SIM = join(REPO_ROOT, 'firmware', 'build', 'pitatto-sim');
/** The clip: 12 s of the walk with a twist, 100 Hz (1200 frames). */
const SECONDS = 12;
/** The codec's lattice is 0.05 deg a step, so its error is at most 0.0433 deg; float32 storage adds ~1e-5 deg. */
const ANGLE_TOL_DEG = 0.05;
/** A name that would run script if it were ever parsed as HTML. */
const HOSTILE_NAME = 'Walk <img src=x onerror="window.__pwned=1"> & <b>twist</b>';

interface Clip {
  t_s: number[];
  /** w x y z per frame. */
  quat: number[][];
  /** Raw samples of the same walk: gyro rad/s and accelerometer m/s², x y z per frame. */
  gyro: number[][];
  accel: number[][];
  fragment: string;
}

let clip: Clip;

/** A^T B for column-major 3x3. */
function relative(a: number[], b: number[]): number[] {
  const out = new Array<number>(9);
  for (let c = 0; c < 3; c++) for (let r = 0; r < 3; r++) out[3 * c + r] = a[3 * r] * b[3 * c] + a[3 * r + 1] * b[3 * c + 1] + a[3 * r + 2] * b[3 * c + 2];
  return out;
}

/** The rotation angle between two attitudes, deg: atan2 of the skew and symmetric parts, well conditioned near 0. */
function angleDeg(a: number[], b: number[]): number {
  const m = relative(a, b);
  const sx = m[5] - m[7], sy = m[6] - m[2], sz = m[1] - m[3];
  return (Math.atan2(Math.hypot(sx, sy, sz) / 2, (m[0] + m[4] + m[8] - 1) / 2) * 180) / Math.PI;
}

const IDENTITY = [1, 0, 0, 0, 1, 0, 0, 0, 1];

/** Unsigned LEB128, as the codec writes its frame count. */
function leb128(x: number): Buffer {
  const out: number[] = [];
  while (x >= 128) {
    out.push((x % 128) | 128);
    x = Math.floor(x / 128);
  }
  out.push(x);
  return Buffer.from(out);
}

test.beforeAll(async () => {
  const r = spawnSync(SIM, ['--scenario', 'walk-twist', '--seconds', String(SECONDS), '--format', 'csv'], { encoding: 'utf8', maxBuffer: 64 * 1024 * 1024 });
  if (r.status !== 0) throw new Error(`pitatto-sim failed: ${r.stderr}`);
  const lines = r.stdout.trim().split('\n');
  const head = lines[0].split(',');
  const col = (name: string) => head.indexOf(name);
  const [ti, qw, qx, qy, qz, gx, ax] = ['t', 'qw', 'qx', 'qy', 'qz', 'gx', 'ax'].map(col);
  const t_s: number[] = [];
  const quat: number[][] = [];
  const gyro: number[][] = [];
  const accel: number[][] = [];
  for (const line of lines.slice(1)) {
    const v = line.split(',').map(Number);
    // the codec keeps w >= 0 (q and -q are one attitude)
    const s = v[qw] < 0 ? -1 : 1;
    t_s.push(v[ti]);
    quat.push([s * v[qw], s * v[qx], s * v[qy], s * v[qz]]);
    gyro.push(v.slice(gx, gx + 3));
    accel.push(v.slice(ax, ax + 3));
  }
  const fragment = await encodeShareFragment({ name: HOSTILE_NAME, t_s: Float64Array.from(t_s), quat: Float32Array.from(quat.flat()) });
  clip = { t_s, quat, gyro, accel, fragment };
});

/** A fresh browser context (its own IndexedDB), as a person opening a link someone sent. */
async function freshContext(browser: Browser): Promise<BrowserContext> {
  return browser.newContext({ viewport: { width: 1280, height: 800 } });
}

async function openLink(page: Page, fragment: string): Promise<void> {
  await page.goto(`/#${SHARE_FRAGMENT_PREFIX}${fragment}`);
  await page.waitForFunction(() => window.__pitatto?.ready === true, null, { timeout: 20_000 });
}

async function waitForReplay(page: Page): Promise<void> {
  await page.waitForFunction(() => (window.__pitatto!.replay()?.count ?? 0) > 0, null, { timeout: 10_000 });
}

/** The replay's frame and what the view shows, read at one instant. */
async function frame(page: Page) {
  return page.evaluate(() => {
    const h = window.__pitatto!;
    const r = h.replay()!;
    return { index: r.index, t_s: r.t_s, playing: r.playing, loop: r.loop, e123: h.lastE123()!, shown: h.registeredE123()!, registered: h.registered() };
  });
}

/** Moves the scrub bar to frame `i` the way a user does (a range input's input event). */
async function scrubTo(page: Page, i: number): Promise<void> {
  await page.locator('#replay-scrub').fill(String(i));
  await expect.poll(async () => (await frame(page)).index).toBe(i);
}

/** Records in every object store of the page's IndexedDB databases, by database and store. */
async function libraryCounts(page: Page): Promise<Record<string, number>> {
  return page.evaluate(async () => {
    const out: Record<string, number> = {};
    for (const info of await indexedDB.databases()) {
      if (!info.name) continue;
      const db = await new Promise<IDBDatabase>((resolve, reject) => {
        const req = indexedDB.open(info.name!);
        req.onsuccess = () => resolve(req.result);
        req.onerror = () => reject(req.error);
      });
      for (const store of db.objectStoreNames) {
        out[`${info.name}/${store}`] = await new Promise<number>((resolve, reject) => {
          const req = db.transaction(store).objectStore(store).count();
          req.onsuccess = () => resolve(req.result);
          req.onerror = () => reject(req.error);
        });
      }
      db.close();
    }
    return out;
  });
}

test('a share link opened in a fresh context replays the original frames', async ({ browser }) => {
  const context = await freshContext(browser);
  const page = await context.newPage();
  const errors = watchErrors(page);
  await openLink(page, clip.fragment);
  await waitForReplay(page);

  const info = await page.evaluate(() => window.__pitatto!.replay()!);
  expect(info.count, 'every frame of the clip arrived').toBe(clip.t_s.length);
  expect(info.source).toBe('link');
  expect(info.name).toBe(HOSTILE_NAME);
  expect(info.duration_s).toBeCloseTo(clip.t_s[clip.t_s.length - 1] - clip.t_s[0], 5);
  // it replays at once, and says what it is; the name is text, never markup
  await expect(page.locator('#banner')).toBeVisible();
  await expect(page.locator('#banner')).toHaveAttribute('data-tone', 'info');
  await expect(page.locator('#replay-name')).toHaveText(HOSTILE_NAME);
  expect(await page.locator('#replay img, #banner img, #replay b').count()).toBe(0);
  expect(await page.evaluate(() => (window as unknown as { __pwned?: number }).__pwned)).toBeUndefined();
  await expect(page.locator('#replay-save')).toBeVisible();
  await expect(page.locator('#replay-save')).toBeEnabled();

  // while it plays: whatever frame is on screen is the original's frame of that index
  for (let k = 0; k < 5; k++) {
    const f = await frame(page);
    expect(angleDeg(f.e123, e123OfQuat(clip.quat[f.index])), `playing, frame ${f.index}`).toBeLessThanOrEqual(ANGLE_TOL_DEG);
    await framesPass(page, 9);
  }
  await page.locator('#replay-play').click(); // pause
  await expect.poll(async () => (await frame(page)).playing).toBe(false);
  // and frame by frame across the whole clip, through the scrub bar
  let worst = 0;
  for (let i = 0; i < clip.t_s.length; i += 37) {
    await scrubTo(page, i);
    const f = await frame(page);
    expect(f.t_s, `time of frame ${i}`).toBeCloseTo(clip.t_s[i] - clip.t_s[0], 5);
    worst = Math.max(worst, angleDeg(f.e123, e123OfQuat(clip.quat[i])));
  }
  expect(worst, 'largest angle between a replayed frame and the original, deg').toBeLessThanOrEqual(ANGLE_TOL_DEG);
  await page.screenshot({ path: join(SHOTS_DIR, 'share-open.png') });
  expect(errors).toEqual([]);
  await context.close();
});

const hostile = [
  { name: 'truncated', make: (f: string) => f.slice(0, Math.floor(f.length * 0.6)), why: 'a link cut short by a chat app or a QR misread' },
  {
    name: 'bit-flipped',
    make: (f: string) => {
      const i = Math.floor(f.length / 2);
      return f.slice(0, i) + (f[i] === 'A' ? 'B' : 'A') + f.slice(i + 1);
    },
    why: 'one changed character in the middle: the CRC must catch it, never a wrong replay',
  },
  {
    name: 'claims too many frames',
    make: () => `v1.${Buffer.concat([leb128(50_000_000), deflateRawSync(Buffer.alloc(64))]).toString('base64url')}`,
    why: 'a short link that claims 50 million frames is refused before anything is inflated',
  },
  {
    name: 'deflate bomb',
    make: () => `v1.${Buffer.concat([leb128(720_000), deflateRawSync(Buffer.alloc(64 * 1024 * 1024))]).toString('base64url')}`,
    why: '64 MB of zeros in a 90 kB link: inflating stops at the bound for the frames it claims',
  },
  { name: 'not base64', make: () => 'v1.<script>alert(1)</script>', why: 'markup where the data should be: refused, and shown as text' },
  { name: 'future version', make: (f: string) => `v9${f.slice(2)}`, why: 'a link from a newer Pitatto says so instead of failing oddly' },
];

test('on a phone, a share link shows its 3D view on the first screen', async ({ browser }) => {
  // at 390 x 844 the source controls, leg sizes, recording row and replay bar would fill it
  const context = await browser.newContext({ viewport: { width: 390, height: 844 }, isMobile: true, hasTouch: true });
  const page = await context.newPage();
  const errors = watchErrors(page);
  await openLink(page, clip.fragment);
  await waitForReplay(page);
  await expect(page.locator('#viewport canvas')).toBeInViewport({ ratio: 0.9 });
  // and it stays there once the parts loaded after the first frame have grown the page above it
  await expect(page.locator('#replay-save')).toBeVisible();
  await framesPass(page, 30);
  await expect(page.locator('#viewport canvas')).toBeInViewport({ ratio: 0.9 });
  // a live source takes the page's own layout back: the source controls above the view again
  await page.locator('#source-kind').selectOption('demo');
  await page.locator('#connect').click();
  await expect(page.locator('#connection')).toHaveAttribute('data-state', 'connected');
  const order = await page.evaluate(() => {
    const y = (sel: string) => document.querySelector(sel)!.getBoundingClientRect().top;
    return { controls: y('section.controls'), view: y('#viewport') };
  });
  expect(order.controls, 'the source controls are above the 3D view').toBeLessThan(order.view);
  expect(errors).toEqual([]);
  await context.close();
});

test('hostile share links show an error and leave the library as it was', async ({ browser }) => {
  test.setTimeout(90_000);
  const context = await freshContext(browser);
  const page = await context.newPage();
  const errors = watchErrors(page);
  // something in the library first: the good link, saved with its button
  await openLink(page, clip.fragment);
  await waitForReplay(page);
  await page.locator('#replay-save').click();
  await expect(page.locator('#replay-save')).toBeDisabled();
  await expect(page.locator('#replay-save')).toHaveAttribute('data-i18n', 'replaySaved');
  const before = await libraryCounts(page);
  expect(Object.values(before).reduce((a, b) => a + b, 0), 'the saved session is in IndexedDB').toBeGreaterThan(0);

  for (const c of hostile) {
    await page.goto('about:blank');
    await openLink(page, c.make(clip.fragment));
    const banner = page.locator('#banner');
    await expect(banner, `${c.name}: ${c.why}`).toBeVisible();
    await expect(banner).toHaveAttribute('data-tone', 'error');
    await expect(page.locator('#banner-text')).toContainText(/share link/i);
    expect(await page.locator('#banner script, #banner img').count(), `${c.name}: the message is text`).toBe(0);
    expect(await page.evaluate(() => window.__pitatto!.replay()), `${c.name}: nothing replays`).toBeNull();
    await expect(page.locator('#replay')).toBeHidden();
    expect(await libraryCounts(page), `${c.name}: the library is unchanged`).toEqual(before);
  }
  // a language switch rewrites the error too
  await page.locator('#lang').click();
  await expect(page.locator('#banner-text')).toContainText('共有リンク');
  await page.locator('#lang').click();
  expect(errors.filter((e) => !/share link refused/.test(e))).toEqual([]);
  await context.close();
});

test('replay controls: pause, step one frame, scrub, speed and loop', async ({ browser }) => {
  const context = await freshContext(browser);
  const page = await context.newPage();
  const errors = watchErrors(page);
  await openLink(page, clip.fragment);
  await waitForReplay(page);
  // playing: the frame index moves on
  const first = await frame(page);
  await expect.poll(async () => (await frame(page)).index, { message: 'the replay plays' }).toBeGreaterThan(first.index);

  // pause holds the frame
  await page.locator('#replay-play').click();
  await expect.poll(async () => (await frame(page)).playing).toBe(false);
  const paused = await frame(page);
  await framesPass(page, 24);
  expect((await frame(page)).index, 'paused: the frame stays').toBe(paused.index);

  // step: exactly one frame, and the view shows that frame
  await scrubTo(page, 500);
  await page.locator('#replay-forward').click();
  let f = await frame(page);
  expect(f.index).toBe(501);
  expect(angleDeg(f.e123, e123OfQuat(clip.quat[501]))).toBeLessThanOrEqual(ANGLE_TOL_DEG);
  await page.locator('#replay-forward').click();
  expect((await frame(page)).index).toBe(502);
  await page.locator('#replay-back').click();
  await page.locator('#replay-back').click();
  await page.locator('#replay-back').click();
  f = await frame(page);
  expect(f.index).toBe(499);
  expect(angleDeg(f.e123, e123OfQuat(clip.quat[499]))).toBeLessThanOrEqual(ANGLE_TOL_DEG);
  // the ends: back at frame 0 and forward at the last frame are disabled
  await scrubTo(page, 0);
  await expect(page.locator('#replay-back')).toBeDisabled();
  await scrubTo(page, clip.t_s.length - 1);
  await expect(page.locator('#replay-forward')).toBeDisabled();

  // speed: device seconds per wall second at 4x against 0.25x (a ratio, not a time limit)
  const rate = async (speed: string): Promise<number> => {
    await page.locator('#replay-speed').selectOption(speed);
    await scrubTo(page, 100);
    await page.locator('#replay-play').click();
    const r = await page.evaluate(
      () =>
        new Promise<number>((resolve) => {
          const h = window.__pitatto!;
          const t0 = h.replay()!.t_s;
          const w0 = performance.now();
          setTimeout(() => resolve((h.replay()!.t_s - t0) / ((performance.now() - w0) / 1000)), 1200);
        }),
    );
    await page.locator('#replay-play').click();
    return r;
  };
  const fast = await rate('4');
  const slow = await rate('0.25');
  // nominally 16; a loaded machine drops animation frames, so only the order of magnitude is asserted
  expect(fast / slow, `4x against 0.25x: ${fast.toFixed(2)} and ${slow.toFixed(3)} device s per s`).toBeGreaterThan(4);
  expect(fast / slow).toBeLessThan(32);

  // loop: from frame 200 to 260, played at 4x, stays inside and wraps around
  await page.locator('#replay-speed').selectOption('4');
  await scrubTo(page, 200);
  await page.locator('#replay-loop-from').click();
  await scrubTo(page, 260);
  await page.locator('#replay-loop-to').click();
  await expect(page.locator('#replay-loop')).toContainText('2.00');
  await page.locator('#replay-play').click();
  const seen = await page.evaluate(
    () =>
      new Promise<number[]>((resolve) => {
        const out: number[] = [];
        const start = performance.now();
        const look = () => {
          out.push(window.__pitatto!.replay()!.index);
          if (performance.now() - start < 2500) requestAnimationFrame(look);
          else resolve(out);
        };
        requestAnimationFrame(look);
      }),
  );
  expect(Math.min(...seen), 'the loop never plays before its start').toBeGreaterThanOrEqual(200);
  expect(Math.max(...seen), 'nor past its end').toBeLessThanOrEqual(260);
  const wraps = seen.filter((v, i) => i > 0 && v < seen[i - 1]).length;
  expect(wraps, 'it wrapped around (0.6 s of device time at 4x in 2.5 s)').toBeGreaterThanOrEqual(1);
  expect((await frame(page)).loop).toEqual([200, 260]);
  await page.locator('#replay-play').click();

  // Share the loop: a link to frames 200..260 only, with a QR code; the page's link decodes to the original motion
  await expect(page.locator('#replay-share')).toHaveText('Share the loop');
  await page.locator('#replay-share').click();
  await expect(page.locator('#share-dialog')).toBeVisible();
  await expect(page.locator('#share-link')).toHaveValue(/#share=v1\./, { timeout: 20_000 });
  const link = await page.locator('#share-link').inputValue();
  expect(link.startsWith(new URL('/', page.url()).href), 'the link points at this page').toBe(true);
  const loopClip = await decodeShareFragment(link);
  expect(loopClip.t_s.length, 'frames 200..260 at 100 Hz').toBe(61);
  expect(loopClip.t_s[0]).toBeCloseTo(clip.t_s[200], 5);
  for (let i = 0; i < loopClip.t_s.length; i++) {
    expect(angleDeg(e123OfQuat(Array.from(loopClip.quat.subarray(4 * i, 4 * i + 4))), e123OfQuat(clip.quat[200 + i])), `shared frame ${200 + i}`).toBeLessThanOrEqual(2 * ANGLE_TOL_DEG);
  }
  const qr = page.locator('#share-qr svg');
  await expect(qr, 'a 0.6 s clip fits a QR code').toBeVisible();
  const modules = Number(await qr.getAttribute('data-modules'));
  expect((modules - 17) % 4, 'a QR code has 17 + 4 v modules a side').toBe(0);
  await page.locator('#share-dialog').screenshot({ path: join(SHOTS_DIR, 'share-dialog.png') });
  await page.locator('#share-close').click();
  await expect(page.locator('#share-dialog')).toBeHidden();
  await page.locator('#replay-play').click();
  await page.locator('#replay-loop-clear').click();
  expect((await frame(page)).loop).toBeNull();
  await page.locator('#replay-play').click();

  // the replay bar fits a phone
  await page.setViewportSize({ width: 390, height: 844 });
  const overflow = await page.evaluate(() => document.documentElement.scrollWidth - document.documentElement.clientWidth);
  expect(overflow, 'no sideways scrolling at 390 px').toBeLessThanOrEqual(0);
  // right after a resize the plots (uPlot, sized in px) still have their old width until their
  // ResizeObserver runs: whether a measurement came before or after that made this flaky. Here the
  // charts are held at their 1280 px width within one task, as in that moment, and still nothing
  // may scroll sideways.
  const stale = await page.evaluate(() => {
    const charts = Array.from(document.querySelectorAll<HTMLElement>('.plot .u-wrap, .plot .uplot'));
    const kept = charts.map((c) => c.style.width);
    for (const c of charts) c.style.width = '600px';
    const over = document.documentElement.scrollWidth - document.documentElement.clientWidth;
    charts.forEach((c, i) => (c.style.width = kept[i]!));
    return { charts: charts.length, over };
  });
  expect(stale.charts, 'the replay shows its plots').toBeGreaterThan(0);
  expect(stale.over, 'no sideways scrolling while the plots catch up with a resize').toBeLessThanOrEqual(0);
  for (const id of ['#replay-play', '#replay-forward', '#replay-scrub', '#replay-share']) {
    const box = await page.locator(id).boundingBox();
    expect(box, id).not.toBeNull();
    expect(box!.x + box!.width, `${id} inside the screen`).toBeLessThanOrEqual(390);
  }
  await page.screenshot({ path: join(SHOTS_DIR, 'share-replay-390.png'), fullPage: true });
  expect(errors).toEqual([]);
  await context.close();
});

test('"Change viewpoint" during a replay registers at that instant', async ({ browser }) => {
  const context = await freshContext(browser);
  const page = await context.newPage();
  const errors = watchErrors(page);
  await openLink(page, clip.fragment);
  await waitForReplay(page);
  await page.locator('#replay-play').click();
  await scrubTo(page, 640);
  await page.locator('#change-viewpoint').click();
  let f = await frame(page);
  expect(f.registered).toBe(true);
  // at the instant of registration the display attitude is the identity
  for (let k = 0; k < 9; k++) expect(Math.abs(f.shown[k] - IDENTITY[k]), `entry ${k}`).toBeLessThan(1e-6);
  await expect(page.locator('#frame-label')).toContainText('at registration');
  // a frame later it is the motion since then, in the sensor's axes at 640: E_640^T E_641
  const ref = e123OfQuat(clip.quat[640]);
  await page.locator('#replay-forward').click();
  f = await frame(page);
  expect(f.index).toBe(641);
  expect(angleDeg(f.shown, relative(ref, e123OfQuat(clip.quat[641])))).toBeLessThanOrEqual(2 * ANGLE_TOL_DEG);
  // far from the instant, too (scrubbing keeps the registration)
  await scrubTo(page, 900);
  f = await frame(page);
  expect(angleDeg(f.shown, IDENTITY), 'the walk moved the leg away from the registered attitude').toBeGreaterThan(5);
  expect(angleDeg(f.shown, relative(ref, e123OfQuat(clip.quat[900])))).toBeLessThanOrEqual(2 * ANGLE_TOL_DEG);
  // Reset: back to the boot frame, the view shows the attitude as received
  await page.locator('#reset-registration').click();
  f = await frame(page);
  expect(f.registered).toBe(false);
  for (let k = 0; k < 9; k++) expect(Math.abs(f.shown[k] - f.e123[k]), `entry ${k}`).toBeLessThan(1e-9);
  expect(errors).toEqual([]);
  await context.close();
});

test('a session with raw samples replays its offline reconstruction, alone or beside the device attitude', async ({ page }) => {
  // the walk as a session file with raw samples (device attitude = the model's truth), imported through the library
  const n = clip.t_s.length;
  const session: Session = {
    meta: {
      id: 'share-spec-raw', name: 'walk with raw samples', createdAt_ms: Date.UTC(2026, 0, 1), duration_s: clip.t_s[n - 1] - clip.t_s[0],
      sampleCount: n, bytes: 0, sensor: null, source: 'demo', marks: [], gaps: [], version: 1,
    },
    samples: {
      count: n,
      t_s: Float64Array.from(clip.t_s),
      e123: Float32Array.from(clip.quat.flatMap(e123OfQuat)),
      gyro_rad_s: Float32Array.from(clip.gyro.flat()),
      accel_m_s2: Float32Array.from(clip.accel.flat()),
      status: new Uint8Array(n),
    },
  };
  const file = join(DATA_DIR, 'share-spec-raw.pitatto.json');
  writeFileSync(file, sessionToJson(session));
  // the oracle: the core's offline 6d reconstruction of the same samples (as stored: float32), here in Node
  loadCoreSync(readFileSync(join(REPO_ROOT, 'web', 'src', 'gyro', 'wasm', 'pitatto_core_bg.wasm')));
  const rec = reconstruct(Float64Array.from(session.samples.t_s), Float64Array.from(session.samples.gyro_rad_s!), Float64Array.from(session.samples.accel_m_s2!), { mode: '6d', bias: 'offline' });
  const e0 = Array.from(session.samples.e123.subarray(0, 9));
  /** E0 · R_i: the reconstruction in the device's frame at the first sample, as the page aligns it. */
  const offlineAt = (i: number): number[] => {
    const r = Array.from(rec.subarray(i * RECORD_STRIDE, i * RECORD_STRIDE + 9));
    const out = new Array<number>(9);
    for (let c = 0; c < 9; c += 3) for (let k = 0; k < 3; k++) out[c + k] = e0[k] * r[c] + e0[3 + k] * r[c + 1] + e0[6 + k] * r[c + 2];
    return out;
  };

  const errors = watchErrors(page);
  await page.goto('/');
  await page.waitForFunction(() => window.__pitatto?.ready === true, null, { timeout: 20_000 });
  await page.locator('#library > summary').click();
  await page.locator('#lib-file').setInputFiles(file);
  const item = page.locator('#lib-list li', { hasText: 'walk with raw samples' });
  await item.locator('button[data-action="open"]').click();
  await waitForReplay(page);
  await page.locator('#replay-play').click();
  await expect.poll(() => page.evaluate(() => window.__pitatto!.replay()!.offline), { message: 'the offline reconstruction finishes' }).toBe('ready');
  await expect(page.locator('#replay-save')).toBeHidden(); // already in the library

  // device attitude: the stored E123
  await scrubTo(page, 700);
  let f = await frame(page);
  expect(angleDeg(f.e123, e123OfQuat(clip.quat[700]))).toBeLessThan(0.001);
  // offline: the main view shows the reconstruction, frame for frame
  await page.locator('#replay-view').selectOption('offline');
  await scrubTo(page, 900);
  f = await frame(page);
  expect(angleDeg(f.e123, offlineAt(900)), 'offline view = the core offline reconstruction').toBeLessThan(0.01);
  expect(angleDeg(f.e123, e123OfQuat(clip.quat[900])), 'and it reconstructs this walk').toBeLessThan(15);
  // both: device attitude in the main arrows, the reconstruction as the ghost
  await page.locator('#replay-view').selectOption('both');
  await page.locator('#replay-forward').click();
  const both = await page.evaluate(() => ({ r: window.__pitatto!.replay()!, e: window.__pitatto!.lastE123()! }));
  expect(both.r.index).toBe(901);
  expect(both.r.ghostE123).not.toBeNull();
  expect(angleDeg(both.e, e123OfQuat(clip.quat[901]))).toBeLessThan(0.001);
  expect(angleDeg(both.r.ghostE123!, offlineAt(901))).toBeLessThan(0.01);
  // "Change viewpoint" registers both at this instant: both are the identity now
  await page.locator('#change-viewpoint').click();
  const reg = await page.evaluate(() => ({ r: window.__pitatto!.replay()!, shown: window.__pitatto!.registeredE123()! }));
  expect(angleDeg(reg.shown, IDENTITY)).toBeLessThan(0.05);
  expect(angleDeg(reg.r.ghostE123!, IDENTITY)).toBeLessThan(0.05);
  await page.locator('#viewport canvas').screenshot({ path: join(SHOTS_DIR, 'replay-both.png') });
  // back to the device alone: no ghost
  await page.locator('#replay-view').selectOption('device');
  expect(await page.evaluate(() => window.__pitatto!.replay()!.ghostE123)).toBeNull();
  expect(errors).toEqual([]);
});
