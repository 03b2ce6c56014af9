// The replay says where the attitude is uncertain (web/src/app/replay/ReplayUncertainty.ts): the
// virtual sensor's walk with 2 s of samples lost in mid-walk, as a session with raw samples, is
// imported and replayed; once its offline reconstruction is ready, the band under the scrub bar
// marks the stretch after the gap and nothing else, and the status line says "uncertain here"
// there and not on a calm stretch, in English and in Japanese. The oracle is the core's own
// uncertainty of the same samples (as stored: float32), computed here in Node.
import { spawnSync } from 'node:child_process';
import { readFileSync, writeFileSync } from 'node:fs';
import { join } from 'node:path';
import { expect, test, type Page } from '@playwright/test';
import { sessionToJson } from '../../web/src/gyro/session/json-file.ts';
import type { Session } from '../../web/src/gyro/session/schema.ts';
import { loadCoreSync, reconstructUncertainty, uncertainStretches, UNCERTAINTY_STRIDE } from '../../web/src/gyro/index.ts';
import { watchErrors } from './helpers.ts';
import { DATA_DIR, e123OfQuat, REPO_ROOT, SHOTS_DIR } from './recordings.ts';

const SIM = join(REPO_ROOT, 'firmware', 'build', 'pitatto-sim');
/** The walk: stand 3 s, then walking; the samples in [GAP_FROM_S, GAP_TO_S) are lost. */
const SECONDS = 24;
const GAP_FROM_S = 8;
const GAP_TO_S = 10;
/** The page's limit and joining (ReplayUncertainty.ts). */
const LIMIT_DEG = 2;
const JOIN_S = 0.5;

interface Walk {
  session: Session;
  file: string;
  /** The core's offline inclination std per sample, deg. */
  sigma: number[];
  /** Its stretches over the limit, as device times from the first sample, s. */
  marks: { from_s: number; to_s: number }[];
}

let walk: Walk;

test.beforeAll(() => {
  const r = spawnSync(SIM, ['--scenario', 'walk-normal', '--seconds', String(SECONDS), '--format', 'csv'], { encoding: 'utf8', maxBuffer: 64 * 1024 * 1024 });
  if (r.status !== 0) throw new Error(`pitatto-sim failed: ${r.stderr}`);
  const lines = r.stdout.trim().split('\n');
  const head = lines[0].split(',');
  const [ti, qw, gx, ax] = ['t', 'qw', 'gx', 'ax'].map((n) => head.indexOf(n));
  const t_s: number[] = [], e123: number[] = [], gyro: number[] = [], accel: number[] = [];
  for (const line of lines.slice(1)) {
    const v = line.split(',').map(Number);
    if (v[ti] >= GAP_FROM_S && v[ti] < GAP_TO_S) continue; // the radio lost these
    t_s.push(v[ti]);
    e123.push(...e123OfQuat(v.slice(qw, qw + 4)));
    gyro.push(...v.slice(gx, gx + 3));
    accel.push(...v.slice(ax, ax + 3));
  }
  const n = t_s.length;
  const session: Session = {
    meta: {
      id: 'uncertainty-spec', name: 'walk with a gap', createdAt_ms: Date.UTC(2026, 0, 1), duration_s: t_s[n - 1] - t_s[0],
      sampleCount: n, bytes: 0, sensor: null, source: 'demo', marks: [], gaps: [], version: 1,
    },
    samples: {
      count: n, t_s: Float64Array.from(t_s), e123: Float32Array.from(e123),
      gyro_rad_s: Float32Array.from(gyro), accel_m_s2: Float32Array.from(accel), status: new Uint8Array(n),
    },
  };
  const file = join(DATA_DIR, 'uncertainty-spec.pitatto.json');
  writeFileSync(file, sessionToJson(session));
  loadCoreSync(readFileSync(join(REPO_ROOT, 'web', 'src', 'gyro', 'wasm', 'pitatto_core_bg.wasm')));
  const s = session.samples;
  const u = reconstructUncertainty(s.t_s, Float64Array.from(s.gyro_rad_s!), Float64Array.from(s.accel_m_s2!), 'offline');
  const sigma = Array.from({ length: n }, (_, k) => u[k * UNCERTAINTY_STRIDE]);
  const rate = (n - 1) / (t_s[n - 1] - t_s[0]);
  const marks = uncertainStretches(Float32Array.from(sigma), LIMIT_DEG, 1, Math.round(JOIN_S * rate)).map((m) => ({
    from_s: t_s[m.from] - t_s[0],
    to_s: t_s[m.to] - t_s[0],
  }));
  walk = { session, file, sigma, marks };
});

/** A std as the page prints it: float32 (as it comes from its worker), to a tenth of a degree. */
function shown(deg: number): string {
  return (Math.round(10 * Math.fround(deg)) / 10).toFixed(1);
}

