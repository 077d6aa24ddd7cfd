// Opens an HTML deck in Debian's Chromium as a lecturer would, presses P
// for the presenter view, and steps in either window, recording what each
// shows: the slide, the next one, the notes, the timer. It only acts and
// records; the checks are in tests/decks.rs.
//
//   node web/test/presenter.mjs FILE SLIDE SHOT
import { chromium } from "playwright-core";

const [file, slide, shot] = process.argv.slice(2);
const browser = await chromium.launch({
  executablePath: process.env.CHROMIUM || "/usr/bin/chromium",
  args: ["--no-sandbox", "--disable-gpu", "--disable-background-networking",
    "--disable-component-update", "--disable-sync", "--no-first-run"],
});
const result = { errors: [], steps: [] };
const view = (p) => p.evaluate(() => ({
  hash: location.hash,
  shown: Array.from(document.querySelectorAll(".slide")).filter((s) => !s.hidden).map((s) => s.id),
  now: document.getElementById("p-cur").dataset.at || null,
  next: document.getElementById("p-next").dataset.at || null,
  nowDrawn: !!document.querySelector("#p-cur .frame svg"),
  nextDrawn: !!document.querySelector("#p-next .frame svg"),
  note: document.getElementById("p-note").textContent,
  timer: document.getElementById("p-timer").textContent,
  place: document.getElementById("p-place").textContent,
  presenting: document.body.classList.contains("presenting"),
}));
try {
  const context = await browser.newContext({ viewport: { width: 1280, height: 760 } });
  const deck = await context.newPage();
  deck.on("pageerror", (e) => result.errors.push("deck: " + e.message));
  await deck.goto(`file://${file}#${slide}`);
  await deck.waitForSelector(`#slide-${slide} .frame svg`);
  const [pres] = await Promise.all([context.waitForEvent("page"), deck.keyboard.press("p")]);
  pres.on("pageerror", (e) => result.errors.push("presenter: " + e.message));
  await pres.waitForLoadState();
  await pres.setViewportSize({ width: 1280, height: 800 });
  await pres.waitForSelector("#p-next .frame svg");
  result.opened = await view(pres);
  // The lecturer steps on in the deck: the presenter view follows.
  await deck.keyboard.press("ArrowRight");
  await pres.waitForFunction((k) => document.getElementById("p-cur").dataset.at === String(k), Number(slide) + 1);
  await pres.waitForSelector("#p-next .frame svg");
  result.afterDeck = await view(pres);
  // And in the presenter view: the deck follows.
  await pres.keyboard.press("ArrowRight");
  await deck.waitForFunction((k) => location.hash === "#" + k, Number(slide) + 2);
  result.deckAfterPresenter = await view(deck);
  result.presenterAfterPresenter = await view(pres);
  await pres.waitForTimeout(2100);
  result.timerLater = (await view(pres)).timer;
  await pres.screenshot({ path: shot });
} catch (e) {
  result.failed = String(e.stack || e);
}
await browser.close();
console.log(JSON.stringify(result));
