// Build step of `npm run build:anatomy`: the MyoSuite bone meshes (anatomy-src/myosuite/meshes/*.stl,
// placed by the model's mesh geoms) -> public/anatomy/myosuite-bones.bin, in the format of
// src/anatomy/asset.ts. Each mesh is stored in its MyoSuite body's frame (the geom's pos/quat/scale
// applied), so a body's world matrix (BodyPose) places it.
//
// What the build does to the meshes: welds corners (exact positions), closes the cracked ones whose
// cracks, inner walls, fins, misturned triangles and holes it can close (mesh-repair.ts: the radius,
// clavicle, humerus, pelvis, foot, toes, mandible, pisiform and the little finger's distal phalanx),
// merges the two halves of the pelvis into one mesh, decimates the densest ones (quadric error,
// hand bones to 600 triangles, others to at most 4000, the ribcage to 12000: the STL files carry up
// to 21000 triangles for bones a few centimetres long), smooths normals and quantises as the asset
// format does. The left arm's meshes are the right arm's mirrored (the model reuses the right STL
// files with scale 1 1 -1); they are stored as mirrors (no data), after checking that the
// body-frame geometry is exactly that mirror.

import { createHash } from 'node:crypto';
import { readFileSync } from 'node:fs';
import { join } from 'node:path';

import { type EncodableMesh, encodeAnatomyAsset } from '../../src/anatomy/asset.ts';
import type { BodyModel, ModelBone } from '../../src/anatomy/body-model.ts';
import { quatRotate } from '../../src/anatomy/math.ts';
import type { AnatomyMeshInfo, AnatomySourceFile, BonesHeader, Side } from '../../src/anatomy/types.ts';
import { MYOSUITE_CREDIT } from './body-model-build.ts';
import { decimate, smoothNormals, type TriMesh, weld } from './mesh-ops.ts';
import { closeMesh } from './mesh-repair.ts';
import { parseStl } from './stl.ts';

/** Sinew's mesh name and label for a MyoSuite bone geom (paired bones `<bone>_<l|r>`, single ones plain). */
const FINGERS = ['', 'thumb', 'index', 'middle', 'ring', 'little'];
const PHALANX: Record<string, string> = { proxph: 'proximal', midph: 'middle', distph: 'distal' };

export function sinewBoneName(geom: string): string {
  const side = /_([lr])$/.exec(geom)?.[1];
  const base = side ? geom.slice(0, -2) : geom;
  const sided = (n: string) => (side ? `${n}_${side}` : n);
  let m: RegExpExecArray | null;
  if (base === 'sacrum_geom_1') return 'sacrum';
  if ((m = /^lumbar(\d)_geom_1$/.exec(base))) return `L${m[1]}`;
  if ((m = /^torso_geom_(\d+)$/.exec(base))) return Number(m[1]) === 13 ? 'ribcage' : `T${13 - Number(m[1])}`;
  if (base === 'hat_cervical') return 'cervical_spine';
  if (base === 'hat_jaw') return 'mandible';
  if (base === 'hat_skull') return 'skull';
  if (base === 'pelvis') return 'pelvis';
  if (base === 'bofoot') return sided('toes');
  if ((m = /^(\d)mc$/.exec(base))) return sided(`metacarpal${m[1]}`);
  if (base === 'thumbprox') return sided('thumb_proximal');
  if (base === 'thumbdist') return sided('thumb_distal');
  if ((m = /^(\d)(proxph|midph|distph)$/.exec(base))) return sided(`${FINGERS[Number(m[1])]}_${PHALANX[m[2]]}`);
  return sided(base);
}

const LABEL_WORDS: Record<string, string> = {
  L1: 'First lumbar vertebra (L1)',
  L2: 'Second lumbar vertebra (L2)',
  L3: 'Third lumbar vertebra (L3)',
  L4: 'Fourth lumbar vertebra (L4)',
  L5: 'Fifth lumbar vertebra (L5)',
  sacrum: 'Sacrum',
  ribcage: 'Ribcage and sternum',
  cervical_spine: 'Cervical spine (C1-C7)',
  mandible: 'Mandible',
  skull: 'Skull',
  pelvis: 'Pelvis (hip bones)',
};

