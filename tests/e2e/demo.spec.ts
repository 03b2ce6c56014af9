// The demo device: the virtual sensor (firmware C compiled to WebAssembly) in a Worker, paced at
// 100 Hz; the page's whole pipeline above it. Then "Change viewpoint" and "Reset" on its live
// stream, read through the test hook (window.__pitatto.registeredE123).
import { join } from 'node:path';
import { expect, test, type Page } from '@playwright/test';
import { framesPass, openPage, pixelStats, readHook, watchErrors } from './helpers.ts';
import { SHOTS_DIR, maxAbsDiff, walkSamplesE123 } from './recordings.ts';

const IDENTITY = [1, 0, 0, 0, 1, 0, 0, 0, 1];
/** ±1e-3: the tolerance for a registration read back through the hook. */
const REG_TOL = 1e-3;

async function startDemo(page: Page): Promise<void> {
  await page.locator('#source-kind').selectOption('demo');
  await expect(page.locator('#connect')).toHaveText('Start demo');
  await page.locator('#connect').click();
  await expect(page.locator('#connection')).toHaveAttribute('data-state', 'connected');
  await expect(page.locator('#connection')).toHaveText('Demo device running');
}

/** Waits until `n` samples have been shown; returns the raw E123 then and the count it belongs to (read in one task). */
async function attitudeAfter(page: Page, n: number): Promise<{ n: number; e123: number[] }> {
  const h = await page.waitForFunction((k) => {
    const at = window.__pitatto!.samples(), e123 = window.__pitatto!.lastE123();
    return at >= k && e123 ? { n: at, e123 } : null;
  }, n, { timeout: 20_000 });
  return (await h.jsonValue()) as { n: number; e123: number[] };
}

/** ref^T e, column-major (the test's own arithmetic, not the page's). */
function registered(ref: number[], e: number[]): number[] {
  const out = new Array<number>(9);
  for (let c = 0; c < 3; c++) for (let r = 0; r < 3; r++) {
    out[c * 3 + r] = ref[r * 3] * e[c * 3] + ref[r * 3 + 1] * e[c * 3 + 1] + ref[r * 3 + 2] * e[c * 3 + 2];
  }
  return out;
}

test('demo device: the arrows move at 100 Hz, and its bytes are the virtual sensor\'s own', async ({ page }) => {
  test.setTimeout(45_000);
  const errors = watchErrors(page);
  await openPage(page);
  const canvas = page.locator('#viewport canvas');
  const started = Date.now();
  await startDemo(page);
  await expect(page.locator('#disconnect')).toHaveText('Stop demo');

  // the virtual sensor stands 3 s, then walks: two moments of the walk half a stride apart (a
  // whole stride would bring the shank back where it was), each the virtual sensor's own sample
  const sim = walkSamplesE123();
  const early = await attitudeAfter(page, 400);
  const shotA = await canvas.screenshot({ path: join(SHOTS_DIR, 'demo-1.png') });
  const later = await attitudeAfter(page, early.n + 50);
  const shotB = await canvas.screenshot({ path: join(SHOTS_DIR, 'demo-2.png') });
  for (const at of [early, later]) expect(maxAbsDiff(at.e123, sim[at.n - 1]), `sample ${at.n} is pitatto-sim's`).toBeLessThanOrEqual(1e-6);
  const px = await pixelStats(page, shotB, shotA);
  expect(px.changed!, 'share of the view that changed between two moments of the walk').toBeGreaterThan(0.003);
  expect(maxAbsDiff(later.e123, early.e123), 'the attitude itself changed').toBeGreaterThan(0.05);

  // real time: about 100 samples per wall second, not as fast as possible
  const shown = (await readHook(page)).samples;
  const elapsed_s = (Date.now() - started) / 1000;
  expect(shown / elapsed_s).toBeGreaterThan(70);
  expect(shown / elapsed_s).toBeLessThan(115);
  await expect(page.locator('[data-field="nominal"]')).toHaveText('100 Hz');
  await expect(page.locator('[data-field="sensor"]')).toHaveText('pitatto-demo · virtual sensor');

  // stop: the last attitude stays, and it is sample n of pitatto-sim's walk, as the CLI decoded it
  await page.locator('#disconnect').click();
  await expect(page.locator('#connection')).toHaveAttribute('data-state', 'idle');
  const end = await readHook(page);
  expect(end.stats.lost).toBe(0);
  expect(end.stats.crcErrors).toBe(0);
  expect(end.stats.resyncs).toBe(0);
  expect(end.samples).toBeLessThanOrEqual(sim.length);
  expect(maxAbsDiff(end.lastE123!, sim[end.samples - 1]), 'the same C code: the same attitude, sample for sample').toBeLessThanOrEqual(1e-6);
  await framesPass(page, 20);
  expect((await readHook(page)).samples, 'nothing arrives after Stop').toBe(end.samples);
  // and it starts again without a reload
  await startDemo(page);
  await page.waitForFunction(() => window.__pitatto!.samples() > 20);
  expect(errors).toEqual([]);
});

