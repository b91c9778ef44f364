import { defineConfig } from 'vite';
import { resolve } from 'node:path';

// One config for the app, the embed page and the widget module.
// assetsInlineLimit 0: the ffmpeg core and the anatomy asset must stay separate, lazily fetched files
// (inlined as data: URLs they would bloat the first load and defeat self-hosting checks).
export default defineConfig({
  base: './',
  build: {
    target: 'es2022',
    assetsInlineLimit: 0,
    sourcemap: true,
    rollupOptions: {
      input: {
        main: resolve(import.meta.dirname, 'index.html'),
      },
    },
  },
  worker: { format: 'es' },
  server: { port: 5173 },
  preview: { port: 4173 },
});
