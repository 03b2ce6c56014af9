// Classroom live (issue 8): the room server (web/server/room/) serves the production build under
// its strict CSP; a teacher's page publishes the demo device to a room; two viewers (one at phone
// size) watch it move, each with its own viewpoint; the teacher's commands reach both; a
// tokenless publish is refused; the source stopping shows "sensor disconnected"; a server
// restart brings a viewer back by itself.
import { spawn, type ChildProcess } from 'node:child_process';
import { mkdtempSync, rmSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { join } from 'node:path';
import { createInterface } from 'node:readline';
import { expect, test, type Browser, type Page } from '@playwright/test';
import { encodeShareFragment } from '../../web/src/gyro/session/share-link.ts';
import { framesPass, watchErrors } from './helpers.ts';
import { REPO_ROOT, SHOTS_DIR } from './recordings.ts';

/** The build Playwright's web server made (playwright.config.ts). */
const DIST = join(REPO_ROOT, 'web', process.env.PITATTO_E2E_DIST ?? 'dist');

interface RoomServer {
  child: ChildProcess;
  base: string;
  code: string;
}

/** The room servers' private state (teacher link, rooms' secret) in a folder of this run's own. */
const STATE_DIR = mkdtempSync(join(tmpdir(), 'pitatto-room-e2e-state-'));

function startRoom(args: string[]): Promise<RoomServer> {
  const child = spawn(process.execPath, ['--import', 'tsx', join('server', 'room', 'main.ts'), '--host', '127.0.0.1', '--dist', DIST, '--state-dir', STATE_DIR, ...args], {
    cwd: join(REPO_ROOT, 'web'),
    stdio: ['ignore', 'pipe', 'ignore'],
  });
  const want = args.includes('--sim') ? 2 : 1;
  return new Promise((resolve, reject) => {
    const lines: string[] = [];
    createInterface({ input: child.stdout! }).on('line', (line) => {
      lines.push(line);
      if (lines.length === want) resolve({ child, base: lines[0]!, code: (lines[1] ?? '').replace(/^room /, '') });
    });
    child.once('exit', (code) => reject(new Error(`the room server exited (${code})`)));
  });
}

function stopRoom(s: RoomServer | undefined): Promise<void> {
  if (!s || s.child.exitCode !== null) return Promise.resolve();
  return new Promise((r) => {
    s.child.once('exit', () => r());
    s.child.kill('SIGTERM');
  });
}

async function ready(page: Page): Promise<void> {
  await page.waitForFunction(() => window.__pitatto?.ready === true, null, { timeout: 20_000 });
}

async function viewer(browser: Browser, url: string, viewport: { width: number; height: number }, mobile = false): Promise<Page> {
  const context = await browser.newContext({ viewport, isMobile: mobile, hasTouch: mobile });
  const page = await context.newPage();
  await page.goto(url);
  await ready(page);
  return page;
}

const camera = (page: Page): Promise<number[]> => page.evaluate(() => window.__pitatto!.camera()!);
const samples = (page: Page): Promise<number> => page.evaluate(() => window.__pitatto!.samples());
const attitude = (page: Page): Promise<number[]> => page.evaluate(() => window.__pitatto!.lastE123()!);
const differ = (a: number[], b: number[]): boolean => a.some((v, i) => Math.abs(v - b[i]!) > 1e-3);

test('a teacher publishes the demo; two viewers watch it move, each from its own viewpoint; a tokenless publish is refused', async ({ browser }) => {
  test.setTimeout(150_000);
  const server = await startRoom(['--port', '0', '--state', 'none']);
  try {
    const teacherContext = await browser.newContext();
    const teacher = await teacherContext.newPage();
    const errors = watchErrors(teacher);
    await teacher.goto(server.base);
    await ready(teacher);
    await teacher.locator('#classroom summary').click();
    await teacher.locator('#room-start').click();
    await expect(teacher.locator('#room-code')).toHaveAttribute('data-code', /^[2-9A-HJKMNP-Z]{6}$/);
    const code = (await teacher.locator('#room-code').getAttribute('data-code'))!;
    await expect(teacher.locator('#room-qr svg')).toBeVisible();
    const link = (await teacher.locator('#room-link').getAttribute('href'))!;
    expect(link).toMatch(new RegExp(`#room=${code}$`));
    // the teacher's token is nowhere on the page
    const token = await teacher.evaluate(() => JSON.parse(sessionStorage.getItem('pitatto.room')!).token as string);
    expect(await teacher.content()).not.toContain(token);
    expect(link).not.toContain(token);

    await teacher.locator('#source-kind').selectOption('demo');
    await teacher.locator('#connect').click();
    await expect(teacher.locator('#connection')).toHaveAttribute('data-state', 'connected');

    const viewUrl = `${server.base}#room=${code}`;
    const a = await viewer(browser, viewUrl, { width: 1280, height: 800 });
    const b = await viewer(browser, viewUrl, { width: 390, height: 844 }, true);
    errors.push(...watchErrors(a), ...watchErrors(b));
    for (const page of [a, b]) {
      await expect(page.locator('#room-bar')).toHaveAttribute('data-state', 'live');
      await expect(page.locator('section.controls')).toBeHidden();
      await page.waitForFunction(() => window.__pitatto!.samples() > 60, null, { timeout: 15_000 });
      // moving: the attitude changes. The demo's walk (seeded, the same every run) begins with 3 s
      // of standing; a fixed window could fall in it, so this waits for the change itself
      const e0 = await attitude(page);
      await expect.poll(async () => differ(e0, await attitude(page)), { message: 'the view moves', timeout: 15_000 }).toBe(true);
      await expect(page.locator('#room-latency')).toHaveAttribute('data-ms', /^\d+$/);
      await expect(page.locator('#room-lost')).toHaveAttribute('data-n', '0');
    }
    await expect(teacher.locator('#room-status')).toContainText('2 watching');
    await b.screenshot({ path: join(SHOTS_DIR, 'room-viewer-phone.png') });

    // one viewer's own viewpoint leaves the other's alone
    const camB = await camera(b);
    const camA = await camera(a);
    await a.locator('#camera-side').click();
    await expect.poll(async () => differ(await camera(a), camA)).toBe(true);
    expect(await camera(b)).toEqual(camB);

    // the teacher changes everyone's viewpoint: top, on both
    await teacher.locator('#room-view-top').click();
    for (const page of [a, b]) {
      await expect.poll(async () => {
        const [px, py, pz, tx, ty, tz] = await camera(page);
        return py! - ty! > 10 * (Math.abs(px! - tx!) + Math.abs(pz! - tz!));
      }).toBe(true);
    }
    // a mark reaches both
    await teacher.locator('#room-mark').click();
    for (const page of [a, b]) await expect(page.locator('#room-mark')).toHaveText('Mark: Mark 1');

    // a viewer without the token cannot publish (its socket is closed, 1008), nor command
    const refused = await b.evaluate(async (c) => {
      const url = location.href.replace(/^http/, 'ws').replace(/\/[^/]*$/, '/room');
      /** Joins as a viewer, sends `what`; the errors it got and its close code. */
      const attempt = (what: string | Uint8Array) => new Promise<string>((resolve) => {
        const ws = new WebSocket(url);
        ws.binaryType = 'arraybuffer';
        const errors: string[] = [];
        ws.onopen = () => ws.send(JSON.stringify({ type: 'join', code: c }));
        ws.onclose = (ev) => resolve(`${errors.join()} ${ev.code}`);
        ws.onmessage = (ev) => {
          if (typeof ev.data !== 'string') return;
          const m = JSON.parse(ev.data) as { type: string; error?: string };
          if (m.type === 'joined') ws.send(what);
          if (m.type !== 'error') return;
          errors.push(m.error!);
          if (typeof what === 'string') ws.close();
        };
      });
      return [await attempt(new Uint8Array([0x02, 0x01, 0x00])), await attempt(JSON.stringify({ type: 'view', preset: 'front' }))];
    }, code);
    expect(refused).toEqual(['not-allowed 1008', 'not-allowed 1005']);
    await framesPass(a, 20);
    const statsA = await a.evaluate(() => window.__pitatto!.stats());
    expect(statsA.crcErrors + statsA.rejects.cobs).toBe(0);
    // the refused 'front' changed nobody's camera: still top
    const [, py, , , ty] = await camera(a);
    expect(py! - ty!).toBeGreaterThan(0.5);

    // the source stops: every viewer says so, over a greyed view, rather than freezing
    await teacher.locator('#disconnect').click();
    for (const page of [a, b]) {
      await expect(page.locator('#room-bar')).toHaveAttribute('data-state', 'no-sensor');
      await expect(page.locator('#room-overlay')).toBeVisible();
      await expect(page.locator('#room-overlay')).toContainText('Sensor disconnected');
    }
    await b.screenshot({ path: join(SHOTS_DIR, 'room-viewer-no-sensor.png') });
    // and it comes back when the demo starts again
    await teacher.locator('#connect').click();
    for (const page of [a, b]) await expect(page.locator('#room-bar')).toHaveAttribute('data-state', 'live');

    // a synchronised replay: the teacher opens a session (a share link: 60 s turning about x₀) and replays it for everyone
    const n = 6000;
    const t_s = Float64Array.from({ length: n }, (_, i) => i / 100);
    const quat = new Float32Array(4 * n);
    for (let i = 0; i < n; i++) {
      quat[4 * i] = Math.cos(0.4 * t_s[i]!);
      quat[4 * i + 1] = Math.sin(0.4 * t_s[i]!);
    }
    const fragment = await encodeShareFragment({ name: 'class replay', t_s, quat });
    await teacher.evaluate((f) => (location.hash = `#share=${f}`), fragment);
    await teacher.waitForFunction(() => window.__pitatto!.replay()?.playing === true);
    await teacher.locator('#room-replay').click();
    for (const page of [a, b]) {
      await expect(page.locator('#room-bar')).toHaveAttribute('data-state', 'replay');
      const r = await page.evaluate(() => window.__pitatto!.replay());
      expect(r).toMatchObject({ name: 'class replay', playing: true, count: n });
    }
    // in step: the viewers' replay time is the teacher's, within a few frames' worth of delay
    const [tt, ta] = await Promise.all([teacher, a].map((p) => p.evaluate(() => window.__pitatto!.replay()!.t_s)));
    expect(Math.abs(tt! - ta!)).toBeLessThan(1);
    await teacher.locator('#room-replay-stop').click();
    // back to the room's live stream (live or not, as the teacher's source is)
    for (const page of [a, b]) {
      await expect(page.locator('#room-bar')).toHaveAttribute('data-state', /^(live|no-sensor)$/);
      await expect.poll(() => page.evaluate(() => window.__pitatto!.source())).toBe('room');
    }
    expect(errors).toEqual([]);
  } finally {
    await stopRoom(server);
  }
});

test('a room server restart: the viewer is back by itself within 5 s, without a reload', async ({ browser }) => {
  test.setTimeout(60_000);
  const dir = mkdtempSync(join(tmpdir(), 'pitatto-room-e2e-'));
  const state = join(dir, 'state.json');
  let server: RoomServer | undefined = await startRoom(['--sim', '--port', '0', '--state', state]);
  try {
    const port = new URL(server.base).port;
    const page = await viewer(browser, `${server.base}#room=${server.code}`, { width: 390, height: 844 }, true);
    const errors = watchErrors(page);
    await page.evaluate(() => ((window as unknown as { before: boolean }).before = true));
    await expect(page.locator('#room-bar')).toHaveAttribute('data-state', 'live');
    await stopRoom(server);
    await expect(page.locator('#room-bar')).toHaveAttribute('data-state', 'reconnecting');
    await expect(page.locator('#room-overlay')).toContainText('Reconnecting');
    server = await startRoom(['--sim', '--port', port, '--state', state]);
    const t0 = Date.now();
    const n0 = await samples(page);
    await expect(page.locator('#room-bar')).toHaveAttribute('data-state', 'live', { timeout: 5000 });
    await expect.poll(() => samples(page), { timeout: 5000 - (Date.now() - t0) }).toBeGreaterThan(n0 + 20);
    expect(Date.now() - t0).toBeLessThan(5000);
    expect(await page.evaluate(() => (window as unknown as { before?: boolean }).before)).toBe(true);
    // while the server was down the browser logged the failed sockets and, when the page's service
    // worker checked for an update then, its failed fetch: both expected, nothing else
    expect(errors.filter((e) => !e.includes('WebSocket connection to') && !e.includes('fetching the script'))).toEqual([]);
  } finally {
    await stopRoom(server);
    rmSync(dir, { recursive: true, force: true });
  }
});