test('"Change viewpoint" registers at this instant (registered E123 = identity), "Reset" returns to the boot frame', async ({ page }) => {
  test.setTimeout(45_000);
  const errors = watchErrors(page);
  await openPage(page);
  await expect(page.locator('#change-viewpoint')).toBeDisabled();
  await startDemo(page);
  await attitudeAfter(page, 360); // walking (from 3 s)

  // live: the click handler registers on the sample on screen; read in the same task, before the next sample
  const atClick = await page.evaluate(() => {
    document.getElementById('change-viewpoint')!.click();
    return { reg: window.__pitatto!.registeredE123()!, raw: window.__pitatto!.lastE123()!, on: window.__pitatto!.registered() };
  });
  expect(atClick.on).toBe(true);
  expect(maxAbsDiff(atClick.reg, IDENTITY)).toBeLessThanOrEqual(REG_TOL);
  await expect(page.locator('#frame-label')).toContainText('at registration');
  await expect(page.locator('#reset-registration')).toBeEnabled();

  // afterwards the display is E_ref^T E(t) for the attitude at the click
  await attitudeAfter(page, 440);
  const later = await page.evaluate(() => ({ reg: window.__pitatto!.registeredE123()!, raw: window.__pitatto!.lastE123()! }));
  expect(maxAbsDiff(later.reg, registered(atClick.raw, later.raw))).toBeLessThanOrEqual(1e-9);
  expect(maxAbsDiff(later.reg, IDENTITY), 'the leg moved on since').toBeGreaterThan(0.01);
  await page.locator('#viewport canvas').screenshot({ path: join(SHOTS_DIR, 'demo-registered.png') });

  // a real click, on a still attitude (the demo stopped): exactly identity through the hook
  await page.locator('#disconnect').click();
  await expect(page.locator('#connection')).toHaveAttribute('data-state', 'idle');
  await page.locator('#change-viewpoint').click();
  const still = await readHook(page);
  const reg = (await page.evaluate(() => window.__pitatto!.registeredE123()))!;
  expect(maxAbsDiff(reg, IDENTITY)).toBeLessThanOrEqual(REG_TOL);
  expect(maxAbsDiff(still.lastE123!, IDENTITY), 'the sensor itself is not at identity').toBeGreaterThan(0.01);

  // Reset: back to the first registration, the boot frame: the display is the raw attitude again
  await page.locator('#reset-registration').click();
  const reset = await page.evaluate(() => ({ reg: window.__pitatto!.registeredE123()!, raw: window.__pitatto!.lastE123()!, on: window.__pitatto!.registered() }));
  expect(reset.on).toBe(false);
  expect(maxAbsDiff(reset.reg, reset.raw)).toBe(0);
  await expect(page.locator('#frame-label')).toHaveText('at boot');
  await expect(page.locator('#reset-registration')).toBeDisabled();
  expect(errors).toEqual([]);
});

test('phone 390x844: the whole UI is usable with the demo running', async ({ browser }) => {
  const context = await browser.newContext({ viewport: { width: 390, height: 844 }, hasTouch: true, isMobile: true, deviceScaleFactor: 2 });
  const page = await context.newPage();
  const errors = watchErrors(page);
  await openPage(page);
  await page.locator('#source-kind').selectOption('demo');
  await page.locator('#connect').tap();
  await expect(page.locator('#connection')).toHaveAttribute('data-state', 'connected');
  await attitudeAfter(page, 100);
  await page.locator('#change-viewpoint').tap();
  await expect(page.locator('#reset-registration')).toBeEnabled();
  await page.screenshot({ path: join(SHOTS_DIR, 'phone-demo.png'), fullPage: true });
  // every control is on the first screen, a finger's size, and inside the width
  for (const sel of ['#source-kind', '#connect', '#open', '#disconnect', '#change-viewpoint', '#reset-registration', '#reset-view']) {
    const box = (await page.locator(sel).boundingBox())!;
    expect(box, sel).not.toBeNull();
    expect(box.x, `${sel} left`).toBeGreaterThanOrEqual(0);
    expect(box.x + box.width, `${sel} right`).toBeLessThanOrEqual(390);
    expect(box.y + box.height, `${sel} bottom`).toBeLessThanOrEqual(844);
    expect(box.height, `${sel} touch height`).toBeGreaterThanOrEqual(40);
  }
  expect(await page.evaluate(() => document.documentElement.scrollWidth)).toBeLessThanOrEqual(390);
  expect(errors).toEqual([]);
  await context.close();
});
