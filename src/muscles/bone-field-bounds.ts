// Local bounds of a bone field's sampled distance F (bone-field.ts), for skipping samples that cannot
// touch (bone-contact.ts): per block of BOUND_BLOCK^3 cells of a grid, a Lipschitz constant K of F
// and a floor, both valid wherever the sampler's clamped point lies in a cell within one block of it.
// So from a point p0 whose clamped point is in block X, any p with |p - p0| < BOUND_BLOCK h (h the
// cell) has F(p) >= F(p0) - K_X |p - p0|: the clamping is 1-Lipschitz, so every clamped point on the
// way from p0 to p is less than BOUND_BLOCK cells from p0's, in X or a block next to it.
// - K: inside a cell, trilinear interpolation's partial derivative along x is bilinear in y and z
//   (and not a function of x), and so on, so |grad F|^2 is convex along each axis and largest at a
//   corner, where grad F h is the three node differences along the cell's edges that meet there.
//   Out of the grid the sampler adds the way to the grid to the clamped point's value: across a
//   clamped face that adds slope 1, along it the face's own derivatives stay, so there |grad F|^2 <=
//   1 + the free axes' part, again largest at a corner. K is the root of the largest of these over
//   the cells of the block and those next to it: 1.31 to 1.70 on the shipped bones (median 1.54;
//   the graph distances' own slope is at most 1, the rest is the kinks next to a surface and the
//   faces), where sqrt 3 times the largest node step along an edge would give 1.73 everywhere.
// - The largest K of a grid's blocks bounds |grad F| everywhere (every cell, and every point beyond
//   a face, is some block's), so F(p) >= F(p0) - K_grid |p - p0| at any distance (FieldBounds.slopes).
// - floor: the sampler's value for a point more than its reach out of the grid is the way to the
//   grid alone, a lower bound of F only where the grid's faces are >= 0. floor = min(0, the least
//   node value of the cells on the grid's faces there), to add to a sample's value (0 where the grid
//   reaches BONE_FIELD_PAD cells beyond its bones, as it does).
import { type BoneField, DIMS, DIMS_STRIDE, NODE_STRIDE, SAMPLE_CELL } from './bone-field.ts';

/** Cells per side of a bounds block. */
export const BOUND_BLOCK = 4;
/** Per grid in FieldBounds.dims (4 ints): block counts along x, y, z, its first block in FieldBounds.blocks. */
const BDIMS_STRIDE = 4;
/** Floats per block in FieldBounds.blocks: K, floor. */
export const BLOCK_STRIDE = 2;

export interface FieldBounds {
  /** Per grid BDIMS_STRIDE ints: blocks along x, y, z and its first block. */
  readonly dims: Int32Array;
  /** BLOCK_STRIDE floats per block (K, floor), x fastest. */
  readonly blocks: Float64Array;
  /** Body units from a sample's point within which its block's bounds hold (BOUND_BLOCK cells). */
  readonly radius: number;
  /** Per grid the largest K of its blocks: a Lipschitz constant of F everywhere (see the header). */
  readonly slopes: Float64Array;
}

const BLOCK_ = BOUND_BLOCK;
const BDIMS_STRIDE_ = BDIMS_STRIDE;
const SAMPLE_CELL_ = SAMPLE_CELL;

/** The bounds of every grid of the field (a few ms: one pass over the nodes). */
export function fieldBounds(field: BoneField): FieldBounds {
  const grids = field.dims.length / DIMS_STRIDE;
  const dims = new Int32Array(grids * BDIMS_STRIDE);
  const parts: Float64Array[] = [];
  let first = 0;
  for (let g = 0; g < grids; g++) {
    const part = gridBounds(field, g, dims);
    dims[g * BDIMS_STRIDE + 3] = first;
    first += part.length / BLOCK_STRIDE;
    parts.push(part);
  }
  const blocks = new Float64Array(first * BLOCK_STRIDE);
  let at = 0;
  for (const p of parts) {
    blocks.set(p, at);
    at += p.length;
  }
  const slopes = new Float64Array(grids);
  for (let g = 0; g < grids; g++) {
    const b = g * BDIMS_STRIDE;
    const end = dims[b + 3] + dims[b] * dims[b + 1] * dims[b + 2];
    for (let i = dims[b + 3]; i < end; i++) slopes[g] = Math.max(slopes[g], blocks[i * BLOCK_STRIDE]);
  }
  return { dims, blocks, radius: BOUND_BLOCK * field.cell, slopes };
}

/**
 * Grid g's blocks: per cell the square of its slope bound (cellSlope2) and (cells on a face) least
 * corner, per block, dilated by one.
 */
