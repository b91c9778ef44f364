// Recording speed, measured in Chromium (software WebGL, single-thread ffmpeg.wasm):
//   render WxH        frames rendered and read back per second (the synthetic three.js scene)
//   encode h264 WxH   ffmpeg.wasm H.264 through the recorder, frames pre-rendered (render cost ~0)
//   export h264 WxH   the whole recording: render + read back + encode, overlapped
//   export h264 webcodecs WxH   the same through the WebCodecs fast path
// Export should reach >= 80 % of min(render, encode): rendering the next chunk overlaps encoding.
//
//   npx tsx bench/record.ts [--json]      (or through bench/run.ts: recordBenchSuite())
import { openRecordLab } from './record-lab.ts';
import type { RecordLabApi } from '../tests/browser/pages/record-lab.ts';

export interface BenchRecord {
  name: string;
  value: number;
  unit: string;
}

declare const window: { recordLab: RecordLabApi };

const SIZES = [
  { width: 640, height: 360, frames: 300 },
  { width: 1280, height: 720, frames: 150 },
] as const;

export async function recordBenchSuite(log: (line: string) => void = () => {}): Promise<BenchRecord[]> {
  const lab = await openRecordLab();
  const out: BenchRecord[] = [];
  const add = (name: string, value: number) => {
    out.push({ name, value: Math.round(value * 10) / 10, unit: 'frames/s' });
    log(`${name.padEnd(32)} ${value.toFixed(1).padStart(7)} frames/s`);
  };
  try {
    for (const { width, height, frames } of SIZES) {
      const size = `${width}x${height}`;
      const render = await lab.page.evaluate(([w, h, n]) => window.recordLab.benchRender(w, h, n), [width, height, frames] as const);
      add(`render ${size}`, render);
      const encode = await lab.page.evaluate(([w, h, n]) => window.recordLab.benchEncode(w, h, n), [width, height, frames] as const);
      add(`encode h264 ${size}`, encode);
      const exp = await lab.page.evaluate(([w, h, n]) => window.recordLab.benchExport(w, h, n, 'ffmpeg'), [width, height, frames] as const);
      add(`export h264 ${size}`, exp);
      log(`  export / min(render, encode) = ${((100 * exp) / Math.min(render, encode)).toFixed(0)} %`);
      const wc = await lab.page.evaluate(([w, h, n]) => window.recordLab.benchExport(w, h, n, 'webcodecs'), [width, height, frames] as const);
      add(`export h264 webcodecs ${size}`, wc);
    }
  } finally {
    await lab.close();
  }
  return out;
}

const isMain = process.argv[1] && import.meta.url === new URL(`file://${process.argv[1]}`).href;
if (isMain) {
  const json = process.argv.includes('--json');
  const records = await recordBenchSuite(json ? () => {} : (l) => console.log(l));
  if (json) console.log(JSON.stringify(records, null, 2));
}
