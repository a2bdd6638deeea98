// Preloaded by `node --require` before the web module's tests: the module's zlib
// (bindings/web/inflate_fflate.cpp) calls fflate on globalThis, as the page's worker has it.
globalThis.fflate = require("../../web/node_modules/fflate");
