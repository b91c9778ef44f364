import { existsSync } from 'node:fs';
import { fileURLToPath } from 'node:url';

import fc from 'fast-check';
import { describe, expect, it, vi } from 'vitest';

import { BUNDLED_CLIPS, bundledClipUrls, DEFAULT_CLIP } from '../../src/share/clips.ts';
import {
  formatFragment,
  formatShareUrl,
  parseShareUrl,
  resolveClipUrl,
  type ShareState,
  ShareStateSync,
} from '../../src/share/state.ts';

const PAGE = 'https://teach.example.org/sinew/index.html';

describe('query: hosted clips', () => {
  it('reads asf/amc pairs in order, resolving relative URLs against the page', () => {
    const r = parseShareUrl(
      `${PAGE}?asf=https://cdn.example.com/60.asf&amc=https://cdn.example.com/60_01.amc&asf=clips/61.asf&amc=../61_01.amc`,
    );
    expect(r.errors).toEqual([]);
    expect(r.sources).toEqual([
      { kind: 'hosted', asf: 'https://cdn.example.com/60.asf', amc: 'https://cdn.example.com/60_01.amc' },
      {
        kind: 'hosted',
        asf: 'https://teach.example.org/sinew/clips/61.asf',
        amc: 'https://teach.example.org/61_01.amc',
      },
    ]);
  });

  it('shares one asf among several amc', () => {
    const r = parseShareUrl(`${PAGE}?asf=/d/02.asf&amc=/d/02_01.amc&amc=/d/02_05.amc`);
    expect(r.errors).toEqual([]);
    expect(r.sources.map((s) => (s.kind === 'hosted' ? [s.asf, s.amc] : s.kind))).toEqual([
      ['https://teach.example.org/d/02.asf', 'https://teach.example.org/d/02_01.amc'],
      ['https://teach.example.org/d/02.asf', 'https://teach.example.org/d/02_05.amc'],
    ]);
  });

  it('refuses non-http(s) schemes with a reason and keeps the good pairs', () => {
    const r = parseShareUrl(
      `${PAGE}?asf=javascript:alert(1)&amc=a.amc&asf=b.asf&amc=b.amc&asf=file:///etc/passwd&amc=data:text/plain,x`,
    );
    expect(r.sources).toEqual([
      { kind: 'hosted', asf: 'https://teach.example.org/sinew/b.asf', amc: 'https://teach.example.org/sinew/b.amc' },
    ]);
    expect(r.errors.map((e) => e.key)).toEqual(['asf', 'asf', 'amc']);
    expect(r.errors[0].message).toContain('javascript:');
    expect(r.errors[0].message).toContain('only http: and https:');
    expect(r.errors[1].message).toContain('file:');
    expect(r.errors[2].message).toContain('data:');
  });

  it('refuses credentials in URLs and reports unmatched files', () => {
    const r = parseShareUrl(
      `${PAGE}?asf=https://u:p@h.example/a.asf&amc=https://h.example/a.amc&asf=x.asf&asf=y.asf&amc=z.amc&amc=w.amc&amc=v.amc`,
    );
    expect(r.sources.length).toBe(2);
    const messages = r.errors.map((e) => e.message);
    expect(messages.some((m) => m.includes('user name or password'))).toBe(true);
    expect(messages.some((m) => m.includes('amc #4 has no matching asf'))).toBe(true);
  });

  it('resolveClipUrl: empty and unparsable input', () => {
    expect(resolveClipUrl('', PAGE)).toEqual({ reason: 'is empty; expected an http(s) URL of the file' });
    expect('reason' in resolveClipUrl('http://[::1', PAGE)).toBe(true);
    expect(resolveClipUrl('http://h.example/x y.amc', PAGE)).toEqual({ url: 'http://h.example/x%20y.amc' });
  });
});

