// The layering rules of docs/architecture.md that concern the gyro library, checked on the
// sources: only core.ts imports the generated bindings; gyro/ imports neither view/, app/ nor
// three; and gyro/ type-checks without the DOM (its tsconfig has no "DOM" lib).
import { spawn } from 'node:child_process';
import { readdirSync, readFileSync, statSync } from 'node:fs';
import { join, relative } from 'node:path';
import { describe, expect, it } from 'vitest';
import { repoRoot } from './helpers.ts';

const web = join(repoRoot, 'web');

function sources(dir: string): string[] {
  const out: string[] = [];
  for (const name of readdirSync(dir)) {
    const path = join(dir, name);
    if (name === 'node_modules' || name === 'wasm') continue; // wasm/: the generated bindings themselves
    if (statSync(path).isDirectory()) out.push(...sources(path));
    else if (/\.(ts|tsx|js|mjs)$/.test(name)) out.push(path);
  }
  return out;
}

function imports(file: string): string[] {
  const text = readFileSync(file, 'utf8');
  return [...text.matchAll(/(?:import|export)[^'"]*?from\s*['"]([^'"]+)['"]|import\(\s*['"]([^'"]+)['"]\s*\)/g)].map((m) => m[1] ?? m[2]!);
}

describe('layering', () => {
  it('only src/gyro/core.ts imports the generated WASM bindings', () => {
    const importers = [...sources(join(web, 'src')), ...sources(join(web, 'cli'))]
      .filter((f) => imports(f).some((s) => /wasm\/pitatto_core(\.js)?$/.test(s)))
      .map((f) => relative(web, f));
    expect(importers).toEqual(['src/gyro/core.ts']);
  });

  it('src/gyro imports neither view/, app/ nor three.js', () => {
    const bad = sources(join(web, 'src', 'gyro')).flatMap((f) =>
      imports(f).filter((s) => /(^|\/)(view|app)(\/|$)|^three($|\/)/.test(s)).map((s) => `${relative(web, f)}: ${s}`));
    expect(bad).toEqual([]);
  });
});

// three tsc runs, side by side
describe.concurrent('type-check', () => {
  const tsc = join(web, 'node_modules', 'typescript', 'bin', 'tsc');
  // (why, project)
  it.for([
    ['the gyro library without the DOM', 'src/gyro'],
    ['its tests, in Node', 'src/gyro/test'],
    ['the CLI, in Node', 'cli'],
  ])('%s (tsc -p %s)', { timeout: 120_000 }, async ([, project], { expect }) => {
    const { code, output } = await new Promise<{ code: number | null; output: string }>((resolve) => {
      const child = spawn(process.execPath, [tsc, '-p', project!], { cwd: web });
      let output = '';
      child.stdout.on('data', (d) => (output += d));
      child.stderr.on('data', (d) => (output += d));
      child.on('close', (code) => resolve({ code, output }));
    });
    expect(output).toBe('');
    expect(code).toBe(0);
  });
});
