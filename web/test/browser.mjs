// Drives the web sandbox in Debian's Chromium as a student would: opens
// deep links, presses keys, taps, drags, clicks Share, Open, Save and
// Frame PNG, reloads, and goes offline. It only acts and records; the
// checks are in tests/web.rs, which reads OUT/results.json and the
// screenshots.
//
//   node web/test/browser.mjs BASE OUT '{"link": URL, "lesson": FILE, "drag": [x0, y0, x1, y1]}'
import { chromium } from "playwright-core";
import fs from "node:fs";
import path from "node:path";

const [base, out, planText] = process.argv.slice(2);
const plan = JSON.parse(planText || "{}");
const results = {};
const VIEW = { width: 1400, height: 860 };

const browser = await chromium.launch({
  executablePath: process.env.CHROMIUM || "/usr/bin/chromium",
  args: ["--no-sandbox", "--disable-gpu", "--disable-background-networking",
    "--disable-component-update", "--disable-sync", "--no-first-run"],
});

async function state(page) {
  return page.evaluate(() => ({ ...document.getElementById("treestep").dataset, hash: location.hash }));
}

// Waits until the app has drawn (its canvas carries the frame) and a few
// animation frames more, so that the screenshot holds the painted frame.
async function settle(page, until) {
  await page.waitForSelector("canvas[data-frame]", { timeout: 30000 });
  if (until) await page.waitForFunction(until, null, { timeout: 15000 });
  for (let i = 0; i < 4; i++) await page.evaluate(() => new Promise((r) => requestAnimationFrame(r)));
  await page.waitForTimeout(300);
}

async function open(context, url, until) {
  const page = await context.newPage();
  page.errors = [];
  page.on("pageerror", (e) => page.errors.push(e.message));
  await page.goto(url);
  await settle(page, until);
  return page;
}

function button(st, name) {
  const b = st.buttons.split(";").map((s) => s.split(" ")).find((p) => p[0] === name);
  if (!b) throw new Error(`no ${name} button on the page: ${st.buttons}`);
  const [x, y, w, h] = b.slice(1).map(Number);
  return { x: x + w / 2, y: y + h / 2 };
}

const sceneNot = (hash) => `document.getElementById("treestep").dataset.scene !== "${hash}"`;

async function run(name, f) {
  if (plan.only && !plan.only.includes(name)) return;
  try {
    results[name] = await f();
  } catch (e) {
    results[name] = { failed: String(e.stack || e) };
  }
}

// 1. The default lesson at frame 1, on a first visit; the keys then step it.
await run("first", async () => {
  const ctx = await browser.newContext({ viewport: VIEW });
  const page = await open(ctx, base);
  const st = await state(page);
  await page.screenshot({ path: path.join(out, "first.png") });
  await page.focus("canvas");
  for (let i = 0; i < 3; i++) await page.keyboard.press("ArrowRight");
  await page.waitForTimeout(800);
  const stepped = await state(page);
  // A new address typed in this tab (no reload): the app goes there.
  await page.evaluate(() => { location.hash = "#lesson=grid-ray-walk&frame=2"; });
  await page.waitForFunction(() => document.getElementById("treestep").dataset.lesson === "grid-ray-walk",
    null, { timeout: 5000 }).catch(() => {});
  const typed = await state(page);
  await ctx.close();
  return { ...st, stepped, typed, errors: page.errors };
});

// A fresh visit to `url`: what the page shows, and its screenshot.
async function visit(name, url, viewport = VIEW, touch = false) {
  const ctx = await browser.newContext({ viewport, hasTouch: touch });
  const page = await open(ctx, url);
  const st = await state(page);
  await page.screenshot({ path: path.join(out, `${name}.png`) });
  await ctx.close();
  return { ...st, errors: page.errors };
}

// 2. A deep link into another lesson.
await run("slop", () => visit("slop", `${base}#lesson=aabb-hierarchy-slop&frame=20`));

// 3. A link made by `treestep link` from an edited lesson file.
await run("link", () => visit("link", plan.link));

// 4. A link cut short.
await run("cut", async () => {
  const ctx = await browser.newContext({ viewport: VIEW });
  const cut = plan.link.slice(0, plan.link.indexOf("&frame") - 40);
  const page = await open(ctx, cut);
  const st = await state(page);
  await ctx.close();
  return st;
});

// 5. Share: the app copies a link; opened elsewhere it shows the same scene.
await run("share", async () => {
  const ctx = await browser.newContext({ viewport: VIEW });
  await ctx.grantPermissions(["clipboard-read", "clipboard-write"], { origin: new URL(base).origin });
  const page = await open(ctx, plan.link);
  const before = await state(page);
  const b = button(before, "share");
  await page.mouse.click(b.x, b.y);
  await page.waitForTimeout(800);
  const copied = await page.evaluate(() => navigator.clipboard.readText());
  const other = await browser.newContext({ viewport: VIEW });
  const there = await open(other, copied);
  const after = await state(there);
  await ctx.close();
  await other.close();
  return { before, copied, after };
});

