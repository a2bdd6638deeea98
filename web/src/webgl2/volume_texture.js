// The volume as a 3-D integer or float texture read by texelFetch (R8UI, R8I, R16UI, R16I, or
// R32F for every other type, converted by the module as the CPU's sampler converts), split as
// the native GL backend splits it (src/gl/volume_texture.cpp) when an axis is wider than
// MAX_3D_TEXTURE_SIZE, or than a brick size forced smaller: bricks overlapping by one voxel,
// packed side by side into one atlas texture, with a table of their offsets. A volume that no
// atlas holds, or that the GPU has no memory for, is refused with the limit it breaks: WebGL
// tells no free memory (native GL asks NVX/ATI), so the driver's GL_OUT_OF_MEMORY is that limit.
const FORMATS = {
  u8: ["R8UI", "RED_INTEGER", "UNSIGNED_BYTE", Uint8Array],
  i8: ["R8I", "RED_INTEGER", "BYTE", Int8Array],
  u16: ["R16UI", "RED_INTEGER", "UNSIGNED_SHORT", Uint16Array],
  i16: ["R16I", "RED_INTEGER", "SHORT", Int16Array],
  f32: ["R32F", "RED", "FLOAT", Float32Array],
};

import {UNITS} from "./programs.js";

const mib = (bytes) => `${(bytes / 2 ** 20).toFixed(1)} MiB`;

// Bricks per axis, their stride and the atlas' slot size, as VolumeTexture::upload has them.
export function brickLayout(dims, side) {
  const grid = [], stride = [], cell = [];
  for (let a = 0; a < 3; ++a) {
    const d = dims[a];
    grid[a] = d <= side ? 1 : Math.floor((d - 2) / (side - 1)) + 1;
    stride[a] = grid[a] === 1 ? d : Math.floor((d - 2) / grid[a]) + 1;
    cell[a] = grid[a] === 1 ? d : stride[a] + 1;
  }
  return {grid, stride, cell, count: grid[0] * grid[1] * grid[2]};
}

function intTexture(gl, unit, target) {
  const t = gl.createTexture();
  gl.activeTexture(gl.TEXTURE0 + unit);
  gl.bindTexture(target, t);
  // Integer and 32-bit float textures are complete only unfiltered.
  gl.texParameteri(target, gl.TEXTURE_MIN_FILTER, gl.NEAREST);
  gl.texParameteri(target, gl.TEXTURE_MAG_FILTER, gl.NEAREST);
  gl.texParameteri(target, gl.TEXTURE_WRAP_S, gl.CLAMP_TO_EDGE);
  gl.texParameteri(target, gl.TEXTURE_WRAP_T, gl.CLAMP_TO_EDGE);
  return t;
}

// A 2-D texture of `count` texels, `width` a row (row count within the limit), from `data`.
export function tableTexture(gl, unit, data, texelWords, internal, format, type, what) {
  const max = gl.getParameter(gl.MAX_TEXTURE_SIZE);
  const count = Math.max(1, Math.ceil(data.length / texelWords));
  const width = Math.min(count, max);
  const rows = Math.ceil(count / width);
  if (rows > max)
    throw new Error(`${what}: ${count} texels, more than a ${max} x ${max} texture holds ` +
                    "(MAX_TEXTURE_SIZE)");
  const padded = new data.constructor(width * rows * texelWords);
  padded.set(data);
  const t = intTexture(gl, unit, gl.TEXTURE_2D);
  gl.texImage2D(gl.TEXTURE_2D, 0, gl[internal], width, rows, 0, gl[format], gl[type], padded);
  return t;
}