describe('query: bundled clips', () => {
  it('every table entry points at a file that exists in public/', () => {
    const pub = fileURLToPath(new URL('../../public/', import.meta.url));
    expect(Object.keys(BUNDLED_CLIPS).sort()).toEqual(['02_01', '02_05', '09_01', '60_01', '61_01']);
    for (const clip of Object.values(BUNDLED_CLIPS)) {
      expect(existsSync(pub + clip.asf), clip.asf).toBe(true);
      expect(existsSync(pub + clip.amc), clip.amc).toBe(true);
    }
    expect(BUNDLED_CLIPS[DEFAULT_CLIP]).toBeDefined();
  });

  it('opens clips by name, several, interleaved with hosted pairs in link order', () => {
    const r = parseShareUrl(
      `${PAGE}?clip=60_01&asf=https://h.example/a.asf&amc=https://h.example/a.amc&clip=61_01&clip=nope`,
      {
        baseHref: 'https://teach.example.org/sinew/',
      },
    );
    expect(r.sources.map((s) => s.kind)).toEqual(['bundled', 'hosted', 'bundled']);
    expect(r.sources[0]).toMatchObject({
      name: '60_01',
      asf: 'https://teach.example.org/sinew/clips/60/60.asf',
      amc: 'https://teach.example.org/sinew/clips/60/60_01.amc',
    });
    expect(r.sources[2]).toMatchObject({ name: '61_01' });
    expect(r.errors).toHaveLength(1);
    expect(r.errors[0].message).toContain('no bundled clip is called "nope"');
    expect(bundledClipUrls('09_01', 'http://localhost:4173/')).toEqual({
      asf: 'http://localhost:4173/clips/09/09-run.asf',
      amc: 'http://localhost:4173/clips/09/09_01.amc',
    });
    expect(bundledClipUrls('toString', 'http://localhost/')).toBeUndefined();
  });
});

