// The lockstep loop's rate with hil-web and two page clients attached, against the same
// loop without them, in one run: rounds alternate between the two on one daemon, each
// round hil-controller running the DOB-DPF circle (about 18 000 cycles) to its end; the
// medians of the rounds' cycles/s and their ratio. A page client is what the page is on
// the wire: a @foxglove/ws-protocol client at ?max_rate=60 decoding every message it
// gets with the advertised schemas. With --browser, a third setting: two headless
// chromium pages (software WebGL on this machine's CPU).
//   node bench/loop-ratio.mjs [--rounds N] [--browser]     prints a Markdown section
import { spawn } from "node:child_process";
import { readFileSync } from "node:fs";
import { join } from "node:path";
import { cpus, loadavg, release } from "node:os";
import WebSocket from "ws";
import wsProtocol from "@foxglove/ws-protocol";
import { chromium } from "playwright-core";
import { channelType, decode } from "../page/schemas.js";
import { Emulator, Web, runController, tempDir } from "../test/fixture.mjs";

const { FoxgloveClient } = wsProtocol;
const args = process.argv.slice(2);
const rounds = Number(args[args.indexOf("--rounds") + 1]) || 5;
const withBrowser = args.includes("--browser");
const PROGRAM = "configs/experiments/circle.yaml";

function pageClient(url) {
  const client = new FoxgloveClient({ ws: new WebSocket(`${url}?max_rate=60`, [FoxgloveClient.SUPPORTED_SUBPROTOCOL]) });
  const types = new Map();
  client.stats = { messages: 0 };
  client.on("advertise", (chs) => chs.forEach((ch) => types.set(client.subscribe(ch.id), channelType(ch))));
  client.on("message", ({ subscriptionId, data }) => {
    decode(types.get(subscriptionId), data);
    client.stats.messages++;
  });
  return client;
}

let failedRuns = 0;

// One run's cycles/s; a run that fails (on a loaded shared machine the controller may
// see no feedback for its 1 s limit) is counted and run again, at most twice.
async function timedRun(emulator, tries = 3) {
  const start = process.hrtime.bigint();
  const code = await runController(emulator, PROGRAM);
  const seconds = Number(process.hrtime.bigint() - start) / 1e9;
  if (code !== 0) {
    failedRuns++;
    if (tries > 1) return timedRun(emulator, tries - 1);
    throw new Error(`hil-controller exited ${code} (${join(emulator.dir, "controller.log")})`);
  }
  const log = readFileSync(join(emulator.dir, "controller.log"), "utf8");
  const cycles = Number([...log.matchAll(/program of (\d+) cycles/g)].at(-1)[1]);
  return cycles / seconds;
}

async function withObservers(emulator, kind, fn) {
  const web = await Web.start(emulator);
  await web.waitForDaemon();
  let browser = null, clients = [];
  if (kind === "clients") clients = [pageClient(web.wsUrl), pageClient(web.wsUrl)];
  if (kind === "browser") {
    browser = await chromium.launch({ executablePath: process.env.HIL_CHROMIUM || "/usr/bin/chromium",
      args: ["--no-sandbox", "--use-angle=swiftshader", "--enable-unsafe-swiftshader"] });
    for (let i = 0; i < 2; i++) await (await browser.newPage()).goto(web.url);
  }
  await new Promise((r) => setTimeout(r, 1500));  // connected, the arm loaded
  try {
    const rate = await fn();
    const info = await web.info();
    return { rate, info };
  } finally {
    clients.forEach((c) => c.close());
    if (browser) await browser.close();
    await web.stop();
  }
}

const median = (xs) => [...xs].sort((a, b) => a - b)[Math.floor(xs.length / 2)];

const emulator = new Emulator(tempDir("hil-web-bench-"));
await new Promise((r) => setTimeout(r, 500));
const rates = { plain: [], clients: [], busy: [], browser: [] };

// The control setting: the daemon alone beside a process that only burns CPU at nice 5
// (on this VM any busy process makes the lockstep ping-pong faster: an idle vCPU's
// wake-up costs more than sharing a core).
async function besideBusyProcess(fn) {
  const busy = spawn("nice", ["-n", "5", "/usr/bin/python3", "-c", "while True: pass"], { stdio: "ignore" });
  try {
    return await fn();
  } finally {
    busy.kill();
  }
}
let lastInfo = null;
try {
  await timedRun(emulator);  // warm-up
  for (let i = 0; i < rounds; i++) {
    // ABBA order within two rounds: a drift of the machine's load cancels
    if (i % 2 === 0) rates.plain.push(await timedRun(emulator));
    const r = await withObservers(emulator, "clients", () => timedRun(emulator));
    rates.clients.push(r.rate);
    lastInfo = r.info;
    if (i % 2 === 1) rates.plain.push(await timedRun(emulator));
    rates.busy.push(await besideBusyProcess(() => timedRun(emulator)));
    if (withBrowser) rates.browser.push((await withObservers(emulator, "browser", () => timedRun(emulator))).rate);
    console.error(`round ${i + 1}/${rounds}: plain ${rates.plain.at(-1).toFixed(0)}, ` +
      `hil-web + 2 page clients ${rates.clients.at(-1).toFixed(0)}, beside a busy process ${rates.busy.at(-1).toFixed(0)}` +
      (withBrowser ? `, hil-web + 2 chromium pages ${rates.browser.at(-1).toFixed(0)}` : "") + " cycles/s");
  }
} finally {
  await emulator.stop();
}

const plain = median(rates.plain);
const load = loadavg().map((x) => x.toFixed(1)).join(", ");
const row = (name, xs) => `| ${name} | ${median(xs).toFixed(0)} | ${(median(xs) / plain).toFixed(2)} | ${xs.map((x) => (x / plain).toFixed(2)).join(", ")} |`;
const sent = lastInfo.clients.map((c) => c.sent);
console.log(`## Live view (hil-web)

${new Date().toISOString().slice(0, 16).replace("T", " ")} UTC, ${cpus().length} cores (${cpus()[0].model}), Linux ${release()}.
\`node client/web/bench/loop-ratio.mjs --rounds ${rounds}${withBrowser ? " --browser" : ""}\` (\`bash bench/web.sh\`): one lockstep
daemon, hil-controller running the DOB-DPF circle (${PROGRAM}) to its end in each
round; rounds alternate between the daemon alone and with hil-web (at nice 5) and two
page clients attached (each a @foxglove/ws-protocol client at \`?max_rate=60\` decoding
every message it gets, as the page does). Medians of ${rounds} rounds, in ABBA order.
Load average at the end (other work on the shared machine): ${load}; runs that failed
and were run again: ${failedRuns}.

| setting | cycles/s | ratio to alone | ratio per round |
|---|---|---|---|
| daemon alone | ${plain.toFixed(0)} | 1.00 | |
${row("hil-web + 2 page clients", rates.clients)}
${row("control: alone beside a CPU-burning process at nice 5", rates.busy)}
${withBrowser ? row("hil-web + 2 headless chromium pages (software WebGL on the same 2 cores)", rates.browser) + "\n" : ""}
hil-web with two page clients against the control setting: ${(median(rates.clients) / median(rates.busy)).toFixed(2)}.
In the last round hil-web read ${lastInfo.periods} periods (${lastInfo.lost} lost) and sent
${sent.join(" and ")} messages to the two page clients (decimated to 60 a second and channel).
`);
