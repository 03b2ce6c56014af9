// Opening a recording replays it at its device timestamps; damaged bytes are counted and never
// cost the last good attitude. The oracle is the CLI's decode of the same file (global-setup.ts).
import { join } from 'node:path';
import { expect, test } from '@playwright/test';
import { connectionState, framesPass, openPage, openRecording, pixelStats, readHook, waitForReplayEnd, watchErrors } from './helpers.ts';
import { SHOTS_DIR, maxAbsDiff, recording } from './recordings.ts';

/** Tolerance on E123 against the CLI: both print the decoder's f64 values, so they agree far below it. */
const E123_TOL = 1e-6;

test('a recording of the virtual sensor replays in real time and ends on its last sample', async ({ page }) => {
  test.setTimeout(60_000);
  const rec = recording('walk-twist');
  const x = rec.expected;
  expect(x.totals.samples, 'the recording has samples').toBeGreaterThan(100);
  const duration_s = x.lastSampleT! - x.firstSampleT!;
  const errors = watchErrors(page);
  await openPage(page);
  const canvas = page.locator('#viewport canvas');

  const started = Date.now();
  await openRecording(page, rec.path);
  await expect(page.locator('#connection')).toHaveAttribute('data-state', 'playing');
  await expect(page.locator('#disconnect')).toBeEnabled();

  // the attitude on screen moves while the walk plays (the virtual sensor stands for 3 s, then
  // walks): two moments 1.5 s apart in the walk, by the count of samples shown
  const rate_hz = (x.totals.samples - 1) / duration_s;
  const shownAt = (t_s: number) => Math.round(t_s * rate_hz);
  const attitudeAt = async (t_s: number) => {
    const e = await page.waitForFunction((n) => window.__pitatto!.samples() >= n && window.__pitatto!.lastE123(), shownAt(t_s), { timeout: 15_000 });
    return (await e.jsonValue()) as number[];
  };
  const earlyE123 = await attitudeAt(4);
  const early = await canvas.screenshot({ path: join(SHOTS_DIR, 'replay-1.png') });
  const laterE123 = await attitudeAt(5.5);
  const shownLater = (await readHook(page)).samples;
  const later = await canvas.screenshot({ path: join(SHOTS_DIR, 'replay-2.png') });
  const px = await pixelStats(page, later, early);
  expect(px.changed!, 'share of the view that changed between two moments of the walk').toBeGreaterThan(0.003);
  expect(maxAbsDiff(laterE123, earlyE123), 'the attitude itself changed').toBeGreaterThan(0.05);
  // real time, not as fast as possible: 5.5 s in, only part of the file has been shown
  expect(shownLater).toBeLessThan(x.totals.samples * 0.8);

  await waitForReplayEnd(page, (duration_s + 15) * 1000);
  const elapsed_s = (Date.now() - started) / 1000;
  await page.screenshot({ path: join(SHOTS_DIR, 'replay-end.png') });
  // played at the device's pace: not faster than the recording, and not much slower
  expect(elapsed_s).toBeGreaterThan(duration_s * 0.95);
  expect(elapsed_s).toBeLessThan(duration_s + 8);

  const end = await readHook(page);
  expect(end.stats.frames).toBe(x.totals.frames);
  expect(end.stats.samples).toBe(x.totals.samples);
  expect(end.samples).toBe(x.totals.samples);
  expect(end.stats.lost).toBe(0);
  expect(end.stats.crcErrors).toBe(0);
  expect(end.stats.resyncs).toBe(x.totals.resyncs);
  expect(end.lastE123).not.toBeNull();
  expect(maxAbsDiff(end.lastE123!, x.lastE123!)).toBeLessThanOrEqual(E123_TOL);

  // the panel says the same as the hook, and what the device said about itself
  await expect(page.locator('[data-field="frames"]')).toHaveText(String(x.totals.frames));
  await expect(page.locator('[data-field="samples"]')).toHaveText(String(x.totals.samples));
  await expect(page.locator('[data-field="lost"]')).toHaveText('0');
  if (x.info) {
    await expect(page.locator('[data-field="firmware"]')).toHaveText(x.info.firmware);
    await expect(page.locator('[data-field="nominal"]')).toHaveText(`${x.info.rate_hz} Hz`);
    // the measured rate is the nominal one, give or take 2 %
    const rate = Number.parseFloat((await page.locator('[data-field="rate"]').textContent()) ?? '');
    expect(Math.abs(rate - x.info.rate_hz) / x.info.rate_hz).toBeLessThan(0.02);
  }
  // the device's last event, in words (kinds read as the CLI names them, e.g. sensor_fault)
  if (x.lastEventKind) await expect(page.locator('[data-field="event"]')).toContainText(x.lastEventKind.replace('_', ' '));
  await expect(page.locator('#disconnect')).toBeDisabled();
  expect(errors).toEqual([]);
});