export function sinewBoneLabel(name: string): string {
  const fixed = LABEL_WORDS[name];
  if (fixed) return fixed;
  if (/^T\d+$/.test(name)) return `Thoracic vertebra ${name}`;
  const side = /_([lr])$/.exec(name)?.[1];
  const base = (side ? name.slice(0, -2) : name).replace(/_/g, ' ');
  const words = base.replace(/^metacarpal(\d)/, 'metacarpal $1').replace(/^foot$/, 'foot (tarsals, metatarsals)');
  const text = `${side === 'l' ? 'Left ' : side === 'r' ? 'Right ' : ''}${words}`;
  return text.charAt(0).toUpperCase() + text.slice(1);
}

const sideOf = (name: string): Side => (name.endsWith('_l') ? 'left' : name.endsWith('_r') ? 'right' : 'center');

const HAND =
  /^(lunate|scaphoid|pisiform|triquetrum|capitate|trapezium|trapezoid|hamate|metacarpal\d|thumb_|index_|middle_|ring_|little_)/;

/**
 * Widest crack closeMesh zips (metres): the radius's slits are up to 1.6 mm wide, its triangles'
 * edges 3 to 30 mm long.
 */
const CRACK = 0.002;
/** Widest hole closeMesh fills (metres, its rim's box diagonal): the radius's distal one is 2.2 cm. */
const HOLE = 0.03;

function triangleBudget(name: string, triangles: number): number {
  if (name === 'ribcage') return Math.min(triangles, 12000);
  if (HAND.test(name)) return Math.min(triangles, 600);
  return Math.min(triangles, 4000);
}

/** The geom's STL in its body frame: scaled, turned and moved; winding flipped for a mirroring scale. */
function placed(bone: ModelBone, mesh: TriMesh): TriMesh {
  const P = mesh.positions;
  const out = new Float64Array(P.length);
  for (let i = 0; i < P.length; i += 3) {
    const v = quatRotate(bone.quat, [P[i] * bone.scale[0], P[i + 1] * bone.scale[1], P[i + 2] * bone.scale[2]]);
    out[i] = v[0] + bone.pos[0];
    out[i + 1] = v[1] + bone.pos[1];
    out[i + 2] = v[2] + bone.pos[2];
  }
  const T = Uint32Array.from(mesh.triangles);
  if (bone.scale[0] * bone.scale[1] * bone.scale[2] < 0) {
    for (let t = 0; t < T.length; t += 3) [T[t + 1], T[t + 2]] = [T[t + 2], T[t + 1]];
  }
  return { positions: out, triangles: T };
}

function merge(a: TriMesh, b: TriMesh): TriMesh {
  const n = a.positions.length / 3;
  const positions = new Float64Array(a.positions.length + b.positions.length);
  positions.set(a.positions);
  positions.set(b.positions, a.positions.length);
  const triangles = new Uint32Array(a.triangles.length + b.triangles.length);
  triangles.set(a.triangles);
  for (let i = 0; i < b.triangles.length; i++) triangles[a.triangles.length + i] = b.triangles[i] + n;
  return { positions, triangles };
}

function bounds(p: Float64Array): AnatomyMeshInfo['bounds'] {
  const b: AnatomyMeshInfo['bounds'] = [Infinity, Infinity, Infinity, -Infinity, -Infinity, -Infinity];
  for (let i = 0; i < p.length; i += 3) {
    for (let k = 0; k < 3; k++) {
      b[k] = Math.min(b[k], p[i + k]);
      b[k + 3] = Math.max(b[k + 3], p[i + k]);
    }
  }
  return b.map((x) => Number(x.toFixed(7)) + 0) as AnatomyMeshInfo['bounds'];
}

/** Is b exactly a (z -> -z)? Then b is stored as a mirror of a. */
function isZMirror(a: TriMesh, b: TriMesh): boolean {
  if (a.positions.length !== b.positions.length || a.triangles.length !== b.triangles.length) return false;
  for (let i = 0; i < a.positions.length; i += 3) {
    if (
      Math.abs(a.positions[i] - b.positions[i]) > 1e-12 ||
      Math.abs(a.positions[i + 1] - b.positions[i + 1]) > 1e-12 ||
      Math.abs(a.positions[i + 2] + b.positions[i + 2]) > 1e-12
    )
      return false;
  }
  return true;
}

