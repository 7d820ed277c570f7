// Opens a `maglaunch view` page in Debian's headless Chromium (playwright-core, no downloaded
// browser) and checks what a user would see: the scene is drawn (the canvas is not blank),
// no console error or page error is logged, nothing is fetched from any network, the time
// slider moves the replay (the frame changes), play advances time, and the linked plots exist.
// Usage: node check.mjs PAGE.html SCREENSHOT_DIR
import { launch, open } from "./browser.mjs";
import path from "node:path";

const [page_path, shots, expectPhase] = process.argv.slice(2);
const failures = [];
const fail = (m) => failures.push(m);

const browser = await launch();
try {
  const { page, errors, requests } = await open(browser, page_path, { width: 1400, height: 900 });
  await page.waitForFunction(() => window.maglaunchViewer && window.maglaunchViewer.ready, null, { timeout: 30000 });

  // What the WebGL canvas shows: pixels unlike the background, and a digest of them.
  const look = () => page.evaluate(() => {
    const gl = document.getElementById("scene-canvas");
    const c = document.createElement("canvas");
    c.width = gl.width; c.height = gl.height;
    const ctx = c.getContext("2d");
    ctx.drawImage(gl, 0, 0);
    const px = ctx.getImageData(0, 0, c.width, c.height).data;
    const bg = [px[0], px[1], px[2]];
    let differ = 0, hash = 2166136261;
    const colours = new Set();
    for (let i = 0; i < px.length; i += 4) {
      if (Math.abs(px[i] - bg[0]) + Math.abs(px[i + 1] - bg[1]) + Math.abs(px[i + 2] - bg[2]) > 30) differ++;
      if (i % 64 === 0) colours.add((px[i] << 16) | (px[i + 1] << 8) | px[i + 2]);
      hash = Math.imul(hash ^ px[i] ^ (px[i + 1] << 8) ^ (px[i + 2] << 16), 16777619) >>> 0;
    }
    return { width: c.width, height: c.height, differ, colours: colours.size, hash, frame: window.maglaunchViewer.renderedFrame };
  });

  const first = await look();
  await page.screenshot({ path: path.join(shots, "replay-start.png") });
  console.log(`start: ${JSON.stringify(first)}`);
  if (first.width < 200 || first.height < 200) fail(`canvas is ${first.width}x${first.height}`);
  if (first.differ < 0.01 * first.width * first.height) fail(`the canvas is blank: ${first.differ} pixels differ from the background`);
  if (first.colours < 8) fail(`the canvas has ${first.colours} colours: nothing drawn`);

  // Move the slider as a user drags it (value set and an input event), to 60 % of the run.
  const frames = await page.evaluate(() => window.maglaunchViewer.frames);
  const target = Math.floor(0.6 * (frames - 1));
  await page.locator("#time").fill(String(target));
  await page.waitForFunction((t) => window.maglaunchViewer.renderedFrame === t, target, { timeout: 10000 });
  const moved = await look();
  await page.screenshot({ path: path.join(shots, "replay-moved.png") });
  console.log(`after the slider: ${JSON.stringify(moved)}`);
  if (moved.hash === first.hash) fail("moving the slider did not change the frame");
  if (moved.differ < 0.01 * moved.width * moved.height) fail("the moved frame is blank");
  // A phase the HUD must name at 60 % of the run (a landing: captured), if asked.
  const hudText = await page.locator("#hud").textContent();
  console.log(`HUD at 60 %: ${hudText}`);
  if (expectPhase && !hudText.includes(expectPhase)) fail(`the HUD at 60 % does not say "${expectPhase}": ${hudText}`);

  // Play at 2x for 0.6 s of wall time: the replay's time advances (by 1.2 s at 60 frames a
  // second; at least 0.3 s is required, for a slow software renderer), then pause.
  await page.locator("#time").fill("0");
  await page.selectOption("#speed", "2");
  await page.click("#play");
  await page.waitForTimeout(600);
  const played = await page.evaluate(() => {
    const v = window.maglaunchViewer;
    return { frame: v.renderedFrame, t: Number(document.getElementById("hud").textContent.match(/t = ([0-9.]+)/)[1]) };
  });
  if ((await page.locator("#play").textContent()) === "Pause") await page.click("#play");
  console.log(`after 0.6 s of play at 2x: frame ${played.frame} of ${frames}, t = ${played.t} s`);
  if (!(played.t >= 0.3)) fail(`play at 2x advanced the replay to t = ${played.t} s in 0.6 s`);

  const plots = await page.locator(".uplot").count();
  console.log(`linked plots: ${plots}`);
  if (plots < 3) fail(`expected 3 linked plots, found ${plots}`);

  const remote = requests.filter((u) => !u.startsWith("file:") && !u.startsWith("data:") && !u.startsWith("blob:"));
  if (remote.length) fail(`the page fetched: ${remote.join(", ")}`);
  if (requests.length !== 1) fail(`the page made ${requests.length} requests (only itself expected): ${requests.join(", ")}`);
  for (const e of errors) fail(e);
} finally {
  await browser.close();
}
if (failures.length) {
  console.log(`FAILED:\n  ${failures.join("\n  ")}`);
  process.exit(1);
}
console.log("PASSED");
