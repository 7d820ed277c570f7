// Opens a batch's report.html (`maglaunch mc` or `sweep`) in Debian's headless Chromium
// (playwright-core) and checks that it renders what a reader needs: every figure an SVG
// drawn with a real size, the points and cells inside them, the sections the batch asks for,
// no console or page error, nothing fetched. Saves a full-page screenshot.
// Usage: node report.mjs REPORT.html SCREENSHOT.png SECTION...
import { launch, open } from "./browser.mjs";
import path from "node:path";

const [page_path, shot, ...sections] = process.argv.slice(2);
const failures = [];
const fail = (m) => failures.push(m);
const browser = await launch();
try {
  const { page, errors, requests } = await open(browser, page_path, { width: 1200, height: 900 });
  const seen = await page.evaluate(() => {
    const svgs = [...document.querySelectorAll("figure svg")];
    return {
      figures: svgs.length,
      drawn: svgs.filter((s) => { const r = s.getBoundingClientRect(); return r.width > 300 && r.height > 200; }).length,
      // What each figure draws inside its frame: points, bars or cells, lines.
      empty: svgs.filter((s) => s.querySelectorAll("circle, rect, polyline, polygon").length < 3).length,
      headings: [...document.querySelectorAll("h2")].map((h) => h.textContent),
      points: document.querySelectorAll("figure svg circle").length,
      tables: document.querySelectorAll("table").length,
    };
  });
  if (seen.figures < 3) fail(`only ${seen.figures} figures`);
  if (seen.drawn !== seen.figures) fail(`${seen.figures - seen.drawn} figures drawn without a size`);
  if (seen.empty > 0) fail(`${seen.empty} figures draw nothing`);
  for (const s of sections) {
    if (!seen.headings.some((h) => h.startsWith(s))) fail(`no section "${s}" (sections: ${seen.headings.join(" | ")})`);
  }
  const external = requests.filter((u) => !u.startsWith("file:") && !u.startsWith("data:"));
  if (external.length) fail(`fetched ${external.join(", ")}`);
  if (errors.length) fail(errors.join("; "));
  await page.screenshot({ path: shot, fullPage: true });
  console.log(`  ${path.basename(page_path)}: ${seen.figures} figures, ${seen.points} points, ${seen.tables} tables; sections: ${seen.headings.join(" | ")}`);
} finally {
  await browser.close();
}
if (failures.length) {
  for (const f of failures) console.log(`  FAIL: ${f}`);
  process.exit(1);
}
