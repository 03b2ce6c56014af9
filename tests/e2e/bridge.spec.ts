// "Bridge": the page's WebSocketLink against the real bridge (web/server/bridge.ts --sim), which
// forwards the virtual sensor paced in real time; then the bridge stops and the banner offers Reconnect.
import { spawn, type ChildProcess } from 'node:child_process';
import { join } from 'node:path';
import { createInterface } from 'node:readline';
import { expect, test } from '@playwright/test';
import { openPage, readHook, watchErrors } from './helpers.ts';
import { REPO_ROOT, SHOTS_DIR, maxAbsDiff, walkSamplesE123 } from './recordings.ts';

function startBridge(): Promise<{ child: ChildProcess; url: string }> {
  const child = spawn(process.execPath, ['--import', 'tsx', join('server', 'bridge.ts'), '--sim', '--port', '0'], {
    cwd: join(REPO_ROOT, 'web'),
    stdio: ['ignore', 'pipe', 'ignore'],
  });
  return new Promise((resolve, reject) => {
    createInterface({ input: child.stdout! }).once('line', (url) => resolve({ child, url }));
    child.once('exit', (code) => reject(new Error(`the bridge exited (${code})`)));
  });
}

test('the bridge forwards the virtual sensor; when it stops, a banner offers Reconnect', async ({ page }) => {
  test.setTimeout(45_000);
  const errors = watchErrors(page);
  const { child, url } = await startBridge();
  try {
    await openPage(page);
    await page.locator('#source-kind').selectOption('websocket');
    await expect(page.locator('#bridge-url')).toBeVisible();
    await expect(page.locator('#baud')).toBeHidden();
    await page.locator('#bridge-url').fill(url);
    await page.locator('#connect').click();
    await expect(page.locator('#connection')).toHaveText('Connected to the bridge');
    await expect(page.locator('p#source')).toHaveText(`Bridge at ${url}`);
    await page.waitForFunction(() => window.__pitatto!.samples() > 150, null, { timeout: 15_000 });
    const hook = await readHook(page);
    expect(hook.stats.crcErrors).toBe(0);
    expect(hook.stats.lost).toBe(0);
    await page.screenshot({ path: join(SHOTS_DIR, 'bridge-connected.png') });

    // the bridge goes away
    child.kill('SIGTERM');
    const banner = page.locator('#banner');
    await expect(banner).toContainText('The bridge closed the connection');
    await expect(page.locator('#connection')).toHaveAttribute('data-state', 'lost');
    await expect(page.locator('#banner-action')).toHaveText('Reconnect');
    // what was shown is pitatto-sim's walk (the bridge ran a few seconds: within the recorded 10 s)
    const end = await readHook(page);
    expect(walkSamplesE123().some((e) => maxAbsDiff(e, end.lastE123!) <= 1e-9), 'the last attitude is one of pitatto-sim\'s').toBe(true);

    // nothing listens there any more: Reconnect fails in words, and nothing is stuck
    await page.locator('#banner-action').click();
    await expect(banner).toContainText('Nothing answered at');
    await expect(page.locator('#connection')).toHaveAttribute('data-state', 'idle');
    await expect(page.locator('#connect')).toBeEnabled();
    expect(errors.filter((e) => !e.includes('WebSocket connection to'))).toEqual([]);
  } finally {
    child.kill('SIGKILL');
  }
});
