// The Analysis panel (web/src/app/analysis/): a bundled demo session (the virtual sensor walking
// the paper's protocol) analysed by the core in a worker, then the step table, the strobe view
// (paper Figs. 6-7) and the twist plot (Fig. 8). The counts on screen are checked against the
// core's result through the test hook; clicking a step replays it in the main view; a session
// with no walking shows the core's finding. Also at phone size and in projector mode.
import { join } from 'node:path';
import { expect, test, type Page } from '@playwright/test';
import type { AnalysisSnapshot } from '../../web/src/app/analysis/index.ts';
import { openPage, pixelStats, watchErrors } from './helpers.ts';
import { SHOTS_DIR } from './recordings.ts';

/** Strobe frames per step (STROBE_FRAMES in figures.ts) and the two bouts of the paper's protocol. */
const STROBE_FRAMES = 8;

async function analysis(page: Page): Promise<AnalysisSnapshot> {
  return (await page.evaluate(() => window.__pitatto!.analysis()))!;
}

/** Opens the panel, picks a demo session and waits until the analysis and the strobe are done. */
async function openDemo(page: Page, id: string): Promise<AnalysisSnapshot> {
  if ((await page.locator('#analysis').getAttribute('hidden')) !== null) await page.locator('#analysis-tab').click();
  await expect(page.locator('#analysis')).toBeVisible();
  await page.locator('#analysis-demo').selectOption(id);
  await page.locator('#analysis-open-demo').click();
  await page.waitForFunction((want) => {
    const a = window.__pitatto?.analysis();
    return a && a.session === want && (a.state === 'done' || a.state === 'error');
  }, id, { timeout: 30_000 });
  return analysis(page);
}

test('demo session: the core\'s steps fill the table, the strobe and the plot; a step click replays it', async ({ page }) => {
  test.setTimeout(90_000);
  const errors = watchErrors(page);
  await openPage(page);
  const a = await openDemo(page, 'demo-twist-10');
  expect(a.state).toBe('done');

  // the paper's protocol: two walking bouts, about 13 kept steps each (15 strides less the first and last)
  expect(a.bouts).toBeGreaterThanOrEqual(2);
  expect(a.steps).toBeGreaterThan(10);
  const rows = page.locator('#analysis-steps tr[data-step]');
  await expect(rows).toHaveCount(a.steps);
  expect(a.rows).toBe(a.steps);
  await expect(page.locator('.analysis-timeline .bout')).toHaveCount(a.bouts);

  // the strobe: one row of frames for each compared bout, drawn with real pixels and the blue top face
  expect(a.strobeFrames).toBe(2 * STROBE_FRAMES);
  const strobe = page.locator('.analysis-strobe canvas');
  await expect(strobe).toBeVisible();
  const shot = await strobe.screenshot({ path: join(SHOTS_DIR, 'analysis-strobe.png') });
  const px = await pixelStats(page, shot);
  expect(px.drawn, 'share of the strobe covered by the legs').toBeGreaterThan(0.03);
  expect(px.blue, 'pixels of the blue top faces').toBeGreaterThan(200);

  // the twist plot: every step of both bouts and their two means
  expect(a.plotSeries).toBeGreaterThan(a.steps);
  await expect(page.locator('.analysis-plot canvas').first()).toBeVisible();
  await expect(page.locator('.analysis-compare')).toContainText('Bout 1 against bout 2');
  await page.locator('#analysis').screenshot({ path: join(SHOTS_DIR, 'analysis-desktop.png') });

  // normalised by stride: the same lines on a percent axis
  await page.locator('#analysis-align').selectOption('stride');
  expect((await analysis(page)).plotSeries).toBe(a.plotSeries);

  // the compared bouts can be chosen (and swapped): the core compares bout 2 against bout 1
  await page.locator('#analysis-bout-b').selectOption('0');
  await page.locator('#analysis-bout-a').selectOption('1');
  await expect(page.locator('.analysis-compare')).toContainText('Bout 2 against bout 1');
  await page.waitForFunction(() => window.__pitatto!.analysis()!.state === 'done', null, { timeout: 30_000 });

  // a step click: the main view replays that session from just before the step's toe-off
  const row = rows.nth(3);
  const toeOff_s = Number(await row.locator('td').nth(2).textContent());
  const clicked_ms = Date.now();
  await row.click();
  const replay = await page.waitForFunction(() => window.__pitatto!.replay(), null, { timeout: 10_000 });
  const r = (await replay.jsonValue()) as { name: string; t_s: number; speed: number; playing: boolean };
  const played_s = r.playing ? ((Date.now() - clicked_ms) / 1000) * r.speed + 0.05 : 0.05;
  expect(r.name).toContain('twisting walk');
  expect(r.t_s, 'the replay starts 0.3 s before the toe-off').toBeGreaterThanOrEqual(toeOff_s - 0.3 - 0.02);
  expect(r.t_s, '(and may have played on since)').toBeLessThanOrEqual(toeOff_s - 0.3 + played_s);
  await expect(row).toHaveClass(/shown/);

  // "Analyse this session": the session open in the replay, analysed again, gives the same steps
  await expect(page.locator('#analysis-current')).toBeEnabled();
  await page.locator('#analysis-current').click();
  await page.waitForFunction(() => window.__pitatto!.analysis()!.state === 'done', null, { timeout: 30_000 });
  expect((await analysis(page)).steps).toBe(a.steps);

  // projector mode: the panel stays, in large type
  await page.locator('#projector').click();
  await expect(page.locator('#analysis-steps')).toBeVisible();
  await page.locator('#projector').click();
  expect(errors).toEqual([]);
});

