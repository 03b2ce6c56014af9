// The page loads, its WASM decoder is ready and the 3D view has real pixels; on a phone the
// controls fit the screen without overlapping.
import { join } from 'node:path';
import { expect, test } from '@playwright/test';
import { removeWebSerial } from './fakeSerial.ts';
import { openPage, pixelStats, readHook, watchErrors } from './helpers.ts';
import { SHOTS_DIR } from './recordings.ts';

const loadCases = [
  { name: 'desktop', viewport: { width: 1280, height: 800 }, why: 'the common case: a laptop with Chrome' },
  { name: 'phone', viewport: { width: 390, height: 844 }, why: 'the view must also draw on a small portrait canvas' },
];

for (const c of loadCases) {
  test(`loads with the decoder ready and draws the scene: ${c.name}`, async ({ page }) => {
    test.info().annotations.push({ type: 'why', description: c.why });
    const errors = watchErrors(page);
    await page.setViewportSize(c.viewport);
    await openPage(page);

    const hook = await readHook(page);
    expect(hook.ready).toBe(true);
    // a fresh session: counters at zero, nothing shown yet
    expect(hook.stats.frames).toBe(0);
    expect(hook.lastE123).toBeNull();
    await expect(page.locator('#connection')).toHaveAttribute('data-state', 'idle');
    await expect(page.locator('#open')).toBeEnabled();

    const canvas = page.locator('#viewport canvas');
    await expect(canvas).toBeVisible();
    const shot = await canvas.screenshot({ path: join(SHOTS_DIR, `load-${c.name}.png`) });
    const px = await pixelStats(page, shot);
    // the grid, the leg and the arrows cover a good part of the view
    expect(px.drawn).toBeGreaterThan(0.05);
    // each arrow is there, in its own colour
    expect(px.red, 'e1 (red) pixels').toBeGreaterThan(150);
    expect(px.green, 'e2 (green) pixels').toBeGreaterThan(150);
    expect(px.blue, 'e3 (blue) pixels').toBeGreaterThan(150);
    expect(errors).toEqual([]);
  });
}

const CONTROLS = ['#connect', '#baud', '#open', '#disconnect', '#reset-view'];

const layoutCases = [
  {
    name: 'phone-portrait',
    viewport: { width: 390, height: 844 },
    serial: true,
    extra: [] as string[],
    why: 'a 390x844 phone (iPhone 12-15 size) is the smallest screen the page is designed for',
  },
  {
    name: 'phone-no-web-serial',
    viewport: { width: 390, height: 844 },
    serial: false,
    extra: ['#serial-note'],
    why: 'iOS browsers have no Web Serial: the explanation must fit and push nothing off screen',
  },
  {
    name: 'phone-landscape',
    viewport: { width: 844, height: 390 },
    serial: true,
    extra: [] as string[],
    why: 'a phone turned sideways has little height: the controls must stay on screen',
  },
];

for (const c of layoutCases) {
  test(`controls fit the screen and do not overlap: ${c.name}`, async ({ browser }) => {
    test.info().annotations.push({ type: 'why', description: c.why });
    const context = await browser.newContext({ viewport: c.viewport, hasTouch: true, isMobile: true, deviceScaleFactor: 2 });
    const page = await context.newPage();
    if (!c.serial) await page.addInitScript(removeWebSerial);
    const errors = watchErrors(page);
    await openPage(page);
    await page.screenshot({ path: join(SHOTS_DIR, `layout-${c.name}.png`) });

    if (c.serial) await expect(page.locator('#connect')).toBeEnabled();
    else {
      await expect(page.locator('#connect')).toBeDisabled();
      await expect(page.locator('#serial-note')).toContainText('Web Serial');
    }

    const boxes = [];
    for (const sel of [...CONTROLS, ...c.extra]) {
      const loc = page.locator(sel);
      await expect(loc, `${sel} is shown`).toBeVisible();
      const box = await loc.boundingBox();
      expect(box, `${sel} has a box`).not.toBeNull();
      boxes.push({ sel, ...box! });
    }
    for (const b of boxes) {
      expect(b.x, `${b.sel} left edge`).toBeGreaterThanOrEqual(0);
      expect(b.y, `${b.sel} top edge`).toBeGreaterThanOrEqual(0);
      expect(b.x + b.width, `${b.sel} right edge`).toBeLessThanOrEqual(c.viewport.width);
      expect(b.y + b.height, `${b.sel} bottom edge`).toBeLessThanOrEqual(c.viewport.height);
      // big enough for a finger (WCAG 2.5.8 asks 24 px; we aim for 40+)
      if (b.sel !== '#serial-note') expect(b.height, `${b.sel} touch height`).toBeGreaterThanOrEqual(40);
    }
    for (let i = 0; i < boxes.length; i++) {
      for (let j = i + 1; j < boxes.length; j++) {
        const a = boxes[i];
        const b = boxes[j];
        const overlap = a.x < b.x + b.width && b.x < a.x + a.width && a.y < b.y + b.height && b.y < a.y + a.height;
        expect(overlap, `${a.sel} overlaps ${b.sel}`).toBe(false);
      }
    }
    // nothing wider than the screen (no sideways scrolling)
    const scrollWidth = await page.evaluate(() => document.documentElement.scrollWidth);
    expect(scrollWidth).toBeLessThanOrEqual(c.viewport.width);
    // the 3D view starts on the first screen
    const view = await page.locator('#viewport').boundingBox();
    expect(view!.y).toBeLessThan(c.viewport.height);
    expect(errors).toEqual([]);
    await context.close();
  });
}
