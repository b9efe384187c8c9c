// Static file server for the Godot 4.6 web export and the test page, on 127.0.0.1 with an
// ephemeral port. The export's Engine checks cross-origin isolation, hence COOP / COEP on every
// response.
import http from 'node:http';
import fs from 'node:fs';
import path from 'node:path';

const MIME = {
  '.html': 'text/html; charset=utf-8', '.js': 'text/javascript', '.mjs': 'text/javascript',
  '.wasm': 'application/wasm', '.pck': 'application/octet-stream', '.png': 'image/png',
};

// roots: { urlPrefix: directory }, e.g. { '/godot/': '.../godot', '/': here }. Resolves to the
// running server and its base URL.
export function serve(roots) {
  const server = http.createServer((req, res) => {
    const url = decodeURIComponent(new URL(req.url, 'http://x').pathname);
    const prefix = Object.keys(roots).sort((a, b) => b.length - a.length).find((p) => url.startsWith(p));
    const file = prefix && path.resolve(roots[prefix], '.' + url.slice(prefix.length - 1));
    if (!file || !file.startsWith(path.resolve(roots[prefix])) || !fs.existsSync(file) || !fs.statSync(file).isFile()) {
      res.writeHead(404).end();
      return;
    }
    res.writeHead(200, {
      'Content-Type': MIME[path.extname(file)] || 'application/octet-stream',
      'Cross-Origin-Opener-Policy': 'same-origin',
      'Cross-Origin-Embedder-Policy': 'require-corp',
      'Cache-Control': 'no-store',
    });
    fs.createReadStream(file).pipe(res);
  });
  return new Promise((resolve, reject) => {
    server.once('error', reject);
    server.listen(0, '127.0.0.1', () => resolve({ server, base: `http://127.0.0.1:${server.address().port}` }));
  });
}