// 6. Files: Open (the file picker), Save and Frame PNG (downloads), then a
// reload without the address (the autosave), then offline.
await run("files", async () => {
  const ctx = await browser.newContext({ viewport: VIEW, acceptDownloads: true });
  const page = await open(ctx, base);
  const first = await state(page);
  const chooser = page.waitForEvent("filechooser");
  // Playwright turns on its interception of the picker asynchronously: a
  // click at once can open the picker before it listens.
  await page.waitForTimeout(300);
  const o = button(first, "open");
  await page.mouse.click(o.x, o.y);
  await (await chooser).setFiles(plan.lesson);
  await settle(page, sceneNot(first.scene));
  const opened = await state(page);
  const download = async (name, file) => {
    const d = page.waitForEvent("download");
    const at = button(await state(page), name);
    await page.mouse.click(at.x, at.y);
    const got = await d;
    await got.saveAs(path.join(out, file));
    return got.suggestedFilename();
  };
  const saved = await download("save", "saved.json");
  const png = await download("png", "frame.png");
  await page.waitForTimeout(500);
  await page.goto(base);
  await settle(page);
  const reloaded = await state(page);
  // Offline: the service worker serves the site from its cache.
  await page.evaluate(() => navigator.serviceWorker.ready);
  await page.waitForTimeout(500);
  await ctx.setOffline(true);
  await page.goto(`${base}#lesson=grid-ray-walk&frame=3`);
  await settle(page, `document.getElementById("treestep").dataset.lesson === "grid-ray-walk"`);
  const offline = await state(page);
  await ctx.close();
  return { first, opened, saved, png, reloaded, offline, errors: page.errors };
});

// 7a. A lesson file dropped on the page.
await run("drop", async () => {
  const ctx = await browser.newContext({ viewport: VIEW });
  const page = await open(ctx, base);
  const first = await state(page);
  const text = fs.readFileSync(plan.lesson, "utf8");
  const dt = await page.evaluateHandle((t) => {
    const d = new DataTransfer();
    d.items.add(new File([t], "dropped.json", { type: "application/json" }));
    return d;
  }, text);
  for (const type of ["dragenter", "dragover", "drop"]) {
    await page.dispatchEvent("canvas", type, { dataTransfer: dt });
  }
  await settle(page, sceneNot(first.scene));
  const dropped = await state(page);
  await ctx.close();
  return { first, dropped, errors: page.errors };
});

// 7. Touch: a tap is a click (Forward), and a drag moves a handle.
// One finger on the page, by the browser's own touch events.
async function finger(ctx, page) {
  const cdp = await ctx.newCDPSession(page);
  return (type, x, y) => cdp.send("Input.dispatchTouchEvent", {
    type, touchPoints: type === "touchEnd" ? [] : [{ x, y, id: 1 }],
  });
}

// The finger moves from (x0, y0) to (x1, y1) in ten steps, 30 ms apart.
async function slide(page, touch, x0, y0, x1, y1) {
  for (let i = 1; i <= 10; i++) {
    await touch("touchMove", x0 + (x1 - x0) * i / 10, y0 + (y1 - y0) * i / 10);
    await page.waitForTimeout(30);
  }
}

await run("touch", async () => {
  const ctx = await browser.newContext({ viewport: VIEW, hasTouch: true });
  const page = await open(ctx, base);
  const st = await state(page);
  const f = button(st, "forward");
  await page.touchscreen.tap(f.x, f.y);
  await page.waitForTimeout(500);
  const tapped = await state(page);
  let dragged = null;
  if (plan.drag) {
    const [x0, y0, x1, y1] = plan.drag;
    const touch = await finger(ctx, page);
    await touch("touchStart", x0, y0);
    await slide(page, touch, x0, y0, x1, y1);
    await touch("touchEnd");
    await page.waitForTimeout(800);
    dragged = await state(page);
    dragged.autosave = await page.evaluate(() => localStorage.getItem("treestep.autosave"));
  }
  await ctx.close();
  // A finger held still on a segment's end, then one that rests before
  // it drags, on a fresh page: neither may delete.
  let held = null;
  let rested = null;
  if (plan.hold) {
    const c2 = await browser.newContext({ viewport: VIEW, hasTouch: true });
    const p2 = await open(c2, base);
    const touch = await finger(c2, p2);
    const [hx, hy, tx, ty] = plan.hold;
    await touch("touchStart", hx, hy);
    await p2.waitForTimeout(1200);
    await touch("touchEnd");
    await p2.waitForTimeout(800);
    held = await state(p2);
    held.autosave = await p2.evaluate(() => localStorage.getItem("treestep.autosave"));
    await touch("touchStart", hx, hy);
    await p2.waitForTimeout(1000);
    await slide(p2, touch, hx, hy, tx, ty);
    await touch("touchEnd");
    await p2.waitForTimeout(800);
    rested = await state(p2);
    rested.autosave = await p2.evaluate(() => localStorage.getItem("treestep.autosave"));
    await p2.screenshot({ path: path.join(out, "rested.png") });
    await c2.close();
  }
  return { st, tapped, dragged, held, rested };
});

// 8. A tablet: the canvas gets the whole width, the side panel waits behind
// Show controls.
await run("tablet", () =>
  visit("tablet", `${base}#lesson=quadtree-nearest&frame=12&mode=predict`, { width: 1024, height: 768 }, true));

fs.writeFileSync(path.join(out, "results.json"), JSON.stringify(results, null, 1));
await browser.close();
