// The page: `vite` serves web/ on :5173 for development; `vite build` writes web/dist, which
// `vite preview` serves on :5173 too. The WASM decoder (web/src/gyro/wasm/) is an asset of the
// bundle in both, served as application/wasm.
import { fileURLToPath } from 'node:url';
import { defineConfig } from 'vite';

const root = fileURLToPath(new URL('.', import.meta.url));

export default defineConfig({
  root,
  // relative asset URLs: the built page also works from a sub-path (e.g. a project's GitHub Pages)
  base: './',
  publicDir: 'public',
  build: {
    outDir: 'dist',
    emptyOutDir: true,
    target: 'es2022',
    // the decoder is small; never inline it as a data: URL
    assetsInlineLimit: (file) => (file.endsWith('.wasm') ? false : undefined),
    chunkSizeWarningLimit: 700,
  },
  server: { port: 5173, strictPort: true },
  preview: { port: 5173, strictPort: true },
});