function gridBounds(field: BoneField, g: number, dims: Int32Array): Float64Array {
  const d = g * DIMS_STRIDE;
  const nx = field.dims[d + DIMS.nx];
  const ny = field.dims[d + DIMS.ny];
  const nz = field.dims[d + DIMS.nz];
  const start = field.dims[d + DIMS.first];
  const bn = [nx, ny, nz].map((n) => Math.ceil((n - 1) / BOUND_BLOCK));
  dims.set(bn, g * BDIMS_STRIDE);
  const [bx, by, bz] = bn;
  const slope2 = new Float64Array(bx * by * bz);
  const floor = new Float64Array(bx * by * bz);
  const corners = new Float64Array(8);
  for (let k = 0; k < nz - 1; k++) {
    for (let j = 0; j < ny - 1; j++) {
      for (let i = 0; i < nx - 1; i++) {
        const b = (((k / BOUND_BLOCK) | 0) * by + ((j / BOUND_BLOCK) | 0)) * bx + ((i / BOUND_BLOCK) | 0);
        for (let c = 0; c < 8; c++)
          corners[c] =
            field.nodes[(start + ((k + (c >> 2)) * ny + j + ((c >> 1) & 1)) * nx + i + (c & 1)) * NODE_STRIDE];
        const faces =
          (i === 0 || i === nx - 2 ? 1 : 0) | (j === 0 || j === ny - 2 ? 2 : 0) | (k === 0 || k === nz - 2 ? 4 : 0);
        slope2[b] = Math.max(
          slope2[b],
          cellSlope2(corners, faces, field.cell * field.cell) / (field.cell * field.cell),
        );
        if (faces) for (let c = 0; c < 8; c++) floor[b] = Math.min(floor[b], corners[c]);
      }
    }
  }
  const out = new Float64Array(bx * by * bz * BLOCK_STRIDE);
  for (let k = 0; k < bz; k++) {
    for (let j = 0; j < by; j++) {
      for (let i = 0; i < bx; i++) {
        let s = 0;
        let f = 0;
        for (let c = Math.max(0, k - 1); c <= Math.min(bz - 1, k + 1); c++)
          for (let b = Math.max(0, j - 1); b <= Math.min(by - 1, j + 1); b++)
            for (let a = Math.max(0, i - 1); a <= Math.min(bx - 1, i + 1); a++) {
              s = Math.max(s, slope2[(c * by + b) * bx + a]);
              f = Math.min(f, floor[(c * by + b) * bx + a]);
            }
        const o = ((k * by + j) * bx + i) * BLOCK_STRIDE;
        // Grown by a part in 1e6 for the rounding of the bound itself.
        out[o] = Math.sqrt(s) * (1 + 1e-6);
        out[o + 1] = f;
      }
    }
  }
  return out;
}

/**
 * The square of the largest |grad F| h over a cell (corner values v, index x + 2 y + 4 z) and, for a
 * cell on the grid's faces (bits x, y, z of `faces`), over the points beyond them (h2 = h^2): see the header.
 */
function cellSlope2(v: Float64Array, faces: number, h2: number): number {
  let most = 0;
  for (let c = 0; c < 8; c++) {
    // The three edges meeting at corner c: their differences are grad F h there.
    const ex = v[c | 1] - v[c & ~1];
    const ey = v[c | 2] - v[c & ~2];
    const ez = v[c | 4] - v[c & ~4];
    most = Math.max(most, ex * ex + ey * ey + ez * ez);
    // Beyond a face the clamped axis adds the way out (slope 1 across it), the others stay the face's.
    if (faces & 1) most = Math.max(most, ey * ey + ez * ez + h2);
    if (faces & 2) most = Math.max(most, ex * ex + ez * ez + h2);
    if (faces & 4) most = Math.max(most, ex * ex + ey * ey + h2);
  }
  return most;
}

/**
 * The block (index into bounds.blocks / BLOCK_STRIDE) of grid g holding the cell a sample left in
 * io[at + SAMPLE_CELL..] (sampleBoneField: the cell of its clamped point).
 */
export function sampleBlock(bounds: FieldBounds, g: number, io: Float64Array, at: number): number {
  const b = g * BDIMS_STRIDE_;
  const i = (io[at + SAMPLE_CELL_] / BLOCK_) | 0;
  const j = (io[at + SAMPLE_CELL_ + 1] / BLOCK_) | 0;
  const k = (io[at + SAMPLE_CELL_ + 2] / BLOCK_) | 0;
  return bounds.dims[b + 3] + (k * bounds.dims[b + 1] + j) * bounds.dims[b] + i;
}
