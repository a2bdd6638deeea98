// The part of zlib's API that src/io uses to inflate (file_util.cpp), for the web build: Debian
// ships zlib's headers and native libraries only, and emscripten's zlib port downloads at build
// time. Implemented by inflate_fflate.cpp over fflate, the page's JavaScript inflater. Named
// apart from zlib's own zlib.h, which the native build includes, so that neither is taken for
// the other.
#pragma once

#ifdef __cplusplus
extern "C" {
#endif

typedef unsigned char Bytef;
typedef unsigned int uInt;
typedef unsigned long uLong;

typedef struct z_stream_s {
  Bytef* next_in;
  uInt avail_in;
  uLong total_in;
  Bytef* next_out;
  uInt avail_out;
  uLong total_out;
  const char* msg;
  int state;  // the JavaScript stream's id; 0 before init
} z_stream;

#define Z_NO_FLUSH 0
#define Z_FINISH 4
#define Z_OK 0
#define Z_STREAM_END 1
#define Z_NEED_DICT 2
#define Z_STREAM_ERROR (-2)
#define Z_DATA_ERROR (-3)
#define Z_MEM_ERROR (-4)
#define Z_BUF_ERROR (-5)
#define Z_DEFAULT_COMPRESSION (-1)
#define Z_DEFLATED 8
#define Z_DEFAULT_STRATEGY 0

// window_bits is ignored: gzip, zlib or raw deflate is told from the stream's first bytes.
int inflateInit2(z_stream* z, int window_bits);
int inflate(z_stream* z, int flush);
int inflateReset(z_stream* z);
int inflateEnd(z_stream* z);
const char* zError(int code);
// Whole-buffer gzip, which write_gzip (file_util.cpp) asks for; the page writes no files.
int deflateInit2(z_stream* z, int level, int method, int window_bits, int mem_level, int strategy);
int deflate(z_stream* z, int flush);
int deflateEnd(z_stream* z);

#ifdef __cplusplus
}
#endif
