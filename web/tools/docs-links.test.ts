// The Markdown in the repository is the manual: every relative link in it must lead to a file
// that is there, and every #anchor to a heading of that file (GitHub's heading slugs).
import { execFileSync } from 'node:child_process';
import { existsSync, readFileSync, statSync } from 'node:fs';
import { dirname, join, resolve } from 'node:path';
import { describe, expect, it } from 'vitest';

const ROOT = resolve(import.meta.dirname, '../..');

/** GitHub's anchor for a heading: lower case, markup and punctuation dropped, spaces to hyphens. */
function headingSlug(heading: string): string {
  return heading
    .replace(/`/g, '')
    .replace(/\[([^\]]*)\]\([^)]*\)/g, '$1')
    .replace(/[*_]/g, '')
    .trim()
    .toLowerCase()
    .replace(/[^\p{L}\p{N}\s-]/gu, '')
    .replace(/\s/g, '-');
}

/** The anchors of a Markdown text: its headings' slugs, a repeated one numbered as GitHub does. */
function anchorsOf(text: string): Set<string> {
  const seen = new Map<string, number>();
  const out = new Set<string>();
  let fenced = false;
  for (const line of text.split('\n')) {
    if (/^\s*```/.test(line)) fenced = !fenced;
    const m = !fenced && /^#{1,6}\s+(.*?)\s*#*\s*$/.exec(line);
    if (!m) continue;
    const slug = headingSlug(m[1]);
    const n = seen.get(slug) ?? 0;
    seen.set(slug, n + 1);
    out.add(n === 0 ? slug : `${slug}-${n}`);
  }
  return out;
}

/** The relative link targets of a Markdown text (outside code), with their line numbers. */
function linksOf(text: string): { line: number; target: string }[] {
  const out: { line: number; target: string }[] = [];
  let fenced = false;
  text.split('\n').forEach((raw, k) => {
    if (/^\s*```/.test(raw)) fenced = !fenced;
    if (fenced) return;
    const line = raw.replace(/`[^`]*`/g, '');
    for (const m of line.matchAll(/\]\(([^)\s]+)(?:\s+"[^"]*")?\)/g)) {
      const target = m[1];
      if (/^[a-z][a-z0-9+.-]*:/i.test(target)) continue; // https:, mailto: …
      out.push({ line: k + 1, target });
    }
  });
  return out;
}

describe('headingSlug', () => {
  const cases: { heading: string; slug: string; why: string }[] = [
    { heading: 'Quick start', slug: 'quick-start', why: 'words joined by hyphens, lower case' },
    { heading: 'Arduino IDE (Uno or Nano, MPU-6050)', slug: 'arduino-ide-uno-or-nano-mpu-6050', why: 'brackets and commas dropped, hyphens kept' },
    { heading: 'Sessions: share links and exports', slug: 'sessions-share-links-and-exports', why: 'a colon is dropped' },
    { heading: 'The `npm test` suites', slug: 'the-npm-test-suites', why: 'code spans keep their text' },
    { heading: 'Gait analysis: method and limits', slug: 'gait-analysis-method-and-limits', why: 'the README links to this one' },
    { heading: 'E123 — the attitude', slug: 'e123--the-attitude', why: 'a dash is dropped but both spaces stay (GitHub gives two hyphens)' },
  ];
  it.each(cases)('$why', ({ heading, slug }) => expect(headingSlug(heading)).toBe(slug));
});

const files = execFileSync('git', ['ls-files', '*.md'], { cwd: ROOT, encoding: 'utf8' }).split('\n').filter((f) => f && !f.includes('node_modules'));

describe('relative links in the Markdown lead somewhere', () => {
  it('finds the Markdown files', () => expect(files).toContain('README.md'));
  it.each(files)('%s', (file) => {
    const text = readFileSync(join(ROOT, file), 'utf8');
    const broken: string[] = [];
    for (const { line, target } of linksOf(text)) {
      const [path, anchor] = target.split('#', 2) as [string, string | undefined];
      const to = path === '' ? join(ROOT, file) : resolve(ROOT, dirname(file), decodeURI(path));
      if (!existsSync(to)) {
        broken.push(`${file}:${line}: ${target}: no such file`);
        continue;
      }
      if (anchor === undefined || !to.endsWith('.md') || statSync(to).isDirectory()) continue;
      if (!anchorsOf(readFileSync(to, 'utf8')).has(anchor.toLowerCase())) broken.push(`${file}:${line}: ${target}: no heading with that anchor`);
    }
    expect(broken, 'fix the link or the heading').toEqual([]);
  });
});
