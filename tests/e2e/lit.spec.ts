// The 3D view's LitMaterial (web/src/view/LitMaterial.ts) draws what three.js's
// MeshStandardMaterial draws under the same lights: each of the view's materials, on boxes and
// on an arrow's curved shaft and cone, in nine orientations, drawn both ways in Debian's Chromium
// (SwiftShader, no multisampling, as the page draws there) and compared pixel by pixel. A control
// row changes one parameter on the standard side only, so a comparison that sees nothing fails.
import { spawnSync } from 'node:child_process';
import { mkdtempSync, readFileSync, rmSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { extname, join } from 'node:path';
import { expect, test } from '@playwright/test';
import type { LitCase, LitResult } from '../../web/src/view/test/lit-page/litPage.ts';
import { watchErrors } from './helpers.ts';
import { REPO_ROOT } from './recordings.ts';

const WEB = join(REPO_ROOT, 'web');
const PAGE_ROOT = join(WEB, 'src', 'view', 'test', 'lit-page');
/** The page is served by the test itself (page.route), at an address no server listens on. */
const ORIGIN = 'http://lit-page.test';

// the materials of view/LegModel.ts and view/AxisArrow.ts
const cases: (LitCase & { same: boolean; why: string })[] = [
  { name: 'skin', geometry: 'box', material: { color: 0xd9c6b0, roughness: 0.85 }, same: true, why: 'the shank: matte, most of the picture' },
  { name: 'shoe', geometry: 'box', material: { color: 0x5b6472, roughness: 0.7 }, same: true, why: 'the foot: darker, a little less rough' },
  { name: 'case', geometry: 'box', material: { color: 0x2b2f36, roughness: 0.35, metalness: 0.2 }, same: true, why: 'the sensor case: metalness and a sharper highlight' },
  { name: 'arrow', geometry: 'arrow', material: { color: 0xd93025, roughness: 0.45, metalness: 0.05 }, same: true, why: 'an arrow: curved faces, where the normal\'s change across a pixel widens the highlight' },
  { name: 'ghost', geometry: 'arrow', material: { color: 0x1a66d9, roughness: 0.45, metalness: 0.05, opacity: 0.4 }, same: true, why: 'a ghost arrow: see-through, blended over the background' },
  { name: 'control', geometry: 'box', material: { color: 0x2b2f36, roughness: 0.35, metalness: 0.2 }, standard: { metalness: 0 }, same: false, why: 'control: a different metalness must show, or the comparison proves nothing' },
];

const TYPES: Record<string, string> = { '.html': 'text/html', '.js': 'text/javascript' };

test('LitMaterial draws what MeshStandardMaterial draws under the view\'s lights', async ({ page }) => {
  test.setTimeout(120_000);
  const out = mkdtempSync(join(tmpdir(), 'pitatto-lit-'));
  try {
    const b = spawnSync(process.execPath, [join(WEB, 'node_modules', 'vite', 'bin', 'vite.js'), 'build', PAGE_ROOT, '--outDir', out, '--base', './', '--logLevel', 'warn', '--emptyOutDir'], { cwd: PAGE_ROOT, encoding: 'utf8' });
    expect(b.status, `the comparison page builds: ${b.stderr}`).toBe(0);
    await page.route(`${ORIGIN}/**`, (route) => {
      const path = new URL(route.request().url()).pathname;
      const file = join(out, path === '/' ? 'index.html' : path);
      return route.fulfill({ body: readFileSync(file), contentType: TYPES[extname(file)] ?? 'application/octet-stream' });
    });
    const errors = watchErrors(page);
    await page.goto(`${ORIGIN}/`);
    await page.waitForFunction(() => typeof (window as unknown as { __lit?: unknown }).__lit === 'function');
    const results = await page.evaluate((c) => (window as unknown as { __lit: (c: LitCase[]) => LitResult[] }).__lit(c), cases.map(({ name, geometry, material, standard }) => ({ name, geometry, material, standard })));
    for (const [i, c] of cases.entries()) {
      const r = results[i]!;
      const what = `${c.name} (${c.why}): max ${r.maxDiff}/255, ${(100 * r.differing).toFixed(3)} % of pixels differ, meshes cover ${(100 * r.covered).toFixed(1)} %`;
      console.log(`[lit e2e] ${what}`);
      expect(r.covered, `${what}: the meshes are on screen`).toBeGreaterThan(0.03);
      if (c.same) {
        expect(r.maxDiff, what).toBeLessThanOrEqual(2);
        expect(r.differing, what).toBeLessThanOrEqual(0.001);
      } else {
        // ten times the share the rows above may differ by
        expect(r.differing, what).toBeGreaterThan(0.01);
      }
    }
    expect(errors).toEqual([]);
  } finally {
    rmSync(out, { recursive: true, force: true });
  }
});
