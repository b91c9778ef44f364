// Reading a byte stream with a stall bound, for every download Sinew makes (clips from links, the
// anatomy assets): a server that stops sending must fail the download, not hold it open forever.
//
// Pure module: web streams only (Node, workers and the page all have them).

/** What readWithin returns when no chunk arrived in time. */
export const STALLED = Symbol('stalled');

/** The next chunk, or STALLED when none arrives within `ms` (the timer restarts for every chunk). */
export async function readWithin<T>(
  reader: ReadableStreamDefaultReader<T>,
  ms: number,
): Promise<ReadableStreamReadResult<T> | typeof STALLED> {
  let timer: ReturnType<typeof setTimeout> | undefined;
  const stall = new Promise<typeof STALLED>((resolve) => {
    timer = setTimeout(() => resolve(STALLED), ms);
  });
  try {
    return await Promise.race([reader.read(), stall]);
  } finally {
    clearTimeout(timer);
  }
}
