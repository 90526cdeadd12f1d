// Driven by tests/preview_browser.rs: opens the preview of a running
// `ekonte watch --serve` in headless Chromium and checks that the first
// frame is drawn through the storyboard's camera with the figure inside the
// frame, that orbiting is a toggle that stays above the floor, that the
// player plays and scrubs, that an edit of the
// storyboard reloads the page keeping the camera, the time and the play
// state, and that a broken edit shows the banner.
//
// Arguments: URL STORYBOARD GOOD_EDIT BROKEN_EDIT USER_DATA_DIR [SCREENSHOT]
// Environment: EKONTE_NODE_PREFIX (where playwright-core is installed),
// EKONTE_CHROMIUM (the browser).
import { createRequire } from "node:module";
import { writeFileSync, readFileSync } from "node:fs";
import path from "node:path";

const [url, storyboard, goodEdit, brokenEdit, userDataDir, screenshot] = process.argv.slice(2);
const require = createRequire(path.join(process.env.EKONTE_NODE_PREFIX, "/"));
const { chromium } = require("playwright-core");

const PATIENCE = 20000;

// Throws, so that the browser is closed (below) before node exits with 1.
function fail(message) {
  throw new Error("FAIL: " + message);
}

// Polls `probe` in the page until it returns a truthy value; survives reloads.
async function poll(page, probe, arg, what) {
  const deadline = Date.now() + PATIENCE;
  let last;
  while (Date.now() < deadline) {
    try {
      last = await page.evaluate(probe, arg);
      if (last) return last;
    } catch (e) {
      last = String(e); // the page is navigating
    }
    await new Promise((r) => setTimeout(r, 100));
  }
  fail(what + " (last: " + JSON.stringify(last) + ")");
}

