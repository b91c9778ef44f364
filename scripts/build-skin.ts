// npm run build:skin
//
// Converts the MakeHuman base body, its CMU rig, skin weights and body-shape targets (CC0, unmodified
// copies in anatomy-src/makehuman/) into public/anatomy/sinew-skin.bin (layout: src/skin/asset.ts).
// Run it after changing anything in anatomy-src/makehuman/ or src/skin/asset.ts, and commit the result
// (a unit test rebuilds it and compares bytes).
//
// What it does and checks (the build stops with a message naming the file otherwise):
// - keeps the `body` group only (drops the eyes, teeth, tongue, eyelashes and the clothing, hair and
//   genital helpers, and the joint cubes once their centres are read), triangulates its quads along
//   the shorter diagonal, and checks the result is closed and manifold (every edge in exactly two
//   triangles, once each way; one fan per vertex) with a positive volume (counter-clockwise outside);
// - reads the rig's joints as the centres of its joint cubes (or the mean of the vertices it names);
// - keeps each vertex's 4 strongest bone weights (the source has up to 7) and renormalises them;
// - keeps each target's deltas on body vertices, and records each joint's delta (cube centre delta).

import { createHash } from 'node:crypto';
import { mkdirSync, readdirSync, readFileSync, writeFileSync } from 'node:fs';
import { dirname, join, resolve } from 'node:path';
import { fileURLToPath } from 'node:url';
import { gunzipSync } from 'node:zlib';

import { closedMeshVolume } from '../src/anatomy/closed-mesh.ts';
import {
  encodeSkinAsset,
  SKIN_INFLUENCES,
  type SkinJoint,
  type SkinRigBone,
  type SkinSourceFile,
} from '../src/skin/asset.ts';

const ROOT = resolve(dirname(fileURLToPath(import.meta.url)), '..');
export const SKIN_SRC = join(ROOT, 'anatomy-src/makehuman');
export const SKIN_OUT = join(ROOT, 'public/anatomy/sinew-skin.bin');
/** The OBJ is in decimetres. */
const OBJ_TO_METRES = 0.1;
const CREDIT =
  'MakeHuman base mesh hm08, CMU rig, skin weights and macro targets (CC0 1.0), as shipped in MPFB2 / the anny package';

class BuildError extends Error {
  override readonly name = 'BuildError';
  constructor(file: string, detail: string) {
    super(`${file}: ${detail}`);
  }
}

function reader(srcDir: string) {
  const seen: SkinSourceFile[] = [];
  return {
    bytes(file: string): Buffer {
      const bytes = readFileSync(join(srcDir, file));
      if (!seen.some((s) => s.file === file))
        seen.push({ file, bytes: bytes.byteLength, sha256: createHash('sha256').update(bytes).digest('hex') });
      return bytes;
    },
    text(file: string): string {
      return this.bytes(file).toString('utf8');
    },
    get sources(): SkinSourceFile[] {
      return [...seen].sort((a, b) => a.file.localeCompare(b.file));
    },
  };
}

interface Obj {
  positions: Float64Array;
  /** Faces of the `body` group (vertex indices, 0-based). */
  bodyFaces: number[][];
}

function parseObj(text: string, file: string): Obj {
  const xyz: number[] = [];
  const bodyFaces: number[][] = [];
  let group = '';
  text.split('\n').forEach((line, i) => {
    if (line.startsWith('v ')) {
      const [, x, y, z] = line.trim().split(/\s+/).map(Number);
      if (!Number.isFinite(x) || !Number.isFinite(y) || !Number.isFinite(z))
        throw new BuildError(file, `line ${i + 1}: bad vertex`);
      xyz.push(x * OBJ_TO_METRES, y * OBJ_TO_METRES, z * OBJ_TO_METRES);
    } else if (line.startsWith('g ')) {
      group = line.slice(2).trim();
    } else if (line.startsWith('f ') && group === 'body') {
      bodyFaces.push(
        line
          .trim()
          .split(/\s+/)
          .slice(1)
          .map((t) => Number(t.split('/')[0]) - 1),
      );
    }
  });
  return { positions: new Float64Array(xyz), bodyFaces };
}

