// Offline: registers the service worker (dist/sw.js, built by tools/service-worker.mjs) in the
// production build, and offers a reload when a new version has installed. It never reloads by
// itself; a recording in progress resumes after the reload anyway (RecordControls).

/** Registers ./sw.js; `onUpdate(apply)` is called when a new version waits; apply() switches and reloads. */
export function registerServiceWorker(onUpdate: (apply: () => void) => void): void {
  if (!import.meta.env.PROD || !('serviceWorker' in navigator) || !window.isSecureContext) return;
  const sw = navigator.serviceWorker;
  let reloading = false;
  let asked = false;
  sw.addEventListener('controllerchange', () => {
    if (!asked || reloading) return;
    reloading = true;
    location.reload();
  });
  const offer = (worker: ServiceWorker): void =>
    onUpdate(() => {
      asked = true;
      worker.postMessage({ type: 'skip-waiting' });
    });
  sw.register('./sw.js', { scope: './' }).then(
    (reg) => {
      if (reg.waiting && sw.controller) offer(reg.waiting);
      reg.addEventListener('updatefound', () => {
        const w = reg.installing;
        w?.addEventListener('statechange', () => {
          if (w.state === 'installed' && sw.controller) offer(w);
        });
      });
    },
    (err) => console.warn('[offline] no service worker:', err),
  );
}