export interface BonesBuild {
  bytes: Uint8Array;
  header: BonesHeader;
  log: string[];
}

export function buildBones(srcDir: string, model: BodyModel, bodyModel: { file: string; sha256: string }): BonesBuild {
  const sources = new Map<string, AnatomySourceFile>();
  const read = (file: string): Uint8Array => {
    const path = `myosuite/${file}`;
    const bytes = readFileSync(join(srcDir, path));
    if (!sources.has(path))
      sources.set(path, {
        file: path,
        bytes: bytes.byteLength,
        sha256: createHash('sha256').update(bytes).digest('hex'),
        credit: MYOSUITE_CREDIT.id,
      });
    return bytes;
  };
  // One mesh per Sinew name (the pelvis halves merged), in model order.
  const byName = new Map<string, { bone: ModelBone; mesh: TriMesh; files: string[] }>();
  for (const bone of model.bones) {
    const name = sinewBoneName(bone.name);
    const mesh = placed(bone, parseStl(read(bone.file), bone.file));
    const had = byName.get(name);
    if (had) {
      if (had.bone.body !== bone.body) throw new Error(`bones build: '${name}' would join meshes of two bodies`);
      had.mesh = merge(had.mesh, mesh);
      had.files.push(bone.file);
    } else byName.set(name, { bone, mesh, files: [bone.file] });
  }
  const log: string[] = [];
  const meshes: EncodableMesh[] = [];
  const stored = new Map<string, TriMesh>();
  let before = 0;
  for (const [name, { bone, mesh, files }] of byName) {
    const closed = closeMesh(weld(mesh, 1e-9).mesh, CRACK, HOLE);
    const welded = closed.mesh;
    if (closed.repaired) log.push(`closed the cracks and holes of ${name}`);
    before += welded.triangles.length / 3;
    const right = name.endsWith('_l') ? stored.get(`${name.slice(0, -2)}_r`) : undefined;
    const body = model.bodies[bone.body].name;
    const base = {
      index: meshes.length,
      name,
      label: sinewBoneLabel(name),
      segment: body,
      body,
      side: sideOf(name),
      credit: MYOSUITE_CREDIT.id,
    };
    const rightPlaced = right && isZMirror(byName.get(`${name.slice(0, -2)}_r`)!.mesh, mesh);
    if (right && rightPlaced) {
      const r = meshes.find((m) => m.info.name === `${name.slice(0, -2)}_r`)!.info;
      meshes.push({
        info: {
          ...base,
          source: `mirror of ${r.name}`,
          mirrorOf: r.name,
          vertexCount: r.vertexCount,
          triangleCount: r.triangleCount,
          bounds: [r.bounds[0], r.bounds[1], -r.bounds[5], r.bounds[3], r.bounds[4], -r.bounds[2]],
          data: null,
        },
      });
      continue;
    }
    const m = decimate(welded, triangleBudget(name, welded.triangles.length / 3));
    stored.set(name, m);
    meshes.push({
      info: {
        ...base,
        source: files.map((f) => `myosuite/${f}`).join(' + '),
        mirrorOf: null,
        vertexCount: m.positions.length / 3,
        triangleCount: m.triangles.length / 3,
        bounds: bounds(m.positions),
        data: null,
      },
      positions: m.positions,
      normals: smoothNormals(m),
      triangles: m.triangles,
    });
  }
  const header: BonesHeader = {
    format: 'sinew-bones',
    version: 1,
    generator: 'scripts/build-anatomy.ts (npm run build:anatomy)',
    units: 'metres',
    axes: 'MyoSuite body frames (mesh geoms placed as the model places them); left-arm meshes mirror the right (z -> -z)',
    credits: [{ ...MYOSUITE_CREDIT }],
    sources: [...sources.values()].sort((a, b) => a.file.localeCompare(b.file)),
    meshes: [],
    stats: { meshes: 0, storedMeshes: 0, triangles: 0, payloadBytes: 0 },
    bodyModel,
  };
  const bytes = encodeAnatomyAsset(header, meshes);
  log.push(
    `MyoSuite bones: ${header.stats.meshes} meshes (${header.stats.storedMeshes} stored, the rest mirrored), ${before} -> ${header.stats.triangles} triangles, ${(bytes.byteLength / 1024).toFixed(0)} KiB`,
  );
  return { bytes, header, log };
}