// Uploads the session's volume; {texture, bricks (offsets' texture or null), grid, stride,
// count, format, bytes}. `what` names the volume in messages. `limits`: maxBrick, a brick side
// forced smaller (?brick=N); max3d, MAX_3D_TEXTURE_SIZE lowered as a smaller GPU's (?max3d=N:
// 256 on some phones); 0 for none.
export function uploadVolume(gl, volume, voxels, what, {maxBrick = 0, max3d = 0} = {}) {
  const [internal, format, type, Array] = FORMATS[volume.format];
  const dims = volume.dims;
  const gpuMax = gl.getParameter(gl.MAX_3D_TEXTURE_SIZE);
  const lowered = max3d > 1 && max3d < gpuMax;
  const max = lowered ? max3d : gpuMax;
  const forced = maxBrick > 1 && maxBrick < max;
  const side = forced ? maxBrick : max;
  const b = brickLayout(dims, side);
  const name = `${what} (${dims.join(" x ")} ${internal})`;
  let atlas = dims.slice(), slots = [1, 1, 1];
  if (b.count > 1) {
    const fit = b.cell.map((c) => Math.floor(max / c));
    slots = [Math.min(b.count, fit[0]), 0, 0];
    slots[1] = Math.min(Math.floor((b.count - 1) / slots[0]) + 1, fit[1]);
    slots[2] = Math.floor((b.count - 1) / (slots[0] * slots[1])) + 1;
    if (slots[2] > fit[2])
      throw new Error(`${name} needs ${b.count} bricks of ${b.cell.join(" x ")}, more than one ` +
                      `3-D texture holds (MAX_3D_TEXTURE_SIZE is ${max}` +
                      `${lowered ? `, lowered by ?max3d from the GPU's ${gpuMax}` : ""}` +
                      `${forced ? ", bricks forced smaller" : ""})`);
    atlas = b.cell.map((c, a) => c * slots[a]);
  }
  const bytes = atlas[0] * atlas[1] * atlas[2] * Array.BYTES_PER_ELEMENT;
  const outOfMemory = () => new Error(`${name} needs ${mib(bytes)} of texture memory, more ` +
                                      "than the GPU has free (GL_OUT_OF_MEMORY)");
  while (gl.getError() !== gl.NO_ERROR) {}
  const texture = intTexture(gl, UNITS.u_volume, gl.TEXTURE_3D);
  gl.texStorage3D(gl.TEXTURE_3D, 1, gl[internal], atlas[0], atlas[1], atlas[2]);
  if (gl.getError() === gl.OUT_OF_MEMORY) {
    gl.deleteTexture(texture);
    throw outOfMemory();
  }
  // WebGL reads no shared memory (the threaded module's heap): the voxels are copied once.
  const data = new Array(voxels.slice().buffer);
  const offsets = new Int32Array(4 * b.count);
  gl.pixelStorei(gl.UNPACK_ALIGNMENT, 1);
  gl.pixelStorei(gl.UNPACK_ROW_LENGTH, dims[0]);
  gl.pixelStorei(gl.UNPACK_IMAGE_HEIGHT, dims[1]);
  for (let id = 0; id < b.count; ++id) {
    const bi = [id % b.grid[0], Math.floor(id / b.grid[0]) % b.grid[1],
                Math.floor(id / (b.grid[0] * b.grid[1]))];
    const slot = [id % slots[0], Math.floor(id / slots[0]) % slots[1],
                  Math.floor(id / (slots[0] * slots[1]))];
    const o = [], at = [], n = [];
    for (let a = 0; a < 3; ++a) {
      o[a] = bi[a] * b.stride[a];
      at[a] = slot[a] * b.cell[a];
      n[a] = Math.min(b.cell[a], dims[a] - o[a]);
      offsets[4 * id + a] = at[a] - o[a];
    }
    gl.pixelStorei(gl.UNPACK_SKIP_PIXELS, o[0]);
    gl.pixelStorei(gl.UNPACK_SKIP_ROWS, o[1]);
    gl.pixelStorei(gl.UNPACK_SKIP_IMAGES, o[2]);
    gl.texSubImage3D(gl.TEXTURE_3D, 0, at[0], at[1], at[2], n[0], n[1], n[2], gl[format],
                     gl[type], data);
  }
  for (const p of ["UNPACK_ROW_LENGTH", "UNPACK_IMAGE_HEIGHT", "UNPACK_SKIP_PIXELS",
                   "UNPACK_SKIP_ROWS", "UNPACK_SKIP_IMAGES"])
    gl.pixelStorei(gl[p], 0);
  const error = gl.getError();
  if (error === gl.OUT_OF_MEMORY) {
    gl.deleteTexture(texture);
    throw outOfMemory();
  }
  if (error !== gl.NO_ERROR) {
    gl.deleteTexture(texture);
    throw new Error(`${name}: the volume's upload failed (WebGL error 0x${error.toString(16)})`);
  }
  const bricks = b.count > 1 ? tableTexture(gl, UNITS.u_bricks, offsets, 4, "RGBA32I", "RGBA_INTEGER",
                                            "INT", `${what}'s brick table`) : null;
  return {texture, bricks, grid: b.grid, stride: b.stride, count: b.count,
          format: volume.format, bytes};
}