type Groups = Record<string, [number, number][]>;

/** The vertex indices of a group (inclusive ranges). */
function groupVertices(groups: Groups, name: string, file: string): number[] {
  const ranges = groups[name];
  if (!ranges) throw new BuildError(file, `no vertex group '${name}'`);
  const out: number[] = [];
  for (const [a, b] of ranges) for (let v = a; v <= b; v++) out.push(v);
  return out;
}

const dist2 = (p: Float64Array, a: number, b: number) =>
  (p[3 * a] - p[3 * b]) ** 2 + (p[3 * a + 1] - p[3 * b + 1]) ** 2 + (p[3 * a + 2] - p[3 * b + 2]) ** 2;

function triangulate(faces: number[][], positions: Float64Array, file: string): Uint16Array {
  const out: number[] = [];
  for (const f of faces) {
    if (f.length === 3) out.push(...f);
    else if (f.length === 4) {
      const [a, b, c, d] = f as [number, number, number, number];
      if (dist2(positions, a, c) <= dist2(positions, b, d)) out.push(a, b, c, a, c, d);
      else out.push(a, b, d, b, c, d);
    } else throw new BuildError(file, `body face with ${f.length} vertices`);
  }
  return new Uint16Array(out);
}

/** Closed and manifold: each directed edge once, its reverse once, and one fan per vertex. */
function checkManifold(tris: Uint16Array, vertexCount: number, file: string): void {
  const directed = new Set<number>();
  for (let t = 0; t < tris.length; t += 3) {
    for (let e = 0; e < 3; e++) {
      const a = tris[t + e];
      const b = tris[t + ((e + 1) % 3)];
      const key = a * vertexCount + b;
      if (directed.has(key))
        throw new BuildError(file, `edge ${a}-${b} is used twice the same way (not manifold or inconsistently wound)`);
      directed.add(key);
    }
  }
  for (const key of directed) {
    const a = Math.floor(key / vertexCount);
    const b = key % vertexCount;
    if (!directed.has(b * vertexCount + a)) throw new BuildError(file, `edge ${a}-${b} has one triangle only (a hole)`);
  }
  // One fan per vertex: walking the triangles around it from any one visits all of them.
  const next = new Map<number, number>(); // (vertex, a) -> b for triangle (v, a, b)
  const count = new Uint32Array(vertexCount);
  for (let t = 0; t < tris.length; t += 3) {
    for (let e = 0; e < 3; e++) {
      const v = tris[t + e];
      next.set(v * vertexCount + tris[t + ((e + 1) % 3)], tris[t + ((e + 2) % 3)]);
      count[v]++;
    }
  }
  const start = new Int32Array(vertexCount).fill(-1);
  for (let t = 0; t < tris.length; t += 3)
    for (let e = 0; e < 3; e++) if (start[tris[t + e]] === -1) start[tris[t + e]] = tris[t + ((e + 1) % 3)]!;
  for (let v = 0; v < vertexCount; v++) {
    if (count[v] === 0) throw new BuildError(file, `vertex ${v} is in no triangle`);
    let a = start[v];
    let steps = 0;
    do {
      a = next.get(v * vertexCount + a)!;
      steps++;
    } while (a !== start[v] && steps <= count[v]);
    if (steps !== count[v])
      throw new BuildError(file, `vertex ${v}: its ${count[v]} triangles form more than one fan (not manifold)`);
  }
}

interface RigJson {
  [bone: string]: {
    parent: string;
    head: { cube_name?: string; vertex_indices?: number[]; strategy: string };
    tail: { cube_name?: string; vertex_indices?: number[]; strategy: string };
  };
}

