// The MyoSuite bodies on every CMU skeleton of tests/fixtures/cmu: joint centres on the ASF joints,
// attachment sites on their bones on sampled frames, similarity matrices, no NaN, mirror symmetry.

import { readdirSync, readFileSync } from 'node:fs';
import { join } from 'node:path';

import { describe, expect, it } from 'vitest';

import { closestOnMesh, type TriMesh } from '../../scripts/anatomy/mesh-ops.ts';
import { parseStl } from '../../scripts/anatomy/stl.ts';
import { BODY_DRIVEN, type BodyFit, fitBodies } from '../../src/anatomy/body-fit.ts';
import { loadBodyModel } from '../../src/anatomy/body-model-io.ts';
import { createBodyPose, sharedBodyPose, updateBodyPose } from '../../src/anatomy/body-pose.ts';
import { quatRotate } from '../../src/anatomy/math.ts';
import { applyCouplings, createModelFk, modelForwardKinematics, restQpos } from '../../src/anatomy/model-fk.ts';
import { type AmcData, type AsfData, parseAmc, parseAsf } from '../../src/formats/index.ts';
import {
  buildSkeleton,
  computePose,
  createPose,
  type Pose,
  restPose,
  type Skeleton,
} from '../../src/kinematics/index.ts';

const ROOT = join(import.meta.dirname, '..', '..');
const model = loadBodyModel(readFileSync(join(ROOT, 'public/anatomy/myofullbody.json'), 'utf8'));
const CMU = join(ROOT, 'tests/fixtures/cmu');

interface Subject {
  id: string;
  asf: AsfData;
  skeleton: Skeleton;
  clip: AmcData;
}

const subjects: Subject[] = readdirSync(CMU, { withFileTypes: true })
  .filter((d) => d.isDirectory())
  .map((d) => {
    const files = readdirSync(join(CMU, d.name)).sort();
    const asfName = files.find((f) => f.endsWith('.asf'))!;
    const amcName = files.find((f) => f.endsWith('.amc'))!;
    const asf = parseAsf(readFileSync(join(CMU, d.name, asfName), 'utf8'), asfName);
    return {
      id: d.name,
      asf,
      skeleton: buildSkeleton(asf),
      clip: parseAmc(readFileSync(join(CMU, d.name, amcName), 'utf8'), asf, amcName),
    };
  });

/** The bone meshes in their body frames (metres), one per bone geom. */
const bones: Array<{ body: number; mesh: TriMesh }> = model.bones.map((b) => {
  const mesh = parseStl(readFileSync(join(ROOT, 'anatomy-src/myosuite', b.file)), b.file);
  const P = mesh.positions;
  for (let i = 0; i < P.length; i += 3) {
    const v = quatRotate(b.quat, [P[i] * b.scale[0], P[i + 1] * b.scale[1], P[i + 2] * b.scale[2]]);
    P[i] = v[0] + b.pos[0];
    P[i + 1] = v[1] + b.pos[1];
    P[i + 2] = v[2] + b.pos[2];
  }
  return { body: b.body, mesh };
});

/** A point of body b in the world of a body pose. */
function worldOf(m: Float32Array, b: number, p: readonly number[]): [number, number, number] {
  const o = 16 * b;
  return [
    m[o] * p[0] + m[o + 4] * p[1] + m[o + 8] * p[2] + m[o + 12],
    m[o + 1] * p[0] + m[o + 5] * p[1] + m[o + 9] * p[2] + m[o + 13],
    m[o + 2] * p[0] + m[o + 6] * p[1] + m[o + 10] * p[2] + m[o + 14],
  ];
}

/** A world point in body b's frame (the matrix is a similarity of scale s). */
function localOf(m: Float32Array, s: number, b: number, p: readonly number[]): [number, number, number] {
  const o = 16 * b;
  const d = [p[0] - m[o + 12], p[1] - m[o + 13], p[2] - m[o + 14]];
  const k = 1 / (s * s);
  return [0, 1, 2].map((c) => (m[o + 4 * c] * d[0] + m[o + 4 * c + 1] * d[1] + m[o + 4 * c + 2] * d[2]) * k) as [
    number,
    number,
    number,
  ];
}

