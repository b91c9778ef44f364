// ESLint for the whole repo (flat config). Formatting is Prettier's (.prettierrc.json), folder
// boundaries and import cycles are dependency-cruiser's (.dependency-cruiser.cjs); this file holds
// the rules that catch bugs, with typescript-eslint's type-aware set, and the import style.
// Every rule turned off below says why; a `// eslint-disable-next-line` in code must say why too.
import js from '@eslint/js';
import prettier from 'eslint-config-prettier';
import simpleImportSort from 'eslint-plugin-simple-import-sort';
import globals from 'globals';
import tseslint from 'typescript-eslint';

import sinew from './scripts/lint/import-extensions.js';

export default tseslint.config(
  {
    ignores: ['dist/', 'public/', 'node_modules/', 'tests/browser/__output__/', 'bench/out/', 'anatomy-src/'],
  },
  js.configs.recommended,
  ...tseslint.configs.recommendedTypeChecked,
  {
    languageOptions: {
      parserOptions: { projectService: true, tsconfigRootDir: import.meta.dirname },
      globals: { ...globals.browser, ...globals.node },
    },
    linterOptions: { reportUnusedDisableDirectives: 'error' },
    plugins: { 'simple-import-sort': simpleImportSort, sinew },
    rules: {
      // Import order and extension style, decided once and fixed by `npm run format`.
      'simple-import-sort/imports': 'error',
      'simple-import-sort/exports': 'error',
      'sinew/import-extensions': 'error',
      '@typescript-eslint/consistent-type-imports': ['error', { fixStyle: 'inline-type-imports' }],
      '@typescript-eslint/no-import-type-side-effects': 'error',

      // Real bugs: kept at error (they are in recommendedTypeChecked; named here so they stay).
      '@typescript-eslint/no-floating-promises': 'error',
      '@typescript-eslint/no-misused-promises': 'error',
      '@typescript-eslint/await-thenable': 'error',
      // The AMC scanner throws a plain ScanFailure carrier (no stack capture on the hot path; it is
      // caught in the same file and turned into a ParseError).
      '@typescript-eslint/only-throw-error': [
        'error',
        { allow: [{ from: 'file', name: 'ScanFailure', path: 'src/formats/amc.ts' }] },
      ],
      'no-constant-condition': ['error', { checkLoops: false }],
      // Rejecting with the reason as received (an unknown caught value) is right; new rejections
      // still must be Errors.
      '@typescript-eslint/prefer-promise-reject-errors': ['error', { allowThrowingUnknown: true }],

      // Off, with reasons:
      // - require-await: an `async` function without `await` is a correct way to return a promise
      //   (fakes of async interfaces, API methods that may await later); it finds no bugs here.
      '@typescript-eslint/require-await': 'off',
      // - no-useless-assignment: flags the last `out[w++] = x` of the sequential buffer writers, an
      //   idiom of the packed-buffer code; unused variables are still caught by no-unused-vars.
      'no-useless-assignment': 'off',

      // Unused names are errors, except `_`-prefixed ones (callbacks and overrides must take a
      // parameter they do not read; `_x` says so).
      '@typescript-eslint/no-unused-vars': [
        'error',
        { argsIgnorePattern: '^_', varsIgnorePattern: '^_', caughtErrors: 'none', ignoreRestSiblings: true },
      ],
    },
  },
  {
    // Tests and benchmarks read untyped page state (page.evaluate bodies, CustomEvent details),
    // tamper with parsed JSON fixtures on purpose, and Vitest's asymmetric matchers (expect.any,
    // expect.closeTo) are typed `any`; `expect(obj.fn)` passes methods unbound on purpose.
    files: ['tests/**/*.ts', 'bench/**/*.ts'],
    rules: {
      '@typescript-eslint/no-explicit-any': 'off',
      '@typescript-eslint/no-unsafe-call': 'off',
      '@typescript-eslint/no-unsafe-return': 'off',
      '@typescript-eslint/no-unsafe-assignment': 'off',
      '@typescript-eslint/no-unsafe-member-access': 'off',
      '@typescript-eslint/no-unsafe-argument': 'off',
      '@typescript-eslint/unbound-method': 'off',
    },
  },
  {
    // Small functions in the product: none over 100 lines of code (blank and comment lines not
    // counted; a nested function's lines count in its parent too, and it is checked on its own).
    // 100 is about two screens of code, and room for a per-frame hot loop written out (V8 boxes
    // doubles passed to calls it does not inline; the longest, in src/muscles, fit). A mixin
    // (`function XFeature(Base) { abstract class ... }` in src/embed/features) is as long as its
    // class: it carries an `eslint-disable-next-line max-lines-per-function`, which silences the
    // report on that line only, so each of its methods is still checked.
    // Off for tests, benches and scripts: a describe() callback or a bench suite is a list of
    // cases or steps, long by nature, and the build scripts run offline, once.
    files: ['src/**/*.ts'],
    rules: { 'max-lines-per-function': ['error', { max: 100, skipBlankLines: true, skipComments: true }] },
  },
  {
    // src/workers alone creates Workers (one place owns their lifetime and transfer protocol).
    files: ['src/**/*.ts'],
    ignores: ['src/workers/**'],
    rules: {
      'no-restricted-syntax': [
        'error',
        {
          selector: 'NewExpression[callee.name=/^(Worker|SharedWorker)$/]',
          message: 'Only src/workers creates Workers.',
        },
      ],
    },
  },
  {
    // The pure core runs unchanged in Node, a worker and the page. tsconfig.core.json keeps the DOM
    // out; these are the worker-only globals that lib still declares.
    files: ['src/{formats,kinematics,anatomy,muscles,skin}/**/*.ts'],
    rules: {
      'no-restricted-globals': [
        'error',
        ...['self', 'postMessage', 'importScripts', 'location', 'navigator', 'onmessage', 'close', 'fetch'].map(
          (name) => ({ name, message: 'The pure core uses no worker or page globals (it also runs in Node).' }),
        ),
      ],
    },
  },
  {
    // Plain JS config and lint files: no type information for them.
    files: ['**/*.js', '**/*.cjs', '**/*.mjs'],
    ...tseslint.configs.disableTypeChecked,
  },
  prettier,
);