test('stopping a replay halts it where it is and frees the controls', async ({ page }) => {
  const rec = recording('walk-twist');
  await openPage(page);
  await openRecording(page, rec.path);
  await page.waitForFunction(() => window.__pitatto!.samples() > 50);
  await page.locator('#disconnect').click();
  await expect(page.locator('#connection')).toHaveAttribute('data-state', 'idle');
  const stopped = await readHook(page);
  await framesPass(page, 30);
  const after = await readHook(page);
  expect(after.samples, 'no sample is shown after stopping').toBe(stopped.samples);
  expect(after.samples).toBeLessThan(rec.expected.totals.samples);
  // the last attitude stays on screen
  expect(after.lastE123).toEqual(stopped.lastE123);
  await expect(page.locator('#disconnect')).toBeDisabled();
  await expect(page.locator('#open')).toBeEnabled();
});

const damagedCases = [
  {
    name: 'good-then-noise' as const,
    why: 'random bytes after a clean stream (a radio link picking up noise) must only raise counters',
  },
  {
    name: 'flipped-bytes' as const,
    why: 'frames with one changed byte each must fail their CRC, one resync each, and never be shown',
  },
  {
    name: 'noise-only' as const,
    why: 'a file that is not a recording at all: no attitude appears, nothing crashes',
  },
];

for (const c of damagedCases) {
  test(`damaged bytes are counted and the last good attitude stays: ${c.name}`, async ({ page }) => {
    test.info().annotations.push({ type: 'why', description: c.why });
    const rec = recording(c.name);
    const x = rec.expected;
    const errors = watchErrors(page);
    await openPage(page);
    await openRecording(page, rec.path);
    await waitForReplayEnd(page, 20_000);
    await page.locator('#viewport canvas').screenshot({ path: join(SHOTS_DIR, `damaged-${c.name}.png`) });

    const end = await readHook(page);
    expect(end.ready).toBe(true);
    // the damage was seen and counted as the decoder's own CLI counted it
    expect(end.stats.resyncs).toBeGreaterThan(0);
    expect(end.stats.resyncs).toBe(x.totals.resyncs);
    expect(end.stats.crcErrors).toBe(x.totals.crc_errors);
    expect(end.stats.frames).toBe(x.totals.frames);
    expect(end.samples).toBe(x.totals.samples);
    if (c.name === 'flipped-bytes') expect(end.stats.crcErrors).toBeGreaterThan(0);
    if (x.lastE123) {
      expect(maxAbsDiff(end.lastE123!, x.lastE123)).toBeLessThanOrEqual(E123_TOL);
    } else {
      expect(end.lastE123).toBeNull();
    }
    await expect(page.locator('[data-field="resyncs"]')).toHaveText(String(x.totals.resyncs));
    await expect(page.locator('[data-field="crc"]')).toHaveText(String(x.totals.crc_errors));
    expect(await connectionState(page)).toBe('finished');
    // the page still works: a clean recording opens after the damaged one
    await openRecording(page, recording('walk-twist').path);
    await expect(page.locator('#connection')).toHaveAttribute('data-state', 'playing');
    await page.waitForFunction(() => window.__pitatto!.samples() > 0);
    expect((await readHook(page)).stats.crcErrors, 'a new session starts with fresh counters').toBe(0);
    expect(errors).toEqual([]);
  });
}
