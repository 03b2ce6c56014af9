// The 3D view's controls: the camera presets put the camera along their documented direction
// (read through window.__pitatto.camera()), and the leg sizes change the drawn boxes, the
// picture, and are kept for the next visit.
import { join } from 'node:path';
import { expect, test, type Page } from '@playwright/test';
import { framesPass, openPage, pixelStats, watchErrors } from './helpers.ts';
import { SHOTS_DIR } from './recordings.ts';

/** World directions from the target to the camera (testHook.ts: +Y = x₀ up, +Z = y₀ forward, +X = z₀). */
const presetCases = [
  { preset: 'front', dir: [0, 0, 1], why: 'Front looks at the leg from ahead: along y₀ (forward), world +Z' },
  { preset: 'side', dir: [1, 0, 0], why: 'Side looks along the sensor z axis at rest, world +X' },
  { preset: 'top', dir: [0, 1, 0], why: 'Top looks down along x₀ (up the shank at rest), world +Y' },
  // after another preset, so a preset that did nothing (camera left where it was) fails
  { preset: 'front', dir: [0, 0, 1], why: 'a preset moves the camera from wherever it is, not only from home' },
];

async function cameraDir(page: Page): Promise<number[]> {
  const pose = await page.evaluate(() => window.__pitatto!.camera());
  expect(pose).not.toBeNull();
  const d = [pose![0] - pose![3], pose![1] - pose![4], pose![2] - pose![5]];
  const n = Math.hypot(d[0], d[1], d[2]);
  return d.map((x) => x / n);
}

test('camera presets move the camera to their documented directions', async ({ page }) => {
  const errors = watchErrors(page);
  await openPage(page);
  const home = await cameraDir(page);
  for (const c of presetCases) {
    await test.step(`${c.preset}: ${c.why}`, async () => {
      const button = page.locator(`#camera-${c.preset}`);
      await expect(button).toBeVisible();
      const box = (await button.boundingBox())!;
      // large touch targets
      expect(box.height).toBeGreaterThanOrEqual(44);
      await button.click();
      const dir = await cameraDir(page);
      for (let k = 0; k < 3; k++) expect(Math.abs(dir[k] - c.dir[k]), `${c.preset} axis ${k}: ${dir.join(', ')}`).toBeLessThan(0.01);
    });
  }
  // the home view is none of the presets, so the first case could not pass by the camera staying put
  expect(Math.abs(home[2] - 1)).toBeGreaterThan(0.1);
  await page.locator('#reset-view').click();
  const back = await cameraDir(page);
  for (let k = 0; k < 3; k++) expect(back[k]).toBeCloseTo(home[k], 3);
  expect(errors).toEqual([]);
});

test('the presets and leg sizes speak Japanese after the language switch', async ({ page }) => {
  await openPage(page);
  await page.locator('#lang').click();
  await expect(page.locator('#camera-front')).toHaveText('正面');
  await expect(page.locator('#camera-top')).toHaveText('上');
  await expect(page.locator('label[for="shank-length"] span')).toHaveText('すね (cm)');
  await page.locator('#lang').click();
  await expect(page.locator('#camera-side')).toHaveText('Side');
});

const legCases = [
  { shank_cm: '50', foot_cm: '30', shank_m: 0.5, foot_m: 0.3, why: 'a tall adult: both boxes grow to the typed sizes' },
  { shank_cm: '20', foot_cm: '15', shank_m: 0.2, foot_m: 0.15, why: 'a child: both boxes shrink' },
  { shank_cm: '900', foot_cm: '1', shank_m: 0.2, foot_m: 0.15, why: 'out of range: ignored, the last valid sizes stay' },
];

test('leg sizes change the drawn boxes and the picture, and are kept', async ({ page }) => {
  const errors = watchErrors(page);
  await page.goto('/');
  await page.evaluate(() => localStorage.removeItem('pitatto.leg'));
  await openPage(page);
  await page.locator('#camera-side').click();
  const before = await page.evaluate(() => window.__pitatto!.leg());
  expect(before!.shank_m[0]).toBeCloseTo(0.34, 6);
  expect(before!.foot_m[1]).toBeCloseTo(0.26, 6);
  const canvas = page.locator('#viewport canvas');
  let shot = await canvas.screenshot();
  for (const c of legCases) {
    await test.step(c.why, async () => {
      await page.locator('#shank-length').fill(c.shank_cm);
      await page.locator('#foot-length').fill(c.foot_cm);
      const leg = await page.evaluate(() => window.__pitatto!.leg());
      // along e1 the shank box is its length; along e2 the foot box is its length
      expect(leg!.shank_m[0]).toBeCloseTo(c.shank_m, 6);
      expect(leg!.foot_m[1]).toBeCloseTo(c.foot_m, 6);
      await framesPass(page, 2); // the redraw the change asked for, on screen
      const next = await canvas.screenshot({ path: join(SHOTS_DIR, `leg-${c.shank_cm}.png`) });
      const px = await pixelStats(page, next, shot);
      if (c.shank_cm === '900') expect(px.changed, 'an ignored size draws nothing new').toBe(0);
      else expect(px.changed, 'the picture changed').toBeGreaterThan(0.005);
      shot = next;
    });
  }
  await page.reload();
  await page.waitForFunction(() => window.__pitatto?.ready === true);
  await expect(page.locator('#shank-length')).toHaveValue('20');
  const kept = await page.evaluate(() => window.__pitatto!.leg());
  expect(kept!.shank_m[0]).toBeCloseTo(0.2, 6);
  expect(kept!.foot_m[1]).toBeCloseTo(0.15, 6);
  expect(errors).toEqual([]);
});
