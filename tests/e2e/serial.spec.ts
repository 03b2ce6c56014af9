// "Connect sensor" over Web Serial, with a stand-in port (fakeSerial.ts) that replays the virtual
// sensor's bytes; the page's own link, decoder and view run above it.
import { readFileSync } from 'node:fs';
import { join } from 'node:path';
import { expect, test, type Page } from '@playwright/test';
import { installFakeSerial, type FakeSerialConfig, type FakeSerialState } from './fakeSerial.ts';
import { framesPass, openPage, pixelStats, readHook, watchErrors } from './helpers.ts';
import { SHOTS_DIR, maxAbsDiff, recording } from './recordings.ts';

/** Reads of at most 64 bytes: they cut frames anywhere. The pace follows the baud rate. */
const CHUNKING = { chunkBytes: 64 };

/** Injects the stand-in port, replaying the virtual sensor's walk (read here: setup wrote it). */
async function withFakePort(page: Page, cfg: Partial<FakeSerialConfig> = {}): Promise<void> {
  const bytes_b64 = readFileSync(recording('walk-twist').path).toString('base64');
  await page.addInitScript(installFakeSerial, { bytes_b64, ...CHUNKING, ...cfg });
}

async function portState(page: Page): Promise<FakeSerialState> {
  return page.evaluate(() => (window as unknown as { __fakeSerial: { state: FakeSerialState } }).__fakeSerial.state);
}

test('connects at the chosen baud rate, decodes every byte, and an unplug shows the banner', async ({ page }) => {
  test.setTimeout(45_000);
  const walk = recording('walk-twist');
  const errors = watchErrors(page);
  await withFakePort(page);
  await openPage(page);
  // not the default, to see the choice reach open(); fast, so the whole walk arrives in ~2 s
  await page.locator('#baud').selectOption('230400');
  await page.locator('#connect').click();

  await expect(page.locator('#connection')).toHaveAttribute('data-state', 'connected');
  await expect(page.locator('#connection')).toContainText('230400');
  expect((await portState(page)).calls.slice(0, 2)).toEqual(['requestPort', 'open 230400']);
  // while connected, a second port cannot be opened and the baud rate is fixed
  await expect(page.locator('#connect')).toBeDisabled();
  await expect(page.locator('#baud')).toBeDisabled();
  await expect(page.locator('#disconnect')).toBeEnabled();

  // every byte arrives in small chunks; the page decodes all of them as the CLI does
  // (the walk ends with an info frame after its last sample: wait for the bytes, not the samples)
  await page.waitForFunction((n) => window.__pitatto!.stats().bytes === n, walk.expected.totals.bytes, { timeout: 30_000 });
  const port = await portState(page);
  expect(port.delivered).toBe(port.total);
  const hook = await readHook(page);
  expect(hook.stats.bytes).toBe(walk.expected.totals.bytes);
  expect(hook.stats.frames).toBe(walk.expected.totals.frames);
  expect(hook.samples).toBe(walk.expected.totals.samples);
  expect(hook.stats.lost).toBe(0);
  expect(hook.stats.crcErrors).toBe(0);
  expect(maxAbsDiff(hook.lastE123!, walk.expected.lastE123!)).toBeLessThanOrEqual(1e-6);
  await expect(page.locator('[data-field="samples"]')).toHaveText(String(walk.expected.totals.samples));
  await page.screenshot({ path: join(SHOTS_DIR, 'serial-connected.png') });
  // the live plots hold the last 10 s of device time: the whole 10 s walk
  await page.waitForFunction((n) => window.__pitatto!.plotPoints() === n, walk.expected.totals.samples);
  const plots = page.locator('#plots');
  await expect(plots.locator('canvas')).toHaveCount(2);
  await expect(plots.locator('[data-plot="gyro"] .u-legend')).toContainText('x: about the leg (e1)');
  await expect(plots.locator('[data-plot="angles"] .u-legend')).toContainText('roll about the leg (e1)');
  const plotShot = await plots.locator('[data-plot="gyro"] canvas').screenshot({ path: join(SHOTS_DIR, 'plots-gyro.png') });
  const px = await pixelStats(page, plotShot);
  expect(px.red, 'the heavy red line: the rate about the leg').toBeGreaterThan(px.green);

  // the cable comes out
  await page.evaluate(() => (window as unknown as { __fakeSerial: { unplug(): void } }).__fakeSerial.unplug());
  const banner = page.locator('#banner');
  await expect(banner).toBeVisible();
  await expect(banner).toContainText('went away');
  await expect(banner).toHaveAttribute('data-tone', 'error');
  await expect(page.locator('#connection')).toHaveAttribute('data-state', 'lost');
  await page.screenshot({ path: join(SHOTS_DIR, 'serial-unplugged.png') });
  // not stuck: the user can connect again, there is nothing left to disconnect
  await expect(page.locator('#connect')).toBeEnabled();
  await expect(page.locator('#disconnect')).toBeDisabled();
  expect((await portState(page)).calls.at(-1), 'the page closes the port it lost').toBe('close');
  // the last attitude stays on screen
  expect((await readHook(page)).lastE123).toEqual(hook.lastE123);
  // one click reconnects (the chooser again: a serial port that went away is a new port), same baud rate
  await expect(page.locator('#banner-action')).toHaveText('Reconnect');
  await page.locator('#banner-action').click();
  await expect(page.locator('#connection')).toHaveAttribute('data-state', 'connected');
  await expect(banner).toBeHidden();
  expect((await portState(page)).calls.slice(-2)).toEqual(['requestPort', 'open 230400']);
  await page.locator('#disconnect').click();
  await expect(page.locator('#connection')).toHaveAttribute('data-state', 'idle');
  expect(errors).toEqual([]);
});