describe('fragment state', () => {
  it('parses every key', () => {
    const r = parseShareUrl(
      `${PAGE}#t=12.5&speed=0.5&view=muscles&cam=orbit:30,-10.25,4.5,0,1.2,-3&loop=1.25-4&color=length&sel=biceps_l,triceps_l&data=AbC-_9`,
    );
    expect(r.errors).toEqual([]);
    expect(r.state).toEqual({
      t: 12.5,
      speed: 0.5,
      view: 'muscles',
      cam: { kind: 'orbit', azimuthDeg: 30, elevationDeg: -10.25, distance: 4.5, target: [0, 1.2, -3] },
      loop: { from: 1.25, to: 4 },
      color: 'length',
      sel: ['biceps_l', 'triceps_l'],
      data: ['AbC-_9'],
    });
    expect(r.sources).toEqual([{ kind: 'packed', data: 'AbC-_9' }]);
  });

  it('rounds: t and loop to ms, orbit to 3 decimals', () => {
    const r = parseShareUrl(`${PAGE}#t=1.23456&cam=orbit:1.00049,2.0005,3,0.1234,0,0&loop=0.0004-2.9996`);
    expect(r.state.t).toBe(1.235);
    expect(r.state.cam).toEqual({
      kind: 'orbit',
      azimuthDeg: 1,
      elevationDeg: 2.001,
      distance: 3,
      target: [0.123, 0, 0],
    });
    expect(r.state.loop).toEqual({ from: 0, to: 3 });
  });

  it('camera presets', () => {
    for (const p of ['front', 'side', 'top', 'follow'] as const) {
      expect(parseShareUrl(`${PAGE}#cam=${p}`).state.cam).toEqual({ kind: 'preset', preset: p });
    }
  });

  it('reports bad values, keeps good ones, ignores unknown keys, never throws', () => {
    const r = parseShareUrl(
      `${PAGE}#t=-1&speed=9&view=wire&cam=orbit:1,2,3&loop=5-2&color=rainbow&sel=ok,<b>x</b>&data=not*b64&zzz=1&t=%E0%A4%A&speed=1.5`,
    );
    expect(r.state).toEqual({ speed: 1.5, sel: ['ok'] });
    const byKey = r.errors.map((e) => e.key);
    // Ten problems: the first MAX_REPORTED_ERRORS (8) one by one, then one line counting the rest.
    expect(byKey).toEqual(['t', 'speed', 'view', 'cam', 'loop', 'color', 'sel', 'data', 'url']);
    expect(r.errors[8].message).toBe('... and 2 more problems');
    expect(r.errors[0].message).toBe('t: "-1" is not a time in seconds (a number >= 0)');
    expect(r.errors[1].message).toBe('speed: "9" is not a speed from 0.1 to 4');
    expect(r.errors[3].message).toContain('orbit needs 6 numbers');
    expect(r.errors[4].message).toBe('loop: the range end 2 must be after its start 5');
    expect(r.errors[5].message).toContain('expected off, length, velocity');
    const later = parseShareUrl(`${PAGE}#t=%E0%A4%A&speed=1&speed=1.5`).errors;
    expect(later.map((e) => e.key)).toEqual(['t', 'speed']);
    expect(later[0].message).toContain('broken %-escape');
    expect(later[1].message).toContain('more than once');
  });

  it('rejects numbers that Number() would accept but a link should not carry', () => {
    for (const v of ['', '1e3', '0x10', 'Infinity', 'NaN', '1,5', '2000000']) {
      const r = parseShareUrl(`${PAGE}#t=${v}`);
      expect(r.state.t, v).toBeUndefined();
      expect(r.errors, v).toHaveLength(1);
    }
    const r = parseShareUrl(`${PAGE}#cam=orbit:0,95,1,0,0,0`);
    expect(r.errors[0].message).toContain('outside -90..90');
    expect(parseShareUrl(`${PAGE}#cam=orbit:0,0,0,0,0,0`).errors[0].message).toContain(
      'distance 0 must be greater than 0',
    );
  });

  it('the body shape: three numbers from 0 to 1, two decimals kept, written back the same', () => {
    const r = parseShareUrl(`${PAGE}#shape=0.25,1,0.333`);
    expect(r.errors).toEqual([]);
    expect(r.state.shape).toEqual({ gender: 0.25, muscle: 1, weight: 0.33 });
    expect(formatFragment(r.state)).toBe('shape=0.25,1,0.33');
    for (const bad of ['0.5,0.5', '0.5,0.5,1.5', '-0.1,0.5,0.5', 'a,b,c', '0.5,0.5,0.5,0.5']) {
      const e = parseShareUrl(`${PAGE}#shape=${bad}`);
      expect(e.state.shape).toBeUndefined();
      expect(e.errors[0].message).toContain('is not a body shape');
    }
  });

  it('custom colour modes', () => {
    expect(parseShareUrl(`${PAGE}#color=strain`, { colorModes: ['off', 'strain'] }).state.color).toBe('strain');
  });

  it('a garbage href gives an error, not an exception', () => {
    const r = parseShareUrl('not a url');
    expect(r).toEqual({
      sources: [],
      state: {},
      errors: [{ key: 'url', value: 'not a url', message: '"not a url" is not a URL' }],
    });
  });
});

const decimals = (d: number, lo: number, hi: number) =>
  fc.integer({ min: Math.round(lo * 10 ** d), max: Math.round(hi * 10 ** d) }).map((n) => n / 10 ** d);

const arbState: fc.Arbitrary<ShareState> = fc.record(
  {
    t: fc.double({ min: 0, max: 1e5, noNaN: true }),
    speed: decimals(3, 0.1, 4),
    view: fc.constantFrom('markers', 'skeleton', 'muscles' as const),
    cam: fc.oneof(
      fc.constantFrom('front', 'side', 'top', 'follow' as const).map((preset) => ({ kind: 'preset' as const, preset })),
      fc.record({
        kind: fc.constant('orbit' as const),
        azimuthDeg: decimals(3, -720, 720),
        elevationDeg: decimals(3, -90, 90),
        distance: decimals(3, 0.001, 1000),
        target: fc.tuple(decimals(3, -1e4, 1e4), decimals(3, -1e4, 1e4), decimals(3, -1e4, 1e4)),
      }),
    ),
    loop: fc
      .tuple(decimals(3, 0, 100), decimals(3, 0.001, 100))
      .map(([a, d]) => ({ from: a, to: Math.round((a + d) * 1000) / 1000 })),
    color: fc.constantFrom('off', 'length', 'velocity'),
    sel: fc.uniqueArray(fc.stringMatching(/^[A-Za-z0-9_.-]{1,20}$/), { minLength: 1, maxLength: 6 }),
    data: fc.array(fc.stringMatching(/^[A-Za-z0-9_-]{1,50}$/), { minLength: 1, maxLength: 3 }),
  },
  { requiredKeys: [] },
);

