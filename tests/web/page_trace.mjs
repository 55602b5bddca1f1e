// Where a bench page's frame goes on the page's own thread (docs/web.md,
// "The page's own thread"): records a Chromium trace of one bench-page run
// and prints, over its timed frames, the page's event-loop turns and the
// busy time of the page's main thread and of the GPU process's main thread
// (nested tasks counted once: only ThreadControllerImpl::RunTask).
//   node tests/web/page_trace.mjs APP-URL [QUERY]
// QUERY defaults to the seed's Phong at 640x480, 300 frames, throughput.
// Needs what tests/web/run.sh needs, and a served site (frame_compare.sh
// serves one; so does `python3 -m http.server -d DIR`).
import { chromium } from 'playwright-core';
import { mkdtempSync, readFileSync } from 'node:fs';
import { join } from 'node:path';
import { tmpdir } from 'node:os';

const [appUrl, query = 'bench=1&w=640&h=480&frames=300&readback=end#v1&sh=phong'] = process.argv.slice(2);
if (!appUrl) {
  console.error('usage: node page_trace.mjs APP-URL [QUERY]');
  process.exit(2);
}
const path = join(mkdtempSync(join(tmpdir(), 'phong-lab-trace-')), 'trace.json');
const browser = await chromium.launch({
  executablePath: process.env.CHROMIUM || '/usr/bin/chromium', headless: true,
  args: ['--headless', '--no-sandbox', '--disable-quic', '--no-first-run', '--disable-background-networking'],
});
const page = await browser.newPage({ viewport: { width: 1000, height: 640 }, deviceScaleFactor: 1 });
await browser.startTracing(page, { path, categories: ['devtools.timeline', 'toplevel', 'gpu', 'blink'] });
await page.goto(`${appUrl}/?${query}`);
await page.waitForFunction(() => /^(DONE|ERROR) /.test(document.title), null, { timeout: 300000 });
await browser.stopTracing();
const title = await page.title();
await browser.close();
if (!title.startsWith('DONE ')) throw new Error(title);
const result = JSON.parse(title.slice(5));

const trace = JSON.parse(readFileSync(path, 'utf8'));
const events = Array.isArray(trace) ? trace : trace.traceEvents;
const threads = new Map();
for (const e of events) if (e.ph === 'M' && e.name === 'thread_name') threads.set(`${e.pid}/${e.tid}`, e.args.name);
const thread = (e) => threads.get(`${e.pid}/${e.tid}`) || '?';
// The page's run: from its first event-loop turn (a MessagePort message
// each, the warm-up's first frame) over the time its frames took, warm-up
// included (the bench page's 10 frames, at the timed frames' pace). A
// waiting loop that never sleeps shows as many turns a frame.
const turns = events.filter((e) => e.ph === 'X' && e.name === 'MessagePort::Accept').map((e) => e.ts).sort((a, b) => a - b);
const frames = result.frames + 10;
const [t0, t1] = [turns[0], turns[0] + frames * result.median_ms * 1000];
const busy = new Map();
for (const e of events) {
  if (e.ph !== 'X' || e.ts < t0 || e.ts > t1 || e.name !== 'ThreadControllerImpl::RunTask') continue;
  busy.set(thread(e), (busy.get(thread(e)) || 0) + e.dur / 1000);
}
const inWindow = turns.filter((t) => t >= t0 && t <= t1).length;
console.log(`${result.frames} frames and 10 untimed, ${result.median_ms.toFixed(2)} ms a timed frame (${result.readback}); over their span from the first turn:`);
console.log(`  event-loop turns a frame: ${(inWindow / frames).toFixed(1)}`);
for (const name of ['CrRendererMain', 'CrGpuMain']) {
  console.log(`  ${name} busy: ${((busy.get(name) || 0) / frames).toFixed(2)} ms a frame of ${((t1 - t0) / 1000 / frames).toFixed(2)}`);
}