test('Disconnect stops reading and closes the port', async ({ page }) => {
  const walk = recording('walk-twist');
  const errors = watchErrors(page);
  await withFakePort(page);
  await openPage(page);
  await page.locator('#connect').click();
  await page.waitForFunction(() => window.__pitatto!.samples() > 50);
  await page.locator('#disconnect').click();
  await expect(page.locator('#connection')).toHaveAttribute('data-state', 'idle');
  await expect(page.locator('#connection')).toHaveText('Disconnected');
  await expect(page.locator('#banner')).toBeHidden();
  const port = await portState(page);
  expect(port.calls).toEqual(['requestPort', 'open 115200', 'close']);
  const shown = (await readHook(page)).samples;
  await framesPass(page, 20);
  expect((await readHook(page)).samples, 'nothing is decoded after Disconnect').toBe(shown);
  expect(shown).toBeLessThan(walk.expected.totals.samples);
  await expect(page.locator('#connect')).toBeEnabled();
  await expect(page.locator('#baud')).toBeEnabled();
  expect(errors).toEqual([]);
});

test('garbage on the line: the counters rise, a banner says so, the view keeps the last good attitude', async ({ page }) => {
  const rec = recording('good-then-noise');
  const errors = watchErrors(page);
  await page.addInitScript(installFakeSerial, { bytes_b64: readFileSync(rec.path).toString('base64'), ...CHUNKING });
  await openPage(page);
  await page.locator('#connect').click();
  await expect(page.locator('#connection')).toHaveAttribute('data-state', 'connected');
  const banner = page.locator('#banner');
  await expect(banner).toContainText('damaged data', { timeout: 15_000 });
  await expect(banner).toHaveAttribute('data-tone', 'error');
  await page.waitForFunction((n) => window.__pitatto!.stats().resyncs >= n, rec.expected.totals.resyncs, { timeout: 15_000 });
  await page.screenshot({ path: join(SHOTS_DIR, 'serial-garbage.png') });
  const hook = await readHook(page);
  // exactly what `cli decode` counted on the same bytes, and the last good attitude on screen
  expect(hook.stats.resyncs).toBe(rec.expected.totals.resyncs);
  expect(hook.stats.crcErrors).toBe(rec.expected.totals.crc_errors);
  expect(hook.samples).toBe(rec.expected.totals.samples);
  expect(maxAbsDiff(hook.lastE123!, rec.expected.lastE123!)).toBeLessThanOrEqual(1e-6);
  await expect(page.locator('[data-field="resyncs"]')).toHaveText(String(rec.expected.totals.resyncs));
  // the link itself is still up: the noise is the device's, not a disconnect
  await expect(page.locator('#connection')).toHaveAttribute('data-state', 'connected');
  // when the damage stops, the banner goes
  await expect(banner).toBeHidden({ timeout: 5_000 });
  expect(errors).toEqual([]);
});

const failureCases = [
  {
    name: 'chooser cancelled',
    cfg: { requestError: 'NotFoundError' },
    tone: 'info',
    text: 'No serial port was chosen',
    why: 'closing the chooser is a normal choice: a plain note, no alarm, and Connect works again',
  },
  {
    name: 'access blocked',
    cfg: { requestError: 'SecurityError' },
    tone: 'error',
    text: 'did not allow access',
    why: 'a permissions policy or a denied permission must be explained, not leave a spinner',
  },
  {
    name: 'port busy',
    cfg: { openError: 'NetworkError' },
    tone: 'error',
    text: 'Could not open the serial port',
    why: 'another program (a serial monitor) holding the port is the most common failure',
  },
];

for (const c of failureCases) {
  test(`a failed connect explains itself and leaves the page usable: ${c.name}`, async ({ page }) => {
    test.info().annotations.push({ type: 'why', description: c.why });
    const errors = watchErrors(page);
    await withFakePort(page, c.cfg);
    await openPage(page);
    await page.locator('#connect').click();
    const banner = page.locator('#banner');
    await expect(banner).toBeVisible();
    await expect(banner).toContainText(c.text);
    await expect(banner).toHaveAttribute('data-tone', c.tone);
    await expect(page.locator('#connection')).toHaveAttribute('data-state', 'idle');
    await expect(page.locator('#connect')).toBeEnabled();
    await expect(page.locator('#open')).toBeEnabled();
    await expect(page.locator('#disconnect')).toBeDisabled();
    expect((await readHook(page)).samples).toBe(0);
    expect(errors).toEqual([]);
  });
}