async function frameIndex(page: Page): Promise<number> {
  return page.evaluate(() => window.__pitatto!.replay()!.index);
}

/** The first frame at or after device time `t` (s, absolute, as the simulator's). */
function frameAt(t: number): number {
  return walk.session.samples.t_s.findIndex((x) => x >= t);
}

/** Moves the scrub bar to frame `i` the way a user does. */
async function scrubTo(page: Page, i: number): Promise<void> {
  await page.locator('#replay-scrub').fill(String(i));
  await expect.poll(() => frameIndex(page)).toBe(i);
}

test('the replay marks where the attitude is uncertain (after a gap) and not where it is calm', async ({ page }) => {
  test.setTimeout(60_000);
  // the oracle itself: one stretch, from the first sample after the gap, and calm before it
  expect(walk.marks.length, 'the core marks one stretch').toBe(1);
  const after = frameAt(GAP_TO_S);
  expect(walk.marks[0].from_s, 'it starts at the gap').toBeCloseTo(walk.session.samples.t_s[after] - walk.session.samples.t_s[0], 6);
  const calm = frameAt(6);
  expect(walk.sigma[calm], 'walking before the gap is calm').toBeLessThan(LIMIT_DEG / 2);

  const errors = watchErrors(page);
  await page.goto('/');
  await page.waitForFunction(() => window.__pitatto?.ready === true, null, { timeout: 20_000 });
  await page.locator('#library > summary').click();
  await page.locator('#lib-file').setInputFiles(walk.file);
  await page.locator('#lib-list li', { hasText: 'walk with a gap' }).locator('button[data-action="open"]').click();
  await page.waitForFunction(() => (window.__pitatto!.replay()?.count ?? 0) > 0, null, { timeout: 10_000 });
  if (await page.evaluate(() => window.__pitatto!.replay()!.playing)) await page.locator('#replay-play').click();
  await expect.poll(() => page.evaluate(() => window.__pitatto!.replay()!.playing), { message: 'paused' }).toBe(false);
  await expect.poll(() => page.evaluate(() => window.__pitatto!.replay()!.offline), { message: 'the offline reconstruction finishes' }).toBe('ready');
  const band = page.locator('#replay-uncertain-band');
  await expect(band).toHaveAttribute('data-state', 'ready', { timeout: 20_000 });

  // the band: the core's stretches, placed by time
  const marks = band.locator('.replay-uncertain-mark');
  await expect(marks).toHaveCount(walk.marks.length);
  for (let i = 0; i < walk.marks.length; i++) {
    expect(Number(await marks.nth(i).getAttribute('data-from-s')), `mark ${i} from`).toBeCloseTo(walk.marks[i].from_s, 2);
    expect(Number(await marks.nth(i).getAttribute('data-to-s')), `mark ${i} to`).toBeCloseTo(walk.marks[i].to_s, 2);
  }
  // and where it is drawn: the mark starts where the gap is along the bar
  const bar = await band.boundingBox();
  const mark = await marks.first().boundingBox();
  const duration = walk.session.meta.duration_s;
  expect(bar && mark, 'the band and its mark are on screen').toBeTruthy();
  expect(Math.abs((mark!.x - bar!.x) / bar!.width - walk.marks[0].from_s / duration), 'the mark sits at the gap along the bar').toBeLessThan(0.01);

  // the status line: uncertain after the gap, with the core's figure and why
  const line = page.locator('#replay-uncertain');
  const inside = frameAt(GAP_TO_S + 1);
  await scrubTo(page, inside);
  await expect(line).toHaveAttribute('data-uncertain', 'true');
  await expect(line).toContainText(`Reconstructed attitude uncertain here: ±${shown(walk.sigma[inside])}°`);
  await expect(line).toContainText('after a gap in the data');
  await page.screenshot({ path: join(SHOTS_DIR, 'uncertainty-after-gap.png') });
  // and not on the calm stretch before it
  await scrubTo(page, calm);
  await expect(line).toHaveAttribute('data-uncertain', 'false');
  await expect(line).toContainText(`Reconstructed attitude within ±${shown(walk.sigma[calm])}° here`);
  await expect(line).toContainText('1 stretch(es) marked under the bar');
  await expect(line).not.toContainText('uncertain here');

  // in Japanese, too
  await page.locator('#lang').click();
  await expect(page.locator('html')).toHaveAttribute('lang', 'ja');
  await expect(line).toContainText(`再構成した姿勢はここでは ±${shown(walk.sigma[calm])}° 以内です`);
  await scrubTo(page, inside);
  await expect(line).toContainText(`再構成した姿勢はここでは不確かです：±${shown(walk.sigma[inside])}°`);
  await expect(line).toContainText('データの欠落の後');
  expect(errors).toEqual([]);
});