const context = await chromium.launchPersistentContext(userDataDir, {
  executablePath: process.env.EKONTE_CHROMIUM,
  headless: true,
  args: [
    "--headless", "--no-sandbox", "--disable-gpu", "--disable-quic", "--no-first-run",
    "--disable-background-networking", "--disable-component-update", "--disable-sync",
  ],
  viewport: { width: 1250, height: 1000 },
});
try {
  const page = context.pages()[0] || (await context.newPage());
  const errors = [];
  page.on("pageerror", (e) => errors.push(String(e)));
  const response = await page.goto(url);
  if (!response || response.status() !== 200) fail("the page did not load: " + (response && response.status()));

  // The first frame is drawn, through the storyboard's camera (a full
  // shot of aki): her figure's pixels (red, the first character's colour;
  // the background and the floor grid are dark grey) lie inside the
  // frame, not touching its edges, and fill a full shot's height.
  await poll(page, () => document.getElementById("view")?.dataset.frame !== undefined, null, "no frame drawn");
  await page.evaluate(() => { const s = document.getElementById("scrub"); s.value = "0"; s.dispatchEvent(new Event("input")); });
  const lensView = await page.evaluate(() => {
    const c = document.getElementById("view");
    const d = c.getContext("2d").getImageData(0, 0, c.width, c.height).data;
    let n = 0, x0 = Infinity, y0 = Infinity, x1 = -Infinity, y1 = -Infinity;
    for (let y = 0; y < c.height; y++) {
      for (let x = 0; x < c.width; x++) {
        const i = 4 * (y * c.width + x);
        if (d[i] > 120 && d[i] - d[i + 1] > 50) {
          n++;
          x0 = Math.min(x0, x); x1 = Math.max(x1, x); y0 = Math.min(y0, y); y1 = Math.max(y1, y);
        }
      }
    }
    return { n, box: [x0, y0, x1, y1], w: c.width, h: c.height, mode: c.dataset.mode, hud: document.getElementById("hud").textContent };
  });
  const [bx0, by0, bx1, by1] = lensView.box;
  if (lensView.mode !== "lens") fail("the page does not start through the lens: " + lensView.mode);
  if (lensView.n < 2000) fail("the lens view shows no figure (" + lensView.n + " figure pixels)");
  if (!(bx0 > 0 && by0 > 0 && bx1 < lensView.w - 1 && by1 < lensView.h - 1)) fail("the figure is not inside the frame: " + lensView.box);
  if (!((by1 - by0) > 0.6 * lensView.h)) fail("the full shot's figure is " + (by1 - by0) + " px tall in a " + lensView.h + " px frame");
  if (Math.abs((bx0 + bx1) / 2 - lensView.w / 2) > lensView.w / 4) fail("the figure is not framed near the centre: " + lensView.box);
  if (!lensView.hud.includes("One") || !lensView.hud.includes("full three-quarter")) fail("the panel and shot are not on screen: " + lensView.hud);
  const drawn = lensView.n;

  // Orbit is a toggle, and never looks from below the floor.
  await page.click("#orbit");
  if ((await page.evaluate(() => document.getElementById("view").dataset.mode)) !== "orbit") fail("the Orbit button does not orbit");
  {
    const b = await page.locator("#view").boundingBox();
    await page.mouse.move(b.x + b.width / 2, b.y + b.height / 2);
    await page.mouse.down();
    await page.mouse.move(b.x + b.width / 2, b.y + 5, { steps: 6 });
    await page.mouse.move(b.x + b.width / 2, b.y - 400, { steps: 6 });
    await page.mouse.up();
    const low = await page.evaluate(() => [document.getElementById("view").dataset.view, document.getElementById("view").dataset.eye]);
    if (!(Number(low[0].split(" ")[1]) >= 0.05) || !(Number(low[1].split(" ")[1]) > 0)) fail("the orbit went below the floor: " + low);
  }
  await page.click("#orbit");
  if ((await page.evaluate(() => document.getElementById("view").dataset.mode)) !== "lens") fail("the toggle does not come back to the lens");

  // Scrubbing shows the frame asked for and pauses; the subtitle follows.
  await page.evaluate(() => {
    const s = document.getElementById("scrub");
    s.value = "40";
    s.dispatchEvent(new Event("input"));
  });
  const scrubbed = await page.evaluate(() => [
    document.getElementById("view").dataset.frame,
    document.getElementById("play").textContent,
  ]);
  if (scrubbed[0] !== "40" || scrubbed[1] !== "Play") fail("scrubbing: " + scrubbed);
  await page.evaluate(() => { const s = document.getElementById("scrub"); s.value = "5"; s.dispatchEvent(new Event("input")); });
  const subtitle = await page.textContent("#subtitle");
  if (!subtitle.includes("Hello <there> & welcome")) fail("subtitle: " + subtitle);
  const markers = await page.locator(".marker").count();
  if (markers !== 2) fail("panel markers: " + markers);
  // Playing advances the frame.
  await page.click("#play");
  await poll(page, () => document.getElementById("view").dataset.frame !== "5", null, "play does not advance");

  // Paused at frame 30, orbited (a drag leaves the lens) and zoomed: kept
  // across the reload below.
  await page.evaluate(() => { const s = document.getElementById("scrub"); s.value = "30"; s.dispatchEvent(new Event("input")); });
  const initialView = await page.evaluate(() => document.getElementById("view").dataset.view);
  const box = await page.locator("#view").boundingBox();
  const [cx, cy] = [box.x + box.width / 2, box.y + box.height / 2];
  await page.mouse.move(cx, cy);
  await page.mouse.down();
  await page.mouse.move(cx + 80, cy + 30, { steps: 4 });
  await page.mouse.up();
  await page.mouse.wheel(0, 400);
  const view = await poll(page, (v) => {
    const now = document.getElementById("view").dataset.view;
    return now !== v && now;
  }, initialView, "orbit and zoom do not move the camera");
  const distances = [initialView, view].map((v) => Number(v.split(" ")[2]));
  if (!(distances[1] > distances[0])) fail("the wheel did not zoom out: " + distances);

  // An edit reloads the page with the new title and generation.
  const generation = await page.evaluate(() => Number(document.body.dataset.generation));
  writeFileSync(storyboard, readFileSync(goodEdit));
  await poll(
    page,
    (g) => Number(document.body.dataset.generation) > g && document.title.startsWith("Edited") && document.getElementById("view")?.dataset.frame !== undefined,
    generation,
    "the edit did not reload the page"
  );
  if (await page.locator("#banner").count()) fail("a banner after a good edit");
  const kept = await page.evaluate(() => [
    document.getElementById("view").dataset.view,
    document.getElementById("view").dataset.frame,
    document.getElementById("play").textContent,
  ]);
  if ((await page.evaluate(() => document.getElementById("view").dataset.mode)) !== "orbit") fail("the reload did not keep the orbit");
  if (kept[0] !== view || kept[1] !== "30" || kept[2] !== "Play") {
    fail("the reload did not keep the view (" + view + ", 30, Play): " + kept);
  }
  // Playing when the next reload comes: still playing after it.
  await page.click("#play");
  const generation2 = await page.evaluate(() => Number(document.body.dataset.generation));

  // A broken edit shows the banner with the diagnostics.
  writeFileSync(storyboard, readFileSync(brokenEdit));
  const banner = await poll(page, () => document.getElementById("banner")?.textContent, null, "no banner after a broken edit");
  if (!banner.includes("nobody")) fail("the banner does not show the diagnostic: " + banner);
  await poll(page, (g) => Number(document.body.dataset.generation) > g && document.getElementById("view")?.dataset.frame !== undefined, generation2, "the broken edit did not reload the page");
  const playing = await page.evaluate(() => [document.getElementById("play").textContent, document.getElementById("view").dataset.view]);
  if (playing[0] !== "Pause" || playing[1] !== view) fail("the reload did not keep playing and the view: " + playing);
  if (screenshot) await page.screenshot({ path: screenshot, fullPage: true });
  if (errors.length) fail("script errors: " + errors.join("; "));
  console.log("ok: drawn " + drawn + " figure pixels through the lens, box " + lensView.box.join(",") + " in " + lensView.w + "x" + lensView.h + "; reloaded keeping the view; banner shown");
} finally {
  await context.close();
}
