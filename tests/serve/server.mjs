// server.mjs: start `dampspec serve --port 0` on the loopback interface for a test, read the URL it
// prints, and stop it with SIGTERM. Every request of the tests goes to 127.0.0.1 only.
// SPDX-License-Identifier: MIT
import { spawn } from 'node:child_process';

export async function startServer(dampspec, args, env) {
  const child = spawn(dampspec, ['serve', '--port', '0', ...args], { env: { ...process.env, ...env },
                                                                     stdio: ['ignore', 'pipe', 'pipe'] });
  let out = '', err = '';
  child.stdout.on('data', (d) => { out += d; });
  child.stderr.on('data', (d) => { err += d; });
  const exited = new Promise((resolve) => child.on('exit', (code, signal) => resolve({ code, signal })));
  for (let i = 0; i < 200 && !/http:\/\/127\.0\.0\.1:\d+\//.test(out); i++) {
    await new Promise((r) => setTimeout(r, 25));
  }
  const m = out.match(/http:\/\/127\.0\.0\.1:(\d+)\//);
  if (!m) {
    child.kill('SIGKILL');
    throw new Error(`dampspec serve did not print its URL: ${out} ${err}`);
  }
  return {
    url: `http://127.0.0.1:${m[1]}`,
    output: () => out,
    errors: () => err,
    async stop() {
      child.kill('SIGTERM');
      return exited;
    },
  };
}