describe('view modes and selections as the player has them', () => {
  it('accepts the view modes it is told of, and only those', () => {
    expect(parseShareUrl(`${PAGE}#view=sticks`).state.view).toBe('sticks');
    const told = parseShareUrl(`${PAGE}#view=muscles-only`, { viewModes: ['markers', 'muscles-only'] });
    expect(told.errors).toEqual([]);
    expect(told.state.view).toBe('muscles-only');
    const refused = parseShareUrl(`${PAGE}#view=sticks`, { viewModes: ['markers', 'muscles-only'] });
    expect(refused.state.view).toBeUndefined();
    expect(refused.errors.map((e) => e.message)).toEqual([
      'view: "sticks" is not a view; expected markers, muscles-only',
    ]);
  });

  it('a selection names muscles of other figures as k:id', () => {
    const r = parseShareUrl(`${PAGE}#sel=biceps_brachii_long_r,1:triceps_brachii_long_r,x:y`);
    expect(r.state.sel).toEqual(['biceps_brachii_long_r', '1:triceps_brachii_long_r']);
    expect(r.errors.map((e) => e.key)).toEqual(['sel']);
    expect(formatFragment(r.state)).toBe('sel=biceps_brachii_long_r,1:triceps_brachii_long_r');
  });
});

describe('round trip', () => {
  it('parse(format(s)) = s (up to the documented rounding) and format(parse(f)) = f', () => {
    fc.assert(
      fc.property(arbState, (s) => {
        const fragment = formatFragment(s);
        const r = parseShareUrl(`${PAGE}#${fragment}`);
        expect(r.errors).toEqual([]);
        const expected = { ...s };
        if (s.t !== undefined) expected.t = Math.round(s.t * 1000) / 1000 || 0;
        expect(r.state).toEqual(expected);
        expect(formatFragment(r.state)).toBe(fragment);
      }),
      { numRuns: 300 },
    );
  });

  it('canonical fragment text, fixed key order, no "-0"', () => {
    expect(
      formatFragment({
        data: ['QQ'],
        sel: ['a', 'b'],
        color: 'velocity',
        loop: { from: 0, to: 2.5 },
        cam: { kind: 'orbit', azimuthDeg: -0.0001, elevationDeg: 15, distance: 6.0004, target: [0, 0.9, 0] },
        view: 'skeleton',
        speed: 1,
        t: 3.14159,
      }),
    ).toBe('t=3.142&speed=1&view=skeleton&cam=orbit:0,15,6,0,0.9,0&loop=0-2.5&color=velocity&sel=a,b&data=QQ');
    expect(formatFragment({})).toBe('');
    expect(formatFragment({ sel: [] })).toBe('');
  });

  it('formatShareUrl builds a link that parses back to the same sources and state', () => {
    const state: ShareState = { t: 2, view: 'markers', cam: { kind: 'preset', preset: 'side' } };
    const url = formatShareUrl(
      `${PAGE}?old=1#t=9`,
      [
        { kind: 'hosted', asf: 'https://h.example/a b.asf?x=1&y=2', amc: 'https://h.example/a+b.amc' },
        { kind: 'bundled', name: '61_01', asf: '', amc: '', title: '' },
      ],
      state,
    );
    expect(url).toBe(
      'https://teach.example.org/sinew/index.html?asf=https://h.example/a%20b.asf%3Fx%3D1%26y%3D2&amc=https://h.example/a%2Bb.amc&clip=61_01#t=2&view=markers&cam=side',
    );
    const r = parseShareUrl(url);
    expect(r.errors).toEqual([]);
    expect(r.state).toEqual(state);
    expect(r.sources[0]).toEqual({
      kind: 'hosted',
      asf: 'https://h.example/a%20b.asf?x=1&y=2',
      amc: 'https://h.example/a+b.amc',
    });
    expect(r.sources[1]).toMatchObject({ kind: 'bundled', name: '61_01' });
  });
});