const sitePos = (s: number) =>
  [model.sitePos[3 * s], model.sitePos[3 * s + 1], model.sitePos[3 * s + 2]] as [number, number, number];

// Attachment sites on bone in the model itself (not the wrap side sites): within 5 mm of a bone
// mesh at the model's rest, of their own body or of a body that rides the same ASF bone (the sacrum
// body's iliac sites are on the pelvis mesh; both ride the root), each with the mesh it lies on. The others are via points
// in soft tissue or side sites: counted, not checked.
const q0 = restQpos(model);
applyCouplings(model, q0);
const M0 = new Float32Array(16 * model.bodies.length);
{
  const m64 = new Float64Array(M0.length);
  modelForwardKinematics(createModelFk(model), q0, m64);
  M0.set(m64);
}
const boxes = bones.map((g) => {
  const lo = [Infinity, Infinity, Infinity];
  const hi = [-Infinity, -Infinity, -Infinity];
  const P = g.mesh.positions;
  for (let i = 0; i < P.length; i += 3) {
    const w = worldOf(M0, g.body, [P[i], P[i + 1], P[i + 2]]);
    for (let k = 0; k < 3; k++) {
      lo[k] = Math.min(lo[k], w[k]);
      hi[k] = Math.max(hi[k], w[k]);
    }
  }
  return { lo, hi };
});
const grouping = fitBodies(subjects[0].skeleton, model);
const moveTogether = (a: number, b: number): boolean =>
  a === b ||
  (grouping.supported &&
    grouping.kind[a] === BODY_DRIVEN &&
    grouping.kind[b] === BODY_DRIVEN &&
    grouping.bone[a] === grouping.bone[b]);
const onBone: Array<{ site: number; bone: number }> = [];
const offBone: string[] = [];
const sideSites = new Set(
  model.tendons.flatMap((t) => t.objects.flatMap((o) => (o.kind === 'geom' && o.sidesite >= 0 ? [o.sidesite] : []))),
);
for (let s = 0; s < model.siteNames.length; s++) {
  if (sideSites.has(s) || model.siteNames[s].includes('sidesite')) {
    offBone.push(model.siteNames[s]);
    continue;
  }
  const w = worldOf(M0, model.siteBody[s], sitePos(s));
  let best = -1;
  let bd = Infinity;
  bones.forEach((g, i) => {
    if (!moveTogether(model.siteBody[s], g.body)) return;
    const { lo, hi } = boxes[i];
    if ([0, 1, 2].some((k) => w[k] < lo[k] - 0.005 || w[k] > hi[k] + 0.005)) return;
    const d = closestOnMesh(localOf(M0, 1, g.body, w), g.mesh).distance;
    if (d < bd) {
      bd = d;
      best = i;
    }
  });
  if (best >= 0 && bd <= 0.005) onBone.push({ site: s, bone: best });
  else offBone.push(model.siteNames[s]);
}

function frames(sub: Subject): number[] {
  const n = sub.clip.frameCount;
  return [0, Math.floor(n / 4), Math.floor(n / 2), Math.floor((3 * n) / 4), n - 1];
}

function fitOf(sub: Subject): BodyFit {
  const fit = fitBodies(sub.skeleton, model);
  if (!fit.supported) throw new Error(fit.reason);
  return fit;
}

