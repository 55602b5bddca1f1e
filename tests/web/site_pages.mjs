// The site's pages (scripts/site.sh): docs/*.md as HTML in OUT/docs, their
// images beside them, and OUT/index.html. Every link is relative, so the
// folder works under any sub-path of any static host.
//
// usage: node tests/web/site_pages.mjs DOCS OUT
import { readFileSync, writeFileSync, readdirSync, copyFileSync, mkdirSync, cpSync } from 'node:fs';
import { join, basename } from 'node:path';
import { marked } from 'marked';

const [docs, out] = process.argv.slice(2);
mkdirSync(join(out, 'docs'), { recursive: true });

const STYLE = `body{max-width:52rem;margin:2rem auto;padding:0 1rem;font-family:sans-serif;line-height:1.5;background:#1b1b1b;color:#ddd}
a{color:#8cf}code,pre{background:#2a2a2a}pre{padding:.5rem;overflow:auto}table{border-collapse:collapse}td,th{border:1px solid #444;padding:.2rem .4rem}img{max-width:100%}`;
const page = (title, body) => `<!DOCTYPE html>
<html lang="en"><head><meta charset="utf-8"><meta name="viewport" content="width=device-width, initial-scale=1.0">
<title>${title}</title><style>${STYLE}</style></head><body>
${body}</body></html>
`;

// A link to another doc (`probe.md#x`) becomes its page (`probe.html#x`);
// files beside the docs (images, the bench's CSVs and logs, copied below)
// stay links; one out of docs/ (`../src/…`, the README) or to a folder
// (a static host lists none) stays text, as it is not shipped.
const renderer = {
  link({ href, tokens }) {
    const text = this.parser.parseInline(tokens);
    const m = /^([a-z0-9_-]+)\.md(#.*)?$/i.exec(href);
    if (m) return `<a href="${m[1]}.html${m[2] ?? ''}">${text}</a>`;
    const shipped = !href.startsWith('../') && /\.(png|svg|csv|log|txt|json)$/.test(href);
    if (/^(https?:|#)/.test(href) || shipped) return `<a href="${href}">${text}</a>`;
    return text;
  },
};
marked.use({ renderer });

const names = readdirSync(docs).filter((f) => f.endsWith('.md')).sort();
for (const f of names) {
  const md = readFileSync(join(docs, f), 'utf8');
  const title = (/^# (.*)$/m.exec(md) ?? [, f])[1];
  const body = `<p><a href="../index.html">phong-lab</a> · <a href="index.html">docs</a></p>\n${marked.parse(md)}`;
  writeFileSync(join(out, 'docs', f.replace(/\.md$/, '.html')), page(title, body));
}
for (const f of readdirSync(docs).filter((f) => /\.(png|svg)$/.test(f))) copyFileSync(join(docs, f), join(out, 'docs', f));
// The committed bench runs the accuracy page links to and shows.
cpSync(join(docs, 'bench'), join(out, 'docs', 'bench'), { recursive: true });

const list = names.map((f) => {
  const title = (/^# (.*)$/m.exec(readFileSync(join(docs, f), 'utf8')) ?? [, f])[1];
  return `<li><a href="${basename(f, '.md')}.html">${title}</a></li>`;
}).join('\n');
writeFileSync(join(out, 'docs', 'index.html'), page('phong-lab docs', `<p><a href="../index.html">phong-lab</a></p><h1>Docs</h1><ul>\n${list}\n</ul>`));
writeFileSync(join(out, 'index.html'), page('phong-lab', `<h1>phong-lab</h1>
<p>See, measure and test the Phong reflection model on the GPU, in the browser (WebGPU, else WebGL2).</p>
<ul>
<li><a href="app/">The viewer</a>: the seed torus; every parameter in the panel, <kbd>?</kbd> lists the keys.</li>
<li><a href="app/?bench=seed&amp;shading=phong&amp;w=640&amp;h=480&amp;frames=200">The bench page</a>: 200 frames of the seed, timed; its title holds the result.</li>
<li><a href="docs/index.html">The docs</a>: <a href="docs/viewer.html">the viewer</a>, <a href="docs/conventions.html">conventions</a>, <a href="docs/your-model.html">your own model</a>, <a href="docs/probe.html">the probe</a>.</li>
</ul>`));
console.log(`site pages: ${names.length} docs, index`);
