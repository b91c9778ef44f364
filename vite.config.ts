import { defineConfig } from 'vite';
import { resolve } from 'node:path';

// One config for the app, the embed page and the widget module.
// assetsInlineLimit 0: the ffmpeg core and the anatomy asset must stay separate, lazily fetched files
// (inlined as data: URLs they would bloat the first load and defeat self-hosting checks).

/**
 * `npm start` opens a browser tab only where one can be shown: on a headless machine (CI, SSH, a
 * container) xdg-open has nothing to open and the dev server should simply run and print its URL.
 */
function canOpenBrowser(): boolean {
  if (process.env.CI || process.env.SINEW_NO_OPEN) return false;
  if (process.platform === 'darwin' || process.platform === 'win32') return true;
  return Boolean(process.env.DISPLAY || process.env.WAYLAND_DISPLAY);
}

export default defineConfig({
  base: './',
  build: {
    target: 'es2022',
    assetsInlineLimit: 0,
    sourcemap: true,
    // three.js alone is ~600 kB minified; the app chunk is expected to be larger than Vite's 500 kB hint.
    chunkSizeWarningLimit: 1000,
    rollupOptions: {
      input: {
        main: resolve(import.meta.dirname, 'index.html'),
      },
    },
  },
  worker: { format: 'es' },
  server: { port: 5173, open: canOpenBrowser() },
  preview: { port: 4173 },
});
