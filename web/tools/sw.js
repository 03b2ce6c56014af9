// Pitatto's service worker (template: tools/service-worker.mjs fills in VERSION and PRECACHE at
// `vite build` and writes dist/sw.js). It keeps the app shell, the WASM modules, the demo device
// and the icons in one cache per build, so the page opens and replays stored sessions with the
// network off after its first visit.
//   Serving (ignoring Vary: a module script asks with an Origin header the precache request had not): cache first for every precached file (the build's files are named by their content
//   hash, so a cached copy is never stale within a version); a page navigation gets the cached
//   index.html; anything else goes to the network.
//   Updates: the browser fetches sw.js on each visit; a new build installs beside the old one and
//   waits. The page offers "Reload" (it never reloads by itself: a recording may be running); on
//   that the new worker takes over, the page reloads, and the old build's cache is deleted.
//   It never claims an open page: the first visit runs from the network, later ones from the cache.
/* eslint-env serviceworker */
const VERSION = '__PITATTO_VERSION__';
/** Paths relative to the worker's scope (the page's folder). */
const PRECACHE = __PITATTO_PRECACHE__;
const CACHE = `pitatto-${VERSION}`;
const scope = new URL(self.registration.scope);
const INDEX = new URL('index.html', scope).href;

self.addEventListener('install', (event) => {
  event.waitUntil(
    caches.open(CACHE).then((cache) => cache.addAll(PRECACHE.map((p) => new Request(new URL(p, scope).href, { cache: 'reload' })))),
  );
});

self.addEventListener('activate', (event) => {
  event.waitUntil(
    caches.keys().then((keys) => Promise.all(keys.filter((k) => k.startsWith('pitatto-') && k !== CACHE).map((k) => caches.delete(k)))),
  );
});

self.addEventListener('message', (event) => {
  if (event.data && event.data.type === 'skip-waiting') self.skipWaiting();
});

self.addEventListener('fetch', (event) => {
  const req = event.request;
  if (req.method !== 'GET') return;
  const url = new URL(req.url);
  if (url.origin !== scope.origin || !url.pathname.startsWith(scope.pathname)) return;
  if (req.mode === 'navigate') {
    event.respondWith(
      caches.open(CACHE).then(async (cache) => (await cache.match(INDEX, { ignoreVary: true })) ?? fetch(req)),
    );
    return;
  }
  event.respondWith(
    caches.open(CACHE).then(async (cache) => (await cache.match(req, { ignoreSearch: true, ignoreVary: true })) ?? fetch(req)),
  );
});
