// NIfTI-1 and NIfTI-2 in the page: nifti-reader-js (npm) reads the header, the browser's
// DecompressionStream inflates .nii.gz off the main thread's critical path, and the worker hands
// the fields and voxels to the module (bindings/web/nifti_volume.h), which decodes them as the
// native reader does. niftilib, which the native reader uses, is not available as source here.
import * as nifti from "nifti-reader-js";

async function gunzip(bytes) {
  const stream = new Blob([bytes]).stream().pipeThrough(new DecompressionStream("gzip"));
  return new Uint8Array(await new Response(stream).arrayBuffer());
}

// The voxel-to-world rows as the native reader takes them: sform when its code is set, else
// qform (nifti-reader-js's affine, which prefers qform only when its code is higher), else null
// (pixdim's scaling).
function affineOf(header, buffer, version) {
  if (header.sform_code > 0) {
    const view = new DataView(buffer);
    const rows = [];
    for (let r = 0; r < 3; ++r) {
      rows.push([]);
      for (let c = 0; c < 4; ++c)
        rows[r].push(version === 1 ? view.getFloat32(280 + (r * 4 + c) * 4, header.littleEndian)
                                   : view.getFloat64(400 + (r * 4 + c) * 8, header.littleEndian));
    }
    return rows;
  }
  return header.qform_code > 0 ? header.affine.slice(0, 3).map((row) => row.slice()) : null;
}

// {header, voxels} for the worker (the voxels of every time step), or an Error naming the file.
export async function readNifti(name, bytes) {
  if (bytes.length >= 2 && bytes[0] === 0x1f && bytes[1] === 0x8b) {
    try {
      bytes = await gunzip(bytes);
    } catch (e) {
      throw new Error(`${name}: corrupt gzip data (${e.message})`);
    }
  }
  const buffer = bytes.buffer.slice(bytes.byteOffset, bytes.byteOffset + bytes.byteLength);
  const version = nifti.isNIFTI1(buffer) ? 1 : nifti.isNIFTI2(buffer) ? 2 : 0;
  if (!version) throw new Error(`${name}: not a NIfTI-1 or NIfTI-2 file (no "n+1"/"n+2" magic)`);
  let header;
  try {
    header = nifti.readHeader(buffer);
  } catch (e) {
    throw new Error(`${name}: bad or truncated NIfTI header (${e.message})`);
  }
  const dim = header.dims;
  if (dim[0] < 3 || dim[0] > 7)
    throw new Error(`${name}: is not a volume (dim[0] = ${dim[0]}); only 3-D volumes and ` +
                    "4-D time series can be loaded");
  for (let a = 5; a <= dim[0]; ++a)
    if (dim[a] > 1)
      throw new Error(`${name}: has more than 4 dimensions (dim[${a}] = ${dim[a]}); only 3-D ` +
                      "volumes and 4-D time series (dim[4]) can be loaded");
  const offset = Math.floor(header.vox_offset);
  if (offset >= bytes.length)
    throw new Error(`${name}: truncated: the voxel data would start at byte ${offset} of a ` +
                    `${bytes.length}-byte file`);
  return {
    header: {
      name,
      dims: [dim[1], dim[2], dim[3]],
      time_steps: dim[0] >= 4 ? Math.max(1, dim[4]) : 1,
      voxel_bytes: bytes.length - offset,
      datatype: header.datatypeCode,
      little_endian: header.littleEndian,
      slope: header.scl_slope,
      inter: header.scl_inter,
      affine: affineOf(header, buffer, version),
      pixdim: [header.pixDims[1], header.pixDims[2], header.pixDims[3]],
    },
    voxels: bytes.subarray(offset),
  };
}
