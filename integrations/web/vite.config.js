// Vite build of the editor. The shader library is imported from shaderlib/glsl at build time (`?raw`),
// so the repository root must be readable by the dev server too.
import { defineConfig } from 'vite';
import { fileURLToPath } from 'node:url';

const repoRoot = fileURLToPath(new URL('../..', import.meta.url));

export default defineConfig({
  base: './',
  server: {
    fs: { allow: [repoRoot] },
    // `npm run dev` against a running `lcsn serve --port 8080`: the API stays in the C++ core.
    proxy: { '/api': process.env.LCSN_API || 'http://127.0.0.1:8080' },
  },
  build: { target: 'es2022', chunkSizeWarningLimit: 1000 },
  test: { include: ['test/**/*.test.js'], environment: 'node' },
});
