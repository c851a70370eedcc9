// The built-in page of `swarm view` in a real browser (Debian's Chromium driven by
// playwright-core, for tooling only):
//   (deploy/setup.sh installs it: npm ci in deploy/npm; Chromium from deploy/packages.txt)
//   node tests/view/view_browser.mjs http://127.0.0.1:8765/ OUT.png [SECONDS [reconnect]]
// Opens the page, waits (up to SECONDS, default 20) until it has drawn 5 scenes with at least
// one vehicle and its header shows the metrics, then saves a screenshot and prints "drawn".
// With "reconnect": then waits for the server to go away (the page says so) and to come back
// (a new server on the same port: the page reconnects by itself and draws 5 more scenes).
// Exit 1 when it did not draw in time or logged an error (a refused reconnection attempt
// while the server is away is expected and not counted).
import { createRequire } from "node:module";
import path from "node:path";
import { existsSync } from "node:fs";

// deploy/setup.sh installs them in deploy/npm (npm ci); an older manual install in build/npm also works.
const npmDir = existsSync("deploy/npm/node_modules") ? "deploy/npm" : "build/npm";
const require = createRequire(path.resolve(npmDir, "package.json"));
const { chromium } = require("playwright-core");

const [url = "http://127.0.0.1:8765/", out = "view.png", seconds = "20", mode = ""] = process.argv.slice(2);
const browser = await chromium.launch({
  executablePath: "/usr/bin/chromium",
  args: ["--no-sandbox", "--disable-gpu", "--disable-quic", "--no-first-run", "--disable-background-networking",
         "--disable-component-update", "--disable-sync"],
});
let errors = 0;
try {
  const page = await browser.newPage({ viewport: { width: 1140, height: 860 } });
  page.on("pageerror", (e) => { errors++; console.log(`page error: ${e.message}`); });
  let away = false;
  page.on("console", (m) => {
    if (m.type() !== "error") return;
    if (away && /WebSocket|ERR_CONNECTION_REFUSED/.test(m.text())) return;  // retrying while the server is down
    errors++;
    console.log(`console: ${m.text()}`);
  });
  await page.goto(url);
  await page.waitForFunction(() => {
    const s = window.swarmView;
    return s && s.frames() >= 5 && s.scene().entities.some((e) => e.id.startsWith("vehicle/")) &&
           document.getElementById("metrics").textContent.includes("tick");
  }, null, { timeout: Number(seconds) * 1000 });
  const drawn = await page.evaluate(() => ({
    frames: window.swarmView.frames(),
    vehicles: window.swarmView.scene().entities.filter((e) => e.id.startsWith("vehicle/")).length,
    header: document.querySelector("header").textContent,
  }));
  await page.screenshot({ path: out });
  console.log(`${url}: ${drawn.frames} scenes drawn, ${drawn.vehicles} vehicles; header "${drawn.header}"; screenshot ${out}`);
  console.log("drawn");
  if (mode === "reconnect") {
    away = true;
    await page.waitForFunction(() => document.getElementById("state").className === "down", null,
                               { timeout: Number(seconds) * 1000 });
    const before = await page.evaluate(() => window.swarmView.frames());
    console.log("the page saw the server go");
    await page.waitForFunction((n) => document.getElementById("state").className === "live" &&
                                      window.swarmView.frames() >= n + 5, before, { timeout: Number(seconds) * 1000 });
    away = false;
    console.log(`reconnected: ${await page.evaluate(() => window.swarmView.frames())} scenes drawn in all`);
  }
} catch (e) {
  console.log(`view_browser: ${e.message}`);
  process.exitCode = 1;
} finally {
  await browser.close();
}
if (errors) process.exitCode = 1;
