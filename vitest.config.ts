import { defineConfig } from 'vitest/config';

// Two projects: fast unit tests in Node, and browser tests that drive Debian's Chromium through
// playwright-core against `vite preview` of the built app (tests/browser/harness.ts).
export default defineConfig({
  test: {
    projects: [
      {
        test: {
          name: 'unit',
          include: ['tests/unit/**/*.test.ts'],
          environment: 'node',
          testTimeout: 60_000,
        },
      },
      {
        test: {
          name: 'browser',
          include: ['tests/browser/**/*.test.ts'],
          environment: 'node',
          testTimeout: 120_000,
          hookTimeout: 120_000,
          // A poll waits for a state the page reaches after events, renders or a worker's reply;
          // on a loaded machine with software WebGL that takes seconds, not Vitest's default 1 s.
          // A poll that passes returns as soon as it does, so only a failure waits this long.
          expect: { poll: { timeout: 15_000 } },
          fileParallelism: false,
        },
      },
    ],
  },
});
