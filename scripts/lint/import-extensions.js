// One import-extension style for the repo, fixable with --fix: relative imports of TypeScript
// modules name the file as it is on disk (`./clock.ts`, `../formats/index.ts`). With
// `allowImportingTsExtensions` + `verbatimModuleSyntax` that is what tsc, Vite, Vitest, tsx and
// Node's own type stripping all resolve the same way, and a reader sees which file is meant.
import { existsSync, statSync } from 'node:fs';
import { dirname, resolve } from 'node:path';

const isFile = (p) => existsSync(p) && statSync(p).isFile();

/** The specifier with `.ts` added (or `.js` swapped), or null when it is already right or not ours. */
function fixedSpecifier(spec, fromFile) {
  if (!spec.startsWith('./') && !spec.startsWith('../')) return null;
  if (/\.(ts|json|css|html|wasm|png|svg|glsl)(\?.*)?$/.test(spec) || spec.includes('?')) return null;
  const base = resolve(dirname(fromFile), spec);
  if (spec.endsWith('.js') && isFile(base.slice(0, -3) + '.ts')) return spec.slice(0, -3) + '.ts';
  if (isFile(base + '.ts')) return spec + '.ts';
  if (isFile(resolve(base, 'index.ts'))) return spec.replace(/\/?$/, '/index.ts');
  return null;
}

export const importExtensions = {
  meta: {
    type: 'suggestion',
    fixable: 'code',
    docs: { description: 'Relative imports name the .ts file they mean' },
    messages: { ext: "Import '{{spec}}' as '{{fixed}}' (relative imports carry the .ts extension)." },
    schema: [],
  },
  create(context) {
    const check = (source) => {
      if (!source || source.type !== 'Literal' || typeof source.value !== 'string') return;
      const fixed = fixedSpecifier(source.value, context.filename);
      if (fixed === null) return;
      context.report({
        node: source,
        messageId: 'ext',
        data: { spec: source.value, fixed },
        fix: (fixer) => fixer.replaceText(source, `'${fixed}'`),
      });
    };
    return {
      ImportDeclaration: (n) => check(n.source),
      ExportNamedDeclaration: (n) => check(n.source),
      ExportAllDeclaration: (n) => check(n.source),
      ImportExpression: (n) => check(n.source),
    };
  },
};

export default { rules: { 'import-extensions': importExtensions } };
