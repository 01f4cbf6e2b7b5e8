// Shared by the browser tests: Debian's Chromium driven by puppeteer-core
// (which never downloads a browser), a page opened from file:// with every
// console error, page error and request recorded, and a PNG reader for the
// screenshot checks. A missing Chromium or puppeteer-core skips (exit 77,
// CTest's SKIP_RETURN_CODE) with the reason.
import fs from 'node:fs';
import os from 'node:os';
import path from 'node:path';
import zlib from 'node:zlib';
import { pathToFileURL } from 'node:url';

export const SKIP = 77;

export function skip(reason) {
  console.log(`SKIP: ${reason}`);
  process.exit(SKIP);
}

export async function launch() {
  const executablePath = process.env.STRATA_CHROMIUM || '/usr/bin/chromium';
  if (!fs.existsSync(executablePath)) {
    skip(`no Chromium at ${executablePath} (scripts/install-deps.sh installs Debian's chromium; STRATA_CHROMIUM names another)`);
  }
  let puppeteer;
  try {
    puppeteer = (await import('puppeteer-core')).default;
  } catch (e) {
    skip(`puppeteer-core is not installed in tests/browser (scripts/install-deps.sh runs npm ci there): ${e.message}`);
  }
  const userDataDir = fs.mkdtempSync(path.join(os.tmpdir(), 'strata-chromium-'));
  const browser = await puppeteer.launch({
    executablePath,
    headless: true,
    userDataDir,
    // Without the background-networking flags Chromium reaches out on its
    // own (component updates, sync, QUIC probes), which this test would count.
    args: [
      '--headless', '--no-sandbox', '--disable-gpu', '--disable-quic', '--no-first-run',
      '--disable-background-networking', '--disable-component-update', '--disable-sync',
    ],
    defaultViewport: { width: 1280, height: 800, deviceScaleFactor: 1 },
  });
  const close = async () => {
    await browser.close();
    fs.rmSync(userDataDir, { recursive: true, force: true });
  };
  return { browser, close };
}

// Opens `file` and records what would break "self-contained, no errors".
export async function open(browser, file) {
  const page = await browser.newPage();
  const url = pathToFileURL(file).href;
  const problems = { console: [], errors: [], requests: [], failed: [] };
  page.on('console', (m) => {
    if (m.type() === 'error') problems.console.push(m.text());
  });
  page.on('pageerror', (e) => problems.errors.push(String(e)));
  page.on('request', (r) => {
    if (r.url() !== url && !r.url().startsWith(url + '#')) problems.requests.push(r.url());
  });
  page.on('requestfailed', (r) => problems.failed.push(r.url()));
  await page.goto(url, { waitUntil: 'load' });
  return { page, url, problems };
}

// A PNG file's size and pixels (8-bit RGB or RGBA, not interlaced: what
// Chromium writes), as { width, height, channels, pixels }.
export function readPng(file) {
  const buf = fs.readFileSync(file);
  if (buf.readUInt32BE(0) !== 0x89504e47) throw new Error(`${file}: not a PNG`);
  let off = 8;
  let width = 0, height = 0, colourType = 0, depth = 0, interlace = 0;
  const idat = [];
  while (off < buf.length) {
    const len = buf.readUInt32BE(off);
    const type = buf.toString('latin1', off + 4, off + 8);
    const body = buf.subarray(off + 8, off + 8 + len);
    if (type === 'IHDR') {
      width = body.readUInt32BE(0);
      height = body.readUInt32BE(4);
      depth = body[8];
      colourType = body[9];
      interlace = body[12];
    } else if (type === 'IDAT') {
      idat.push(body);
    }
    off += 12 + len;
  }
  if (depth !== 8 || interlace !== 0 || (colourType !== 2 && colourType !== 6)) {
    throw new Error(`${file}: PNG of depth ${depth}, colour type ${colourType}, interlace ${interlace} not read here`);
  }
  const channels = colourType === 6 ? 4 : 3;
  const raw = zlib.inflateSync(Buffer.concat(idat));
  const stride = width * channels;
  const pixels = Buffer.alloc(height * stride);
  for (let y = 0; y < height; ++y) {
    const filter = raw[y * (stride + 1)];
    const line = raw.subarray(y * (stride + 1) + 1, (y + 1) * (stride + 1));
    const out = pixels.subarray(y * stride, (y + 1) * stride);
    const prev = y > 0 ? pixels.subarray((y - 1) * stride, y * stride) : null;
    for (let i = 0; i < stride; ++i) {
      const a = i >= channels ? out[i - channels] : 0;
      const b = prev ? prev[i] : 0;
      const c = prev && i >= channels ? prev[i - channels] : 0;
      let v = line[i];
      if (filter === 1) v += a;
      else if (filter === 2) v += b;
      else if (filter === 3) v += (a + b) >> 1;
      else if (filter === 4) {
        const p = a + b - c;
        const pa = Math.abs(p - a), pb = Math.abs(p - b), pc = Math.abs(p - c);
        v += pa <= pb && pa <= pc ? a : pb <= pc ? b : c;
      }
      out[i] = v & 255;
    }
  }
  return { width, height, channels, pixels };
}

// How many distinct colours (quantised to 4 bits a channel) an image has,
// and the share of its most common one.
export function colourStats(img) {
  const counts = new Map();
  const n = img.width * img.height;
  for (let i = 0; i < n; ++i) {
    const o = i * img.channels;
    const key = ((img.pixels[o] >> 4) << 8) | ((img.pixels[o + 1] >> 4) << 4) | (img.pixels[o + 2] >> 4);
    counts.set(key, (counts.get(key) || 0) + 1);
  }
  let top = 0;
  for (const c of counts.values()) top = Math.max(top, c);
  return { colours: counts.size, dominantShare: top / n };
}
