// Test helper: a fetch whose body arrives in pieces and then stops without closing, the download
// that stalls (src/formats/read-within.ts bounds it; used with fake timers, so no real wait).

/** A fetch whose body sends `chunks` (text is UTF-8 encoded), each `gapMs` after the previous one, then goes silent. */
export function trickle(
  chunks: ReadonlyArray<Uint8Array | string>,
  gapMs: number,
  onCancel: () => void = () => {},
): typeof fetch {
  return async () => {
    let sent = 0;
    return new Response(
      new ReadableStream<Uint8Array>({
        async pull(c) {
          if (sent >= chunks.length) return new Promise<void>(() => undefined); // silent forever
          await new Promise((r) => setTimeout(r, gapMs)); // the network's gap
          const chunk = chunks[sent++];
          c.enqueue(typeof chunk === 'string' ? new TextEncoder().encode(chunk) : chunk);
        },
        cancel: onCancel,
      }),
    );
  };
}
