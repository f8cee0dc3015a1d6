// Drives the live view in Debian's chromium (headless, no network beyond
// localhost) and checks what a user would: the map loads, drones move, pause
// stops the clock, a click places an order that the server accepts, and the
// page keeps its frame rate. Usage: node view_test.mjs small|thousand URL WORK
import { chromium } from 'playwright-core';

const [mode, url, work] = process.argv.slice(2);
const checks = [];
function check(ok, what) {
  checks.push({ ok, what });
  console.log(`${ok ? 'ok  ' : 'FAIL'} ${what}`);
}

const browser = await chromium.launch({
  executablePath: '/usr/bin/chromium',
  headless: true,
  args: ['--no-sandbox', '--disable-gpu', '--disable-quic', '--no-first-run', '--disable-background-networking',
         '--disable-component-update', '--disable-sync'],  // playwright gives it a new empty profile
});
const page = await browser.newPage({ viewport: { width: 1280, height: 800 } });
const errors = [];
page.on('pageerror', (e) => errors.push(e.message));
// Nothing but the page's own host.
await page.route('**/*', (route) => (route.request().url().startsWith(url) || route.request().url().startsWith(url.replace('http', 'ws'))
  ? route.continue() : route.abort()));
const stats = () => page.evaluate(() => { const s = window.autodrone.stats(); delete s.followState; return s; });
const until = async (what, f, ms = 20000) => {
  const t0 = Date.now();
  for (;;) {
    const s = await stats();
    if (f(s)) return s;
    if (Date.now() - t0 > ms) { console.log(`timed out waiting for ${what}: ${JSON.stringify(s)}`); return null; }
    await page.waitForTimeout(100);
  }
};

try {
  await page.goto(url);
  const loaded = await until('the world', (s) => s.world && s.drones > 0 && s.simTime !== null);
  check(loaded !== null, 'the page loads the map and the drones');

  if (mode === 'small') {
    // Drones move between two screenshots.
    const flying = await until('a flying drone', (s) => s.drones > 0 && s.simTime > 20, 30000);
    const before = await page.evaluate(() => [...Array(window.autodrone.stats().drones).keys()].map((i) => window.autodrone.drone(i)));
    await page.screenshot({ path: `${work}/view-1.png` });
    await page.waitForTimeout(1500);
    const after = await page.evaluate(() => [...Array(window.autodrone.stats().drones).keys()].map((i) => window.autodrone.drone(i)));
    await page.screenshot({ path: `${work}/view-2.png` });
    const moved = before.filter((b, i) => after[i] && Math.hypot(after[i].x - b.x, after[i].y - b.y) > 1).length;
    check(flying !== null && moved > 0, `drones move between two screenshots (${moved} moved more than 1 m)`);

    // Pause: the sim time stands still.
    await page.click('#pause');
    const paused = await until('the pause', (s) => s.paused === true && s.commandReply && s.commandReply.subject === 'pause');
    const t1 = (await stats()).simTime;
    await page.waitForTimeout(1500);
    const t2 = (await stats()).simTime;
    check(paused !== null && t1 === t2, `pause stops the clock (sim time ${t1} then ${t2})`);
    await page.screenshot({ path: `${work}/view-paused.png` });
    // While paused (the drones hold still): a click on a drone follows it and shows its state.
    const target = await page.evaluate(() => {
      for (let i = 0; i < window.autodrone.stats().drones; ++i) {
        const d = window.autodrone.drone(i);
        if (d.phase !== 'idle' && d.phase !== 'charging') return { id: d.id, at: window.autodrone.toPx(d.x, d.y) };
      }
      return null;
    });
    if (target) {
      await page.mouse.click(target.at[0], target.at[1]);
      const followed = await until('the followed state', (s) => s.follow !== null, 5000);
      await page.waitForTimeout(500);
      const text = await page.textContent('#follow-state');
      check(followed !== null && /battery/.test(text), `a click on a drone follows it and shows its state (drone ${followed && followed.follow})`);
      await page.mouse.move(target.at[0] + 1, target.at[1] + 1);
      const tip = await page.textContent('#tip');
      check(/m up/.test(tip) && /battery \d+ %/.test(tip), `hovering a drone shows its altitude and battery ("${tip}")`);
      await page.screenshot({ path: `${work}/view-follow.png` });
    } else {
      check(false, 'a cruising drone to click on');
    }
    await page.click('#resume');
    const resumed = await until('the resume', (s) => s.paused === false && s.simTime > t2 && s.commandReply.subject === 'resume');
    check(resumed !== null, 'resume starts it again');

    // A click on a free spot of the map orders a delivery there; the reply shows.
    const [px, py] = await page.evaluate(() => window.autodrone.toPx(40, 170));
    await page.mouse.click(px, py);
    const replied = await until('the reply', (s) => s.reply !== null, 15000);
    const replyText = await page.textContent('#reply');
    check(replied !== null && replied.reply.accepted && /accepted/.test(replyText), `a click places an order and the reply shows ("${replyText}")`);
    // A click inside a building is refused, with the server's reason.
    const [bx, by] = await page.evaluate(() => window.autodrone.toPx(75, 90));
    await page.mouse.click(bx, by);
    const refused = await until('the refusal', (s) => s.reply !== null && !s.reply.accepted, 15000);
    // A bad command from the page gets a reasoned refusal, and the server runs on.
    await page.fill('#steps', '0');
    await page.click('#step');
    const badStep = await until('the refused step', (s) => s.commandReply && !s.commandReply.accepted, 5000);
    check(badStep !== null && /whole number/.test(badStep.commandReply.reason), `a step of 0 is refused with its reason ("${badStep && badStep.commandReply.reason}")`);
    const refusedText = await page.textContent('#reply');
    check(refused !== null && /rejected/.test(refusedText), `an order inside a building is refused ("${refusedText}")`);

  } else {
    // A thousand drones: the page keeps its frame rate, over 5 s.
    await page.waitForTimeout(4000);
    const a = await stats();
    await page.waitForTimeout(5000);
    const s = await stats();
    await page.screenshot({ path: `${work}/view-thousand.png` });
    const received = (s.framesReceived - a.framesReceived) / 5, drawn = (s.framesDrawn - a.framesDrawn) / 5;
    console.log(`1 000 drones: ${received.toFixed(1)} frames/s received, ${drawn.toFixed(1)} drawn (${s.drawMs.toFixed(1)} ms of script a drawing), ` +
                `${Math.round((s.bytesReceived - a.bytesReceived) / Math.max(1, s.framesReceived - a.framesReceived))} bytes a frame`);
    check(s.drones >= 1000, `the frame carries every drone (${s.drones})`);
    // The view sends 20 a second; server, view and browser share the machine's cores.
    check(received >= 15, `the page receives at least 15 frames a second (${received.toFixed(1)})`);
    check(drawn >= 10 && s.drawMs < 20, `the page draws at least 10 frames a second, each in under 20 ms of script (${drawn.toFixed(1)}, ${s.drawMs.toFixed(1)} ms)`);
  }
  check(errors.length === 0, `no script errors${errors.length ? ': ' + errors.join('; ') : ''}`);
} finally {
  await browser.close();
}
process.exit(checks.every((c) => c.ok) ? 0 : 1);
