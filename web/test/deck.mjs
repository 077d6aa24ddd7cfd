// Opens an HTML deck in Debian's Chromium as a lecturer would, at a slide's
// address, and records how long it took until that slide was drawn, which
// slide shows, and any error on the page. It only acts and records; the
// checks are in tests/decks.rs.
//
//   node web/test/deck.mjs FILE SLIDE
import { chromium } from "playwright-core";

const [file, slide] = process.argv.slice(2);
const browser = await chromium.launch({
  executablePath: process.env.CHROMIUM || "/usr/bin/chromium",
  args: ["--no-sandbox", "--disable-gpu", "--disable-background-networking",
    "--disable-component-update", "--disable-sync", "--no-first-run"],
});
const result = { errors: [] };
try {
  const page = await browser.newPage({ viewport: { width: 1280, height: 760 } });
  page.on("pageerror", (e) => result.errors.push(e.message));
  const start = Date.now();
  await page.goto(`file://${file}#${slide}`, { timeout: 60000 });
  await page.waitForSelector(`#slide-${slide} .frame svg`, { timeout: 60000 });
  result.ms = Date.now() - start;
  result.shown = await page.evaluate(() =>
    Array.from(document.querySelectorAll(".slide")).filter((s) => !s.hidden).map((s) => s.id));
  result.decoded = await page.evaluate(() =>
    Array.from(document.querySelectorAll(".slide")).filter((s) => s.querySelector(".frame svg")).map((s) => s.id));
  result.slides = await page.evaluate(() => document.querySelectorAll(".slide").length);
  // The next slide is decoded ahead, so that stepping on is immediate.
  await page.keyboard.press("ArrowRight");
  const next = Number(slide) + 1;
  const t = Date.now();
  await page.waitForSelector(`#slide-${next} .frame svg`, { state: "visible", timeout: 10000 });
  result.next_ms = Date.now() - t;
  result.hash = await page.evaluate(() => location.hash);
} catch (e) {
  result.failed = String(e.stack || e);
}
await browser.close();
console.log(JSON.stringify(result));
