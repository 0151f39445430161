// Real processes for the web tests: a hil-emulator on private ipc endpoints, hil-web on
// a free loopback port, and hil-controller runs against the daemon.
import { spawn } from "node:child_process";
import { mkdtempSync, openSync, rmSync } from "node:fs";
import { tmpdir } from "node:os";
import { join } from "node:path";
import { createInterface } from "node:readline";

export const SOURCE = process.env.HIL_SOURCE_DIR;
export const BUILD = process.env.HIL_BUILD_DIR;
if (!SOURCE || !BUILD) throw new Error("HIL_SOURCE_DIR and HIL_BUILD_DIR must be set (ctest does)");
export const BIN = join(BUILD, "bin");

// Removed when the file's tests all passed, kept for reading when one failed or
// HIL_KEEP_TEST_FILES is set (scripts/test.sh fails a green suite that leaves files).
const made = [];
process.on("exit", (code) => {
  if (code !== 0 || process.env.HIL_KEEP_TEST_FILES) return;
  for (const d of made) rmSync(d, { recursive: true, force: true });
});

export function tempDir(prefix) {
  const d = mkdtempSync(join(tmpdir(), prefix));
  made.push(d);
  return d;
}

function exited(child) {
  return new Promise((resolve) => {
    if (child.exitCode !== null || child.signalCode !== null) resolve(child.exitCode ?? child.signalCode);
    else child.once("exit", (code, signal) => resolve(code ?? signal));
  });
}

export class Emulator {
  constructor(dir, extra = []) {
    this.dir = dir;
    this.session = `ipc://${dir}/session`;
    this.drive = `ipc://${dir}/drive`;
    this.telemetry = `ipc://${dir}/telemetry`;
    const log = openSync(join(dir, "emulator.log"), "w");
    this.child = spawn(join(BIN, "hil-emulator"),
      ["--session", this.session, "--drive", this.drive, "--telemetry", this.telemetry, ...extra],
      { stdio: ["ignore", log, log] });
  }

  async stop() {
    this.child.kill("SIGTERM");
    return exited(this.child);
  }
}

export class Web {
  // Starts hil-web for the emulator; resolves once it prints the address it serves on.
  // `telemetry` null: hil-web takes the endpoint the daemon announces.
  static async start(emulator, extra = [], port = 0, telemetry = emulator.telemetry) {
    const w = new Web();
    const telemetryArgs = telemetry === null ? [] : ["--telemetry", telemetry];
    w.child = spawn(join(BIN, "hil-web"),
      ["--emulator", emulator.session, ...telemetryArgs, "--port", String(port), ...extra],
      { stdio: ["ignore", "pipe", "pipe"] });
    w.stderr = "";
    w.child.stderr.on("data", (d) => (w.stderr += d));
    const lines = createInterface({ input: w.child.stdout });
    w.url = await new Promise((resolve, reject) => {
      lines.on("line", (line) => {
        const m = line.match(/serving (http:\/\/\S+\/)/);
        if (m) resolve(m[1]);
      });
      w.child.once("exit", (code) => reject(new Error(`hil-web exited ${code}: ${w.stderr}`)));
    });
    w.wsUrl = w.url.replace(/^http/, "ws");
    return w;
  }

  async stop() {
    if (this.child.exitCode === null && this.child.signalCode === null) this.child.kill("SIGTERM");
    return exited(this.child);
  }

  async info(token) {
    const headers = token ? { Authorization: `Bearer ${token}` } : {};
    return (await fetch(`${this.url}api/info`, { headers })).json();
  }

  // Until hil-web has the daemon's status (the arm is known).
  async waitForDaemon(timeoutMs = 30000, token) {
    const end = Date.now() + timeoutMs;
    while (Date.now() < end) {
      if ((await this.info(token)).daemon_up) return;
      await new Promise((r) => setTimeout(r, 100));
    }
    throw new Error("hil-web never reached the daemon");
  }
}

// Runs hil-controller to its end; resolves with its exit code.
export function runController(emulator, program, extra = []) {
  const log = openSync(join(emulator.dir, "controller.log"), "a");
  const child = spawn(join(BIN, "hil-controller"),
    ["--drive", emulator.drive, "--program", join(SOURCE, program), ...extra],
    { stdio: ["ignore", log, log] });
  return exited(child);
}

// Runs a program on the command line; resolves with {code, stdout, stderr}.
export function run(binary, args) {
  return new Promise((resolve) => {
    const child = spawn(binary, args, { stdio: ["ignore", "pipe", "pipe"] });
    let stdout = "", stderr = "";
    child.stdout.on("data", (d) => (stdout += d));
    child.stderr.on("data", (d) => (stderr += d));
    child.on("exit", (code) => resolve({ code, stdout, stderr }));
  });
}
