// The page loads, its WASM decoder is ready and the 3D view has real pixels; on a phone the
// controls fit the screen without overlapping.
import { join } from 'node:path';
import { expect, test } from '@playwright/test';
import { installFakeSerial, removeDeviceApis } from './fakeSerial.ts';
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

const CONTROLS = ['#source-kind', '#connect', '#open', '#disconnect', '#change-viewpoint', '#reset-registration', '#reset-view'];

const layoutCases = [
  {
    name: 'phone-portrait',
    viewport: { width: 390, height: 844 },
    serial: true,
    extra: ['#baud'],
    why: 'a 390x844 phone (iPhone 12-15 size) is the smallest screen the page is designed for',
  },
  {
    name: 'phone-like-ios',
    viewport: { width: 390, height: 844 },
    serial: false,
    extra: ['#serial-note'],
    why: 'iOS browsers have neither Web Serial nor Web Bluetooth: the explanation and the offer (demo, bridge, replay) must fit',
  },
  {
    name: 'phone-landscape',
    viewport: { width: 844, height: 390 },
    serial: true,
    extra: ['#baud'],
    why: 'a phone turned sideways has little height: the controls must stay on screen',
  },
];

for (const c of layoutCases) {
  test(`controls fit the screen and do not overlap: ${c.name}`, async ({ browser }) => {
    test.info().annotations.push({ type: 'why', description: c.why });
    const context = await browser.newContext({ viewport: c.viewport, hasTouch: true, isMobile: true, deviceScaleFactor: 2 });
    const page = await context.newPage();
    if (!c.serial) await page.addInitScript(removeDeviceApis);
    const errors = watchErrors(page);
    await openPage(page);
    await page.screenshot({ path: join(SHOTS_DIR, `layout-${c.name}.png`) });

    await expect(page.locator('#connect')).toBeEnabled();
    if (c.serial) {
      await expect(page.locator('#source-kind')).toHaveValue('serial');
    } else {
      // what it cannot do, in words, and what it offers instead: the demo is picked and ready
      const note = page.locator('#serial-note');
      await expect(note).toContainText('neither over USB (it has no Web Serial) nor over Bluetooth (no Web Bluetooth)');
      await expect(note).toContainText('demo device');
      await expect(note).toContainText('bridge');
      await expect(note).toContainText('recording');
      await expect(page.locator('#source-kind')).toHaveValue('demo');
      await expect(page.locator('#connect')).toHaveText('Start demo');
      await expect(page.locator('#baud')).toBeHidden();
      const disabled = await page.locator('#source-kind option:disabled').allTextContents();
      expect(disabled).toEqual(['USB serial (not in this browser)', 'Bluetooth (not in this browser)']);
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

test('projector mode: the view and the counters fill the screen, the controls go, and it comes back', async ({ page }) => {
  const errors = watchErrors(page);
  await openPage(page);
  const before = (await page.locator('#viewport').boundingBox())!;
  await page.locator('#projector').click();
  await expect(page.locator('body')).toHaveClass(/projector/);
  await expect(page.locator('#projector')).toHaveAttribute('aria-pressed', 'true');
  await expect(page.locator('.controls')).toBeHidden();
  await expect(page.locator('#plots')).toBeHidden();
  await expect(page.locator('[data-field="rate"]')).toBeVisible();
  const during = (await page.locator('#viewport').boundingBox())!;
  expect(during.width * during.height, 'the view grows').toBeGreaterThan(before.width * before.height * 1.2);
  await page.screenshot({ path: join(SHOTS_DIR, 'projector.png') });
  await page.locator('#projector').click();
  await expect(page.locator('body')).not.toHaveClass(/projector/);
  await expect(page.locator('.controls')).toBeVisible();
  expect(errors).toEqual([]);
});

test('installable: the manifest names the app and its icons are served', async ({ page, request }) => {
  await openPage(page);
  const href = await page.locator('link[rel="manifest"]').getAttribute('href');
  expect(href).not.toBeNull();
  const manifestUrl = new URL(href!, page.url()).href;
  const manifest = await (await request.get(manifestUrl)).json();
  expect(manifest.name).toContain('Pitatto');
  expect(manifest.display).toBe('standalone');
  const sizes = manifest.icons.map((i: { sizes: string }) => i.sizes);
  expect(sizes).toEqual(expect.arrayContaining(['192x192', '512x512']));
  expect(manifest.icons.some((i: { purpose?: string }) => i.purpose === 'maskable')).toBe(true);
  for (const icon of manifest.icons as { src: string; type: string }[]) {
    const r = await request.get(new URL(icon.src, manifestUrl).href);
    expect(r.status(), icon.src).toBe(200);
    expect(r.headers()['content-type'], icon.src).toContain(icon.type.split('+')[0]);
  }
});

test('日本語: the whole UI switches language and back, messages included, and the choice is kept', async ({ page }) => {
  const errors = watchErrors(page);
  await page.addInitScript(installFakeSerial, { bytes_b64: '', chunkBytes: 64, requestError: 'NotFoundError' });
  await openPage(page);
  await expect(page.locator('html')).toHaveAttribute('lang', 'en');
  await page.locator('#lang').click();
  await expect(page.locator('html')).toHaveAttribute('lang', 'ja');
  await expect(page.locator('#lang')).toHaveText('English');
  await expect(page.locator('#connect')).toHaveText('接続');
  await expect(page.locator('#open')).toHaveText('記録を開く');
  await expect(page.locator('#change-viewpoint')).toHaveText('視点を変える');
  await expect(page.locator('#connection')).toHaveText('未接続');
  await expect(page.locator('[data-i18n="cCrc"]')).toHaveText('CRCエラー');
  const legend = (plot: string) => page.locator(`#plots [data-plot="${plot}"] .u-legend .u-label`);
  expect(await legend('gyro').allTextContents()).toEqual(['x：脚の軸（e1）まわり', 'y', 'z']);
  expect(await legend('angles').allTextContents()).toEqual(['ヨー（z₀まわり）', 'ピッチ（y₀まわり）', 'ロール（脚の軸 e1 まわり）']);
  await expect(page.locator('#source-kind option[value="demo"]')).toHaveText('デモ機');
  // a message made after the switch: the chooser closed
  await page.locator('#connect').click();
  await expect(page.locator('#banner')).toContainText('シリアルポートが選ばれませんでした');
  await page.screenshot({ path: join(SHOTS_DIR, 'japanese.png') });
  // kept across a reload
  await page.reload();
  await page.waitForFunction(() => window.__pitatto?.ready === true);
  await expect(page.locator('#connect')).toHaveText('接続');
  // and back: a message on screen is rewritten too
  await page.locator('#connect').click();
  await expect(page.locator('#banner')).toContainText('シリアルポートが選ばれませんでした');
  await page.locator('#lang').click();
  await expect(page.locator('#banner')).toContainText('No serial port was chosen');
  await expect(page.locator('#connect')).toHaveText('Connect');
  await expect(page.locator('#connection')).toHaveText('Not connected');
  expect(await legend('gyro').allTextContents()).toEqual(['x: about the leg (e1)', 'y', 'z']);
  expect(errors).toEqual([]);
});
