// zlib's inflate and deflate (zlib_fflate.h) over fflate's whole-buffer functions, which the page
// and the Node tests put on globalThis.fflate. A stream takes all its input first: file_util's
// inflate_runs calls inflate() with no input left only after the end of the file, and only then
// is the stream inflated and its output handed out, as much as each call has room for.
#include <emscripten.h>

#include <cstdio>

#include "zlib_fflate.h"

namespace {

// The streams live in JavaScript, by id: their input chunks, then their whole output.
EM_JS(int, z_open, (int deflating), {
  const z = globalThis.isocastZlib || (globalThis.isocastZlib = {next : 1, streams : new Map()});
  const id = z.next++;
  z.streams.set(id, {deflating : deflating != 0, chunks : [], out : null, served : 0, error : ""});
  return id;
});
EM_JS(void, z_take, (int id, const Bytef* data, uInt size), {
  globalThis.isocastZlib.streams.get(id).chunks.push(HEAPU8.slice(data, data + size));
});
// Runs fflate on the whole input; false (and the stream's error set) when it throws.
EM_JS(int, z_finish, (int id), {
  const s = globalThis.isocastZlib.streams.get(id);
  if (s.out) return 1;
  let size = 0;
  for (const c of s.chunks) size += c.length;
  const input = new Uint8Array(size);
  size = 0;
  for (const c of s.chunks) input.set(c, size), size += c.length;
  s.chunks = [];
  try {
    if (typeof fflate == "undefined") throw new Error("fflate is not loaded");
    s.out = s.deflating ? fflate.gzipSync(input) : fflate.decompressSync(input);
    return 1;
  } catch (e) {
    s.error = String(e && e.message || e);
    return 0;
  }
});
// Copies up to `room` bytes of the output to `to`; returns how many, and -1 when none is left.
EM_JS(int, z_serve, (int id, Bytef* to, uInt room), {
  const s = globalThis.isocastZlib.streams.get(id);
  const left = s.out.length - s.served;
  if (left == 0) return -1;
  const n = Math.min(left, room);
  HEAPU8.set(s.out.subarray(s.served, s.served + n), to);
  s.served += n;
  return n;
});
EM_JS(void, z_error, (int id, char* to, int room), {
  stringToUTF8(globalThis.isocastZlib.streams.get(id).error, to, room);
});
EM_JS(void, z_close, (int id), { globalThis.isocastZlib.streams.delete(id); });

thread_local char message[256];

// The caller's next_in and avail_in stay (zlib's contract: they may be set before init).
int open(z_stream* z, bool deflating) {
  z->total_in = z->total_out = 0;
  z->msg = nullptr;
  z->state = z_open(deflating);
  return Z_OK;
}

// Takes the input offered; at the end of it (`finishing`), hands out output.
int step(z_stream* z, bool finishing) {
  if (z->state == 0) return Z_STREAM_ERROR;
  if (z->avail_in > 0) {
    z_take(z->state, z->next_in, z->avail_in);
    z->total_in += z->avail_in;
    z->next_in += z->avail_in;
    z->avail_in = 0;
    if (!finishing) return Z_OK;
  }
  if (!z_finish(z->state)) {
    z_error(z->state, message, sizeof message);
    z->msg = message;
    return Z_DATA_ERROR;
  }
  const int n = z_serve(z->state, z->next_out, z->avail_out);
  if (n < 0) return Z_STREAM_END;
  z->next_out += n;
  z->avail_out -= uInt(n);
  z->total_out += uLong(n);
  return Z_OK;
}

int close(z_stream* z) {
  if (z->state != 0) z_close(z->state);
  z->state = 0;
  return Z_OK;
}

}  // namespace

extern "C" {

int inflateInit2(z_stream* z, int) { return open(z, false); }
int inflate(z_stream* z, int) { return step(z, z->avail_in == 0); }
int inflateReset(z_stream* z) {
  close(z);
  return open(z, false);
}
int inflateEnd(z_stream* z) { return close(z); }

int deflateInit2(z_stream* z, int, int, int, int, int) { return open(z, true); }
int deflate(z_stream* z, int flush) { return step(z, flush == Z_FINISH); }
int deflateEnd(z_stream* z) { return close(z); }

const char* zError(int code) {
  switch (code) {
    case Z_STREAM_END:
      return "stream end";
    case Z_STREAM_ERROR:
      return "stream error";
    case Z_DATA_ERROR:
      return "data error";
    case Z_MEM_ERROR:
      return "insufficient memory";
    case Z_BUF_ERROR:
      return "buffer error";
    default:
      return "";
  }
}

}  // extern "C"