describe('ShareStateSync', () => {
  function fakePage(href: string) {
    const calls: Array<{ data: unknown; url: string }> = [];
    const location = { href };
    const history = {
      state: { app: 'sinew' } as unknown,
      replaceState(data: unknown, _unused: string, url?: string | URL | null) {
        calls.push({ data, url: String(url) });
        location.href = String(url);
      },
    };
    const timers: Array<{ cb: () => void; ms: number; cleared: boolean }> = [];
    const opts = {
      delayMs: 200,
      setTimer: (cb: () => void, ms: number) => {
        const t = { cb, ms, cleared: false };
        timers.push(t);
        return t;
      },
      clearTimer: (h: unknown) => {
        (h as { cleared: boolean }).cleared = true;
      },
    };
    const fire = () => {
      for (const t of timers.splice(0)) if (!t.cleared) t.cb();
    };
    return { calls, location, history, opts, fire, timers };
  }

  it('coalesces updates into one replaceState with the latest state, keeping query and history.state', () => {
    const p = fakePage('https://h.example/app/?clip=60_01#t=1');
    const sync = new ShareStateSync(p.history, p.location, p.opts);
    sync.update({ t: 1.5 });
    sync.update({ t: 2, view: 'muscles' });
    expect(p.calls).toEqual([]);
    expect(sync.pending).toBe(true);
    expect(p.timers.map((t) => t.ms)).toEqual([200]);
    p.fire();
    expect(p.calls).toEqual([{ data: { app: 'sinew' }, url: 'https://h.example/app/?clip=60_01#t=2&view=muscles' }]);
    expect(sync.pending).toBe(false);
  });

  it('keeps writing during continuous updates (not starved like a plain debounce)', () => {
    const p = fakePage('https://h.example/app/');
    const sync = new ShareStateSync(p.history, p.location, p.opts);
    for (let frame = 1; frame <= 3; frame++) {
      sync.update({ t: frame });
      sync.update({ t: frame + 0.5 });
      p.fire();
    }
    expect(p.calls.map((c) => c.url)).toEqual([
      'https://h.example/app/#t=1.5',
      'https://h.example/app/#t=2.5',
      'https://h.example/app/#t=3.5',
    ]);
  });

  it('skips writes that change nothing, removes the # for an empty state, flush and dispose', () => {
    const p = fakePage('https://h.example/app/#t=4');
    const sync = new ShareStateSync(p.history, p.location, p.opts);
    sync.update({ t: 4 });
    sync.flush();
    expect(p.calls).toEqual([]);
    expect(p.timers[0].cleared).toBe(true);
    sync.update({});
    sync.flush();
    expect(p.calls.map((c) => c.url)).toEqual(['https://h.example/app/']);
    sync.update({ t: 7 });
    sync.dispose();
    p.fire();
    expect(p.calls).toHaveLength(1);
  });

  it('formatUrl decides the whole address (the app rewrites the query when the clips change)', () => {
    const p = fakePage('https://h.example/app/?clip=60_01#t=1');
    const sync = new ShareStateSync(p.history, p.location, {
      ...p.opts,
      formatUrl: (href, state) =>
        formatShareUrl(href, [{ kind: 'bundled', name: '02_01', asf: '', amc: '', title: '' }], state),
    });
    sync.update({ t: 2 });
    sync.flush();
    expect(p.calls.map((c) => c.url)).toEqual(['https://h.example/app/?clip=02_01#t=2']);
  });

  it("uses the page's own timers by default, waiting delayMs", () => {
    vi.useFakeTimers(); // they stand in for the page's setTimeout
    try {
      const p = fakePage('https://h.example/app/');
      const sync = new ShareStateSync(p.history, p.location, { delayMs: 5 });
      sync.update({ view: 'markers' });
      vi.advanceTimersByTime(4);
      expect(p.calls).toHaveLength(0);
      vi.advanceTimersByTime(1);
      expect(p.location.href).toBe('https://h.example/app/#view=markers');
    } finally {
      vi.useRealTimers();
    }
  });
});
