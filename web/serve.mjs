// Serves the page on 127.0.0.1: web/ at /, the WebAssembly module (build-web/web/) at /wasm/,
// with the COOP/COEP headers that make the page cross-origin isolated, so that the -pthread
// module can run. `node web/serve.mjs [PORT] [--no-isolation]` (0: any free port); prints the
// address. --no-isolation leaves the headers out: the page then runs on one thread.
import {createReadStream, statSync} from "node:fs";
import {createServer} from "node:http";
import {dirname, extname, join, normalize, sep} from "node:path";
import {fileURLToPath} from "node:url";

const here = dirname(fileURLToPath(import.meta.url));
const roots = [["/wasm/", join(here, "..", "build-web", "web")], ["/", here]];
const types = {".html": "text/html", ".js": "text/javascript", ".mjs": "text/javascript",
               ".css": "text/css", ".wasm": "application/wasm", ".json": "application/json",
               ".png": "image/png"};

export function serve(port = 0, isolated = true) {
  const server = createServer((req, res) => {
    const path = decodeURIComponent(new URL(req.url, "http://x").pathname);
    const [prefix, root] = roots.find(([p]) => path.startsWith(p));
    const file = normalize(join(root, path.slice(prefix.length) || "index.html"));
    const headers = isolated ? {"Cross-Origin-Opener-Policy": "same-origin",
                                "Cross-Origin-Embedder-Policy": "require-corp"} : {};
    let size = -1;
    try {
      if (file.startsWith(root + sep) || file === root) size = statSync(file).size;
    } catch {}
    if (size < 0 || file.endsWith(sep)) {
      res.writeHead(404, {...headers, "Content-Type": "text/plain"}).end("not found\n");
      return;
    }
    res.writeHead(200, {...headers, "Content-Length": size,
                        "Content-Type": types[extname(file)] || "application/octet-stream"});
    createReadStream(file).pipe(res);
  });
  return new Promise((resolve) => server.listen(port, "127.0.0.1", () => resolve(server)));
}

if (process.argv[1] === fileURLToPath(import.meta.url)) {
  const port = Number(process.argv.find((a) => /^\d+$/.test(a)) ?? 8080);
  const server = await serve(port, !process.argv.includes("--no-isolation"));
  console.log(`isocast: serving the page at http://127.0.0.1:${server.address().port}/`);
}
