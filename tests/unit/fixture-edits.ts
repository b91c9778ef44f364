// Test helper: edits of a real fixture's text (a bad value on a known line), and where they land.

/** 1-based line of the first line containing `needle`. */
export function lineOf(text: string, needle: string): number {
  const i = text.indexOf(needle);
  if (i < 0) throw new Error(`fixture edit failed: '${needle}' not found`);
  return text.slice(0, i).split('\n').length;
}

/** `text` with the first `from` replaced by `to`; throws if there is none (the edit would test nothing). */
export function replaceOnce(text: string, from: string, to: string): string {
  if (!text.includes(from)) throw new Error(`fixture edit failed: '${from}' not found`);
  return text.replace(from, to);
}