/** Rig bones in parent-first order, and the joints they use (as vertex lists to average). */
function readRig(
  rig: RigJson,
  groups: Groups,
  file: string,
): { bones: SkinRigBone[]; jointVertices: { name: string; vertices: number[] }[] } {
  const joints: { name: string; vertices: number[] }[] = [];
  const jointOf = (end: RigJson[string]['head'], bone: string): number => {
    const name =
      end.strategy === 'CUBE' ? end.cube_name! : end.strategy === 'MEAN' ? `mean:${end.vertex_indices!.join(',')}` : '';
    if (!name) throw new BuildError(file, `${bone}: joint strategy '${end.strategy}' is not CUBE or MEAN`);
    let i = joints.findIndex((j) => j.name === name);
    if (i < 0)
      i =
        joints.push({
          name,
          vertices: end.strategy === 'CUBE' ? groupVertices(groups, name, file) : end.vertex_indices!,
        }) - 1;
    return i;
  };
  const names = Object.keys(rig).sort();
  const order: string[] = [];
  while (order.length < names.length) {
    const before = order.length;
    for (const n of names)
      if (!order.includes(n) && (rig[n].parent === '' || order.includes(rig[n].parent))) order.push(n);
    if (order.length === before) throw new BuildError(file, 'rig bones not connected to a root');
  }
  // Joint cubes the fit needs besides the rig's own: the middle and little knuckles (the palm's plane).
  for (const side of ['l', 'r'])
    for (const cube of [`joint-${side}-finger-3-1`, `joint-${side}-finger-5-1`])
      jointOf({ strategy: 'CUBE', cube_name: cube }, cube);
  const bones = order.map((name) => ({
    name,
    parent: rig[name].parent === '' ? -1 : order.indexOf(rig[name].parent),
    head: jointOf(rig[name].head, name),
    tail: jointOf(rig[name].tail, name),
  }));
  return { bones, jointVertices: joints };
}

function mean(values: ArrayLike<number>, vertices: number[], out: number[], o = 0): void {
  for (let k = 0; k < 3; k++) {
    let s = 0;
    for (const v of vertices) s += values[3 * v + k];
    out[o + k] = s / vertices.length;
  }
}

/** Per body vertex, the 4 strongest rig bones and their weights (u16, sum 65535). */
function readWeights(
  json: { weights: Record<string, [number, number][]> },
  bones: SkinRigBone[],
  vertexCount: number,
  file: string,
) {
  const per: [number, number][][] = Array.from({ length: vertexCount }, () => []);
  for (const [name, list] of Object.entries(json.weights)) {
    const b = bones.findIndex((bone) => bone.name === name);
    if (b < 0) throw new BuildError(file, `weights for '${name}', which the rig does not have`);
    for (const [v, w] of list) if (v < vertexCount && w > 0) per[v].push([b, w]);
  }
  const boneOut = new Uint8Array(SKIN_INFLUENCES * vertexCount);
  const weightOut = new Uint16Array(SKIN_INFLUENCES * vertexCount);
  per.forEach((list, v) => {
    if (list.length === 0) throw new BuildError(file, `body vertex ${v} has no weight`);
    list.sort((a, b) => b[1] - a[1] || a[0] - b[0]);
    const kept = list.slice(0, SKIN_INFLUENCES);
    const sum = kept.reduce((s, [, w]) => s + w, 0);
    let left = 65535;
    kept.forEach(([b, w], k) => {
      const q = k === kept.length - 1 ? left : Math.round((w / sum) * 65535);
      left -= q;
      boneOut[SKIN_INFLUENCES * v + k] = b;
      weightOut[SKIN_INFLUENCES * v + k] = q;
    });
    for (let k = kept.length; k < SKIN_INFLUENCES; k++) boneOut[SKIN_INFLUENCES * v + k] = kept[0][0];
  });
  return { bones: boneOut, weights: weightOut };
}