describe('body pose on every CMU skeleton', () => {
  it('keeps the joint-spanning bones on the ASF joints within 1 mm (rest and sampled frames)', () => {
    let worst = 0;
    for (const sub of subjects) {
      const fit = fitOf(sub);
      const pose = createPose(sub.skeleton);
      const out = createBodyPose(fit);
      const names = new Set(fit.centres.map((c) => model.bodies[c.body].name));
      for (const n of ['femur_r', 'tibia_l', 'talus_r', 'humerus_l', 'ulna_r'])
        expect(names.has(n), `${sub.id} ${n}`).toBe(true);
      for (const f of [-1, ...frames(sub)]) {
        if (f < 0) restPose(sub.skeleton, pose);
        else computePose(sub.skeleton, sub.clip, f, pose);
        updateBodyPose(fit, pose, out);
        for (const c of fit.centres) {
          const p = worldOf(out.matrices, c.body, c.local);
          const T = c.end === 'start' ? pose.starts : pose.ends;
          const d = Math.hypot(p[0] - T[3 * c.bone], p[1] - T[3 * c.bone + 1], p[2] - T[3 * c.bone + 2]);
          worst = Math.max(worst, d);
          expect(d, `${sub.id} frame ${f} ${model.bodies[c.body].name} ${c.end}`).toBeLessThan(0.001);
        }
      }
    }
    expect(worst).toBeLessThan(1e-4);
  });

  it('writes finite similarity matrices for every body, with their scales', () => {
    for (const sub of subjects) {
      const fit = fitOf(sub);
      const pose = createPose(sub.skeleton);
      const out = createBodyPose(fit);
      for (const f of frames(sub)) {
        computePose(sub.skeleton, sub.clip, f, pose);
        updateBodyPose(fit, pose, out);
        const M = out.matrices;
        expect(M.every(Number.isFinite), `${sub.id} frame ${f}`).toBe(true);
        for (let b = 0; b < model.bodies.length; b++) {
          const s = out.scales[b];
          expect(s, `${sub.id} ${model.bodies[b].name}`).toBeGreaterThan(0.5);
          expect(s).toBeLessThan(2);
          for (let i = 0; i < 3; i++) {
            for (let j = 0; j < 3; j++) {
              const d =
                M[16 * b + 4 * i] * M[16 * b + 4 * j] +
                M[16 * b + 4 * i + 1] * M[16 * b + 4 * j + 1] +
                M[16 * b + 4 * i + 2] * M[16 * b + 4 * j + 2];
              expect(Math.abs(d - (i === j ? s * s : 0)), `${sub.id} ${model.bodies[b].name}`).toBeLessThan(1e-4);
            }
          }
        }
      }
    }
  });

  it('keeps every attachment site that is on a bone in the model within 5 mm of that bone on every sampled frame', () => {
    expect(onBone.length + offBone.length).toBe(model.siteNames.length);
    expect(onBone.length).toBeGreaterThan(800);
    let worst = 0;
    let worstModel = 0;
    for (const sub of subjects) {
      const fit = fitOf(sub);
      const pose = createPose(sub.skeleton);
      const out = createBodyPose(fit);
      for (const f of frames(sub).filter((_, i) => i % 2 === 0)) {
        computePose(sub.skeleton, sub.clip, f, pose);
        updateBodyPose(fit, pose, out);
        for (const { site, bone } of onBone) {
          const g = bones[bone];
          const w = worldOf(out.matrices, model.siteBody[site], sitePos(site));
          const s = out.scales[g.body];
          const d = closestOnMesh(localOf(out.matrices, s, g.body, w), g.mesh).distance * s;
          worst = Math.max(worst, d);
          // 5 mm in the model's own size: a bone scaled up by s carries its sites s times as far.
          expect(d, `${sub.id} frame ${f} ${model.siteNames[site]}`).toBeLessThan(0.005 * Math.max(1, s));
          worstModel = Math.max(worstModel, d / s);
        }
      }
    }
    console.log(
      `sites on bone: ${onBone.length} checked, ${offBone.length} off bone in the model; worst ${(worst * 1000).toFixed(2)} mm (${(worstModel * 1000).toFixed(2)} mm at model size)`,
    );
    expect(worstModel).toBeLessThan(0.005);
  });

  it('is left/right symmetric at rest on a symmetric skeleton', () => {
    // Subject 60's skeleton with every left bone made the mirror image of its right partner (x -> -x).
    const asf = structuredClone(subjects.find((s) => s.id === '60')!.asf);
    for (const bone of asf.bones) {
      if (!bone.name.startsWith('l')) continue;
      const r = asf.bones.find((b) => b.name === `r${bone.name.slice(1)}`);
      if (!r) continue;
      bone.direction = [-r.direction[0], r.direction[1], r.direction[2]];
      bone.length = r.length;
      bone.axis = [r.axis[0], -r.axis[1], -r.axis[2]];
    }
    const skeleton = buildSkeleton(asf);
    const fit = fitBodies(skeleton, model);
    if (!fit.supported) throw new Error(fit.reason);
    const pose = restPose(skeleton, createPose(skeleton));
    const out = updateBodyPose(fit, pose, createBodyPose(fit));
    // Pairs that are mirror images in the model itself (about its midsagittal plane x = -0.025 at
    // rest); a few are not (the model gives LTpT_T12's left sites the right sites' coordinates).
    const midX = model.bodies[0].pos[0];
    const names = new Map(model.siteNames.map((n, i) => [n, i]));
    let worst = 0;
    let pairs = 0;
    const asymmetricInModel: string[] = [];
    for (const [name, r] of names) {
      if (!name.endsWith('_r') || name.includes('sidesite')) continue;
      const l = names.get(`${name.slice(0, -2)}_l`);
      if (l === undefined) continue;
      const mr = worldOf(M0, model.siteBody[r], sitePos(r));
      const ml = worldOf(M0, model.siteBody[l], sitePos(l));
      if (Math.hypot(mr[0] - midX + (ml[0] - midX), mr[1] - ml[1], mr[2] - ml[2]) > 0.0005) {
        asymmetricInModel.push(name);
        continue;
      }
      const pr = worldOf(out.matrices, model.siteBody[r], sitePos(r));
      const pl = worldOf(out.matrices, model.siteBody[l], sitePos(l));
      worst = Math.max(worst, Math.hypot(pr[0] + pl[0], pr[1] - pl[1], pr[2] - pl[2]));
      pairs++;
    }
    expect(pairs).toBeGreaterThan(800);
    expect(asymmetricInModel.length).toBeLessThan(10);
    expect(worst).toBeLessThan(0.003);
  });

  it('allocates nothing per frame (the same arrays, reused)', () => {
    const sub = subjects[0];
    const fit = fitOf(sub);
    const pose: Pose = createPose(sub.skeleton);
    const out = createBodyPose(fit);
    const m = out.matrices;
    computePose(sub.skeleton, sub.clip, 3, pose);
    expect(updateBodyPose(fit, pose, out).matrices).toBe(m);
  });

  it('shares one body pose per pose and fit: computed again only when the pose changes', () => {
    const sub = subjects[0];
    const fit = fitOf(sub);
    const pose: Pose = createPose(sub.skeleton);
    const own = createBodyPose(fit);
    computePose(sub.skeleton, sub.clip, 3, pose);
    const first = sharedBodyPose(fit, pose);
    expect(Array.from(first.matrices)).toEqual(Array.from(updateBodyPose(fit, pose, own).matrices));
    // Asked again for the same pose (another layer of the same frame): the same numbers, not
    // recomputed (a mark written into them stays).
    first.matrices[0] = 123;
    expect(sharedBodyPose(fit, pose)).toBe(first);
    expect(first.matrices[0]).toBe(123);
    // Another frame in the same pose object: recomputed.
    computePose(sub.skeleton, sub.clip, 40, pose);
    const next = sharedBodyPose(fit, pose);
    expect(next).toBe(first);
    expect(Array.from(next.matrices)).toEqual(Array.from(updateBodyPose(fit, pose, own).matrices));
    // Another pose object is its own entry.
    const other: Pose = createPose(sub.skeleton);
    computePose(sub.skeleton, sub.clip, 3, other);
    expect(sharedBodyPose(fit, other)).not.toBe(first);
  });
});
