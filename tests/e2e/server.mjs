// A tiny static file server for the end-to-end test: serves one folder on 127.0.0.1 on a free
// port, with the MIME types the page needs (application/wasm for streaming compilation).
import http from 'node:http';
import fs from 'node:fs';
import path from 'node:path';

const TYPES = {
  '.html': 'text/html; charset=utf-8',
  '.js': 'text/javascript; charset=utf-8',
  '.mjs': 'text/javascript; charset=utf-8',
  '.css': 'text/css; charset=utf-8',
  '.wasm': 'application/wasm',
  '.json': 'application/json',
  '.webmanifest': 'application/manifest+json',
  '.svg': 'image/svg+xml',
  '.png': 'image/png',
  '.ico': 'image/x-icon',
  '.txt': 'text/plain; charset=utf-8',
};

function listen(handler) {
  return new Promise((resolve, reject) => {
    const server = http.createServer(handler);
    server.on('error', reject);
    server.listen(0, '127.0.0.1', () => {
      const { port } = server.address();
      resolve({
        port,
        url: `http://127.0.0.1:${port}/`,
        close: () => new Promise((r) => server.close(() => r())),
      });
    });
  });
}

/** Serves the files under `root`; `/` is `index.html`. Paths outside `root` are refused.
 * With `prefix` (e.g. '/cdpr/', as a project page at https://USER.github.io/cdpr/) the files
 * are served under that path alone (its url ends with it), the path without its last slash
 * redirects to it as GitHub Pages does, and everything else is 404. `setRoot(dir)` serves
 * another folder from then on, on the same origin (a new release of the site). */
export async function serveDir(root, { prefix = '/' } = {}) {
  let base = path.resolve(root);
  const served = await listen((req, res) => {
    const url = new URL(req.url, 'http://x');
    if (prefix !== '/' && url.pathname === prefix.slice(0, -1)) {
      res.writeHead(301, { location: prefix + url.search }).end();
      return;
    }
    if (!url.pathname.startsWith(prefix)) {
      res.writeHead(404, { 'content-type': 'text/plain' }).end('not found');
      return;
    }
    let file = path.join(base, decodeURIComponent(url.pathname.slice(prefix.length - 1)));
    if (!file.startsWith(base)) {
      res.writeHead(403).end();
      return;
    }
    if (fs.existsSync(file) && fs.statSync(file).isDirectory()) file = path.join(file, 'index.html');
    fs.readFile(file, (err, body) => {
      if (err) {
        res.writeHead(404, { 'content-type': 'text/plain' }).end('not found');
        return;
      }
      res.writeHead(200, {
        'content-type': TYPES[path.extname(file)] || 'application/octet-stream',
        'cache-control': 'no-store',
      });
      res.end(body);
    });
  });
  return {
    ...served,
    url: served.url.replace(/\/$/, prefix),
    setRoot: (dir) => {
      base = path.resolve(dir);
    },
  };
}

/** Serves one HTML page at every path (the host page of the embed check, on another origin). */
export function serveHtml(html) {
  return listen((req, res) => {
    if (req.url === '/favicon.ico') {
      res.writeHead(204).end();
      return;
    }
    res.writeHead(200, { 'content-type': 'text/html; charset=utf-8', 'cache-control': 'no-store' }).end(html);
  });
}
