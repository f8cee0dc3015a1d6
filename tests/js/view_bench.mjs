// Opens the view for 10 s in headless chromium and prints
// "received_fps,drawn_fps,bytes_per_frame" averaged over the last 6 s.
// Usage: node view_bench.mjs URL SCREENSHOT.png
import { chromium } from 'playwright-core';

const [url, shot] = process.argv.slice(2);
const browser = await chromium.launch({
  executablePath: '/usr/bin/chromium', headless: true,
  args: ['--no-sandbox', '--disable-gpu', '--disable-quic', '--no-first-run', '--disable-background-networking', '--disable-component-update', '--disable-sync'],
});
const page = await browser.newPage({ viewport: { width: 1280, height: 800 } });
await page.goto(url);
await page.waitForTimeout(4000);
const a = await page.evaluate(() => window.autodrone.stats());
await page.waitForTimeout(6000);
const b = await page.evaluate(() => window.autodrone.stats());
await page.screenshot({ path: shot });
await browser.close();
const secs = 6, frames = b.framesReceived - a.framesReceived;
console.log(`${(frames / secs).toFixed(1)},${((b.framesDrawn - a.framesDrawn) / secs).toFixed(1)},${Math.round((b.bytesReceived - a.bytesReceived) / Math.max(frames, 1))}`);