test('a session with no walking shows the core\'s finding, not empty figures; in Japanese too', async ({ page }) => {
  test.setTimeout(60_000);
  const errors = watchErrors(page);
  await openPage(page);
  const a = await openDemo(page, 'demo-standstill');
  expect(a.state).toBe('done');
  expect(a.bouts).toBe(0);
  expect(a.steps).toBe(0);
  expect(a.findings.join(' ').toLowerCase()).toContain('no walking bouts found');
  await expect(page.locator('.analysis-findings li', { hasText: /no walking bouts found/i })).toBeVisible();
  await expect(page.locator('.analysis-body')).toBeHidden();
  expect(a.strobeFrames).toBe(0);

  await page.locator('#lang').click();
  await expect(page.locator('#analysis-title')).toHaveText('歩行分析');
  await expect(page.locator('.analysis-findings li', { hasText: '歩行区間が見つかりませんでした。' })).toBeVisible();
  await page.locator('#lang').click();
  expect(errors).toEqual([]);
});

test('phone, 390x844: the panel fits the width, the table scrolls inside it, the strobe draws', async ({ browser }) => {
  test.setTimeout(90_000);
  const context = await browser.newContext({ viewport: { width: 390, height: 844 }, deviceScaleFactor: 2, hasTouch: true, isMobile: true });
  const page = await context.newPage();
  const errors = watchErrors(page);
  try {
    await openPage(page);
    const a = await openDemo(page, 'demo-twist-5');
    expect(a.state).toBe('done');
    await expect(page.locator('#analysis-steps tr[data-step]')).toHaveCount(a.steps);
    const overflow = await page.evaluate(() => document.documentElement.scrollWidth - window.innerWidth);
    expect(overflow, 'the page does not scroll sideways').toBeLessThanOrEqual(1);
    const box = (await page.locator('.analysis-strobe').boundingBox())!;
    expect(box.width).toBeLessThanOrEqual(390);
    const shot = await page.locator('.analysis-strobe canvas').screenshot({ path: join(SHOTS_DIR, 'analysis-phone-strobe.png') });
    expect((await pixelStats(page, shot)).drawn).toBeGreaterThan(0.02);
    await page.locator('#analysis').screenshot({ path: join(SHOTS_DIR, 'analysis-phone.png') });
    expect(errors).toEqual([]);
  } finally {
    await context.close();
  }
});
