// The page in a real headless browser (Debian's chromium, driven by playwright-core)
// while hil-controller runs the DOB-DPF circle: the 3D view and the charts receive data
// (counted samples, not pixels); a screenshot is kept as a test artefact; the page
// reconnects when hil-web comes back.
import { test, after } from "node:test";
import assert from "node:assert/strict";
import { mkdirSync } from "node:fs";
import { join } from "node:path";
import { chromium } from "playwright-core";
import { Emulator, Web, runController, tempDir, BUILD, SOURCE } from "./fixture.mjs";

const CHROMIUM = process.env.HIL_CHROMIUM || "/usr/bin/chromium";
const ARTEFACTS = join(BUILD, "test-artefacts");

async function launch() {
  return chromium.launch({
    executablePath: CHROMIUM,
    // root in a container: no sandbox; WebGL on the CPU (SwiftShader)
    args: ["--no-sandbox", "--use-angle=swiftshader", "--enable-unsafe-swiftshader", "--ignore-gpu-blocklist"],
  });
}

const emulator = new Emulator(tempDir("hil-web-page-"));
after(async () => assert.equal(await emulator.stop(), 0));

async function waitFor(page, fn, arg, timeoutMs = 60000) {
  try {
    await page.waitForFunction(fn, arg, { timeout: timeoutMs, polling: 100 });
  } catch (e) {
    const state = await page.evaluate(() => JSON.stringify({ ...window.hilView, charts: undefined, status: undefined }));
    throw new Error(`${e.message}: waiting for ${fn}; the page's state: ${state}`);
  }
}

test("the page draws the arm and the charts from a running controller", async () => {
  mkdirSync(ARTEFACTS, { recursive: true });
  const web = await Web.start(emulator, ["--program", join(SOURCE, "configs/experiments/circle.yaml")]);
  const browser = await launch();
  try {
    await web.waitForDaemon();
    const page = await browser.newPage({ viewport: { width: 1200, height: 1000 } });
    const errors = [];
    page.on("pageerror", (e) => errors.push(e.message));
    await page.goto(web.url);
    await waitFor(page, () => window.hilView && window.hilView.connected && window.hilView.robot);
    // A lockstep run lasts as long as the host makes it (a second on a quiet one) and the
    // page draws at most 60 Hz: the circle runs again until the page has drawn enough.
    const enough = () => {
      const v = window.hilView;
      return v.chartSamples && v.chartSamples.error >= 100 && v.chartSamples.contour >= 100 && v.armFrames >= 2;
    };
    for (let runs = 1; ; runs++) {
      assert.equal(await runController(emulator, "configs/experiments/circle.yaml"), 0, `circle run ${runs}`);
      try {
        await waitFor(page, enough, undefined, 5000);
        break;
      } catch (e) {
        if (runs >= 10) throw new Error(`after ${runs} circle runs: ${e.message}`);
      }
    }
    const v = await page.evaluate(() => ({
      periods: window.hilView.periods, chartSamples: window.hilView.chartSamples,
      armFrames: window.hilView.armFrames, errors: window.hilView.errors,
      status: window.hilView.status && window.hilView.status.robot_name,
      rows: document.querySelectorAll("#status-table tr").length,
    }));
    await page.screenshot({ path: join(ARTEFACTS, "hil-web-page.png"), fullPage: true });
    assert.deepEqual(v.errors, []);
    assert.deepEqual(errors, []);
    assert.ok(v.periods >= 100, `the page received ${v.periods} periods`);
    assert.deepEqual(Object.keys(v.chartSamples).sort(), ["contour", "error", "flange", "health", "torque"]);
    for (const [chart, n] of Object.entries(v.chartSamples)) assert.ok(n >= 100, `${chart}: ${n} samples drawn`);
    const contourMm = await page.evaluate(() => window.hilView.charts.contour.data[1].slice(-50));
    assert.ok(Math.max(...contourMm) < 5, `a contour error of ${Math.max(...contourMm)} mm on the circle`);
    // Software WebGL on a loaded 2-core host draws a frame every few seconds: two frames
    // with a new pose show the arm follows the run.
    assert.ok(v.armFrames >= 2, `${v.armFrames} arm frames`);
    assert.equal(v.status, "dobdpf_5dof");
    assert.ok(v.rows >= 10);
    assert.equal(await page.isHidden("#controls"), true, "the Control panel without --allow-control");
    const info = await web.info();
    const pageClient = info.clients.find((c) => c.max_rate_hz === 60);
    assert.ok(pageClient, "the page is not a decimated client");
    assert.ok(pageClient.sent < info.periods, "the page got every period: no decimation");

    // hil-web goes away and comes back on the same port: the page reconnects by itself.
    const port = new URL(web.url).port;
    assert.equal(await web.stop(), 0);
    await waitFor(page, () => !window.hilView.connected);
    const again = await Web.start(emulator, [], port);
    try {
      await waitFor(page, () => window.hilView.connected && window.hilView.connects >= 2);
    } finally {
      assert.equal(await again.stop(), 0);
    }
  } finally {
    await browser.close();
    await web.stop();
  }
});

test("with --allow-control the page's Control panel acts through the session channel and shows typed errors", async () => {
  const web = await Web.start(emulator, ["--allow-control"]);
  const browser = await launch();
  try {
    await web.waitForDaemon();
    const page = await browser.newPage({ viewport: { width: 1200, height: 1000 } });
    await page.goto(web.url);
    await page.waitForSelector("#controls:not([hidden])", { timeout: 30000 });
    await page.fill("#payload-kg", "-1");
    await page.click("button[data-action=payload]");
    await page.waitForSelector("#control-result.error", { timeout: 30000 });
    assert.match(await page.textContent("#control-result"), /^ERROR_CODE_OUT_OF_RANGE: /);
    await page.fill("#payload-kg", "1.25");
    await page.click("button[data-action=payload]");
    await waitFor(page, () => window.hilView.lastControl && window.hilView.lastControl.action === "payload" &&
      !window.hilView.lastControl.error);
    await waitFor(page, () => window.hilView.status && window.hilView.status.payload_kg === 1.25);
    await page.click("button[data-action=reset]");
    await waitFor(page, () => window.hilView.lastControl && window.hilView.lastControl.action === "reset");
  } finally {
    await browser.close();
    assert.equal(await web.stop(), 0);
  }
});