function readTarget(text: string, vertexCount: number, jointVertices: { vertices: number[] }[], file: string) {
  const full = new Map<number, [number, number, number]>();
  text.split('\n').forEach((line, i) => {
    const s = line.trim();
    if (!s || s.startsWith('#')) return;
    const [v, dx, dy, dz] = s.split(/\s+/).map(Number);
    if (!Number.isInteger(v) || ![dx, dy, dz].every(Number.isFinite))
      throw new BuildError(file, `line ${i + 1}: expected 'vertex dx dy dz'`);
    full.set(v, [dx * OBJ_TO_METRES, dy * OBJ_TO_METRES, dz * OBJ_TO_METRES]);
  });
  const body = [...full.keys()].filter((v) => v < vertexCount).sort((a, b) => a - b);
  const indices = new Uint16Array(body);
  const deltas = new Float32Array(3 * body.length);
  body.forEach((v, k) => deltas.set(full.get(v)!, 3 * k));
  const jointDeltas: number[] = [];
  for (const j of jointVertices) {
    for (let k = 0; k < 3; k++) {
      let s = 0;
      for (const v of j.vertices) s += full.get(v)?.[k] ?? 0;
      // Rounded so that the header (JSON) is the same on every machine.
      jointDeltas.push(Number((s / j.vertices.length).toPrecision(7)));
    }
  }
  return { indices, deltas, jointDeltas };
}

export function buildSkin(srcDir = SKIN_SRC): Uint8Array {
  const src = reader(srcDir);
  const obj = parseObj(src.text('base.obj'), 'base.obj');
  const groups = JSON.parse(src.text('basemesh_vertex_groups.json')) as Groups;
  const body = groupVertices(groups, 'body', 'basemesh_vertex_groups.json');
  const vertexCount = body.length;
  if (body[0] !== 0 || body[vertexCount - 1] !== vertexCount - 1)
    throw new BuildError('basemesh_vertex_groups.json', 'the body group is not vertices 0..n-1');
  const triangles = triangulate(obj.bodyFaces, obj.positions, 'base.obj');
  for (const v of triangles)
    if (v >= vertexCount) throw new BuildError('base.obj', `a body face uses vertex ${v}, outside the body group`);
  checkManifold(triangles, vertexCount, 'base.obj');
  const positions = new Float32Array(obj.positions.subarray(0, 3 * vertexCount));
  if (!(closedMeshVolume(positions, triangles) > 0))
    throw new BuildError('base.obj', 'the body encloses a negative volume (faces wound inside out)');
  const { bones, jointVertices } = readRig(
    JSON.parse(src.text('rig.cmu_mb.json')) as RigJson,
    groups,
    'rig.cmu_mb.json',
  );
  const joints: SkinJoint[] = jointVertices.map((j) => {
    const p: number[] = [];
    mean(obj.positions, j.vertices, p);
    return { name: j.name, position: p.map((x) => Number(x.toPrecision(7))) as [number, number, number] };
  });
  const weights = readWeights(
    JSON.parse(src.text('weights.cmu_mb.json')) as { weights: Record<string, [number, number][]> },
    bones,
    vertexCount,
    'weights.cmu_mb.json',
  );
  const targetFiles = readdirSync(join(srcDir, 'targets'))
    .filter((f) => f.endsWith('.target.gz'))
    .sort();
  src.text('targets/macro.json');
  src.text('LICENSE.md');
  const targets = targetFiles.map((f) => {
    const file = `targets/${f}`;
    return {
      name: f.replace(/\.target\.gz$/, ''),
      ...readTarget(gunzipSync(src.bytes(file)).toString('utf8'), vertexCount, jointVertices, file),
    };
  });
  return encodeSkinAsset({
    header: {
      credit: CREDIT,
      sources: src.sources,
      vertexCount,
      triangleCount: triangles.length / 3,
      bones,
      joints,
      targets: targets.map((t) => ({ name: t.name, count: t.indices.length, jointDeltas: t.jointDeltas })),
    },
    positions,
    triangles,
    bones: weights.bones,
    weights: weights.weights,
    targets,
  });
}

const isEntry = process.argv[1] !== undefined && resolve(process.argv[1]) === fileURLToPath(import.meta.url);
if (isEntry) {
  const bytes = buildSkin();
  mkdirSync(dirname(SKIN_OUT), { recursive: true });
  writeFileSync(SKIN_OUT, bytes);
  process.stdout.write(`wrote ${SKIN_OUT} (${bytes.byteLength} bytes)\n`);
}
