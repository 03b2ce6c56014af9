// A Vite plugin that writes dist/sw.js: tools/sw.js with the build's file list (every emitted
// file, index.html and the public folder's files; no source maps) and a version made from their
// names and index.html, so any change to the app makes a new worker and a new cache.
import { createHash } from 'node:crypto';
import { readFileSync, readdirSync, statSync } from 'node:fs';
import { join, relative, sep } from 'node:path';
import { fileURLToPath } from 'node:url';

const TEMPLATE = fileURLToPath(new URL('./sw.js', import.meta.url));

function publicFiles(dir, root = dir) {
  const out = [];
  for (const name of readdirSync(dir)) {
    const p = join(dir, name);
    if (statSync(p).isDirectory()) out.push(...publicFiles(p, root));
    else out.push(relative(root, p).split(sep).join('/'));
  }
  return out;
}

/** @returns {import('vite').Plugin} */
export function serviceWorker() {
  let publicDir = '';
  return {
    name: 'pitatto-service-worker',
    apply: 'build',
    enforce: 'post',
    configResolved(config) {
      publicDir = config.publicDir;
    },
    generateBundle(_options, bundle) {
      const files = new Set(['./', 'index.html']);
      const hash = createHash('sha256');
      for (const [name, item] of Object.entries(bundle)) {
        if (name.endsWith('.map')) continue;
        files.add(name);
        if (name === 'index.html' && item.type === 'asset') hash.update(String(item.source));
      }
      if (publicDir) for (const f of publicFiles(publicDir)) if (f !== 'sw.js') files.add(f);
      const list = [...files].sort();
      hash.update(list.join('\n'));
      const source = readFileSync(TEMPLATE, 'utf8')
        .replace('__PITATTO_VERSION__', hash.digest('hex').slice(0, 16))
        .replace('__PITATTO_PRECACHE__', JSON.stringify(list, null, 2));
      this.emitFile({ type: 'asset', fileName: 'sw.js', source });
    },
  };
}
