// End-to-end test of the explorer page (issue 13) in Debian's chromium, driven by playwright-core
// (no browser download). Starts `lyapkit serve` on a free port, moves the M slider from 4 to 16
// and compares c and eCCT on the page with `lyapkit zubov --double --json` (the page's double
// pipeline), clicks a state inside and one outside the region and checks the decision against
// `lyapkit simulate --from`, downloads the header and compiles and runs it, selects ABLM (ray and
// trapezoid) and compares c, eCCT and the warning with `lyapkit ablm --json`, and checks that a
// bad parameter shows the command's message and no stack trace. Saves a screenshot into the
// build folder.
//
//   node explorer_test.mjs LYAPKIT_BIN BUILD_DIR
import { execFileSync, spawn } from "node:child_process";
import { mkdtempSync, rmSync, writeFileSync } from "node:fs";
import { tmpdir } from "node:os";
import { join } from "node:path";
import { chromium } from "playwright-core";

const [lyapkit, buildDir] = process.argv.slice(2);
let failures = 0;
function check(ok, what, detail = "") {
  console.log(`${ok ? "ok  " : "FAIL"} ${what}${ok || !detail ? "" : `: ${detail}`}`);
  if (!ok) failures += 1;
}

// `lyapkit ARGS --json` as a separate process: its JSON object.
function cli(args) {
  return JSON.parse(execFileSync(lyapkit, [...args, "--json"], { encoding: "utf8" }));
}
// The one stderr line of a failing `lyapkit ARGS`, without the "lyapkit: " prefix.
function cliError(args) {
  try {
    execFileSync(lyapkit, args, { encoding: "utf8", stdio: ["ignore", "ignore", "pipe"] });
  } catch (e) {
    return e.stderr.trim().replace(/^lyapkit: /, "");
  }
  return null;
}

// The page's system parameters as --set options (the Table VI defaults it starts with).
const sets = ["--set", "Xc=0.36", "--set", "Ki=100", "--set", "Kp=10", "--set", "Ic=1"];
const zubovArgs = (m) =>
  ["zubov", "--degree", String(m), "--phi", "1,0,0.05", "--rf", "1", "--double", ...sets];

const server = spawn(lyapkit, ["serve", "--port", "0"], { stdio: ["ignore", "pipe", "inherit"] });
const url = await new Promise((resolve, reject) => {
  server.stdout.once("data", (chunk) => {
    const m = /lyapkit serve: (http:\/\/\S+)/.exec(String(chunk));
    m ? resolve(m[1]) : reject(new Error(`unexpected first line: ${chunk}`));
  });
  server.once("exit", (code) => reject(new Error(`lyapkit serve exited with ${code}`)));
});

const profile = mkdtempSync(join(tmpdir(), "lyapkit-chromium-"));
const context = await chromium.launchPersistentContext(profile, {
  executablePath: "/usr/bin/chromium",
  headless: true,
  acceptDownloads: true,
  viewport: { width: 1320, height: 900 },
  args: ["--no-sandbox", "--disable-gpu", "--disable-quic", "--no-first-run",
         "--disable-background-networking", "--disable-component-update", "--disable-sync"],
});
try {
  const page = context.pages()[0] || (await context.newPage());
  const idle = () => page.waitForSelector('#status[data-state="idle"]', { timeout: 60000 });
  await page.goto(url);
  await idle();

  // M from 4 to 16 with the keyboard, as a user drags it.
  await page.$eval("#degree", (el) => { el.value = "4"; el.dispatchEvent(new Event("input")); });
  await page.waitForSelector('#numbers[data-degree="4"]', { timeout: 60000 });
  await idle();
  await page.focus("#degree");
  for (let k = 4; k < 16; ++k) await page.keyboard.press("ArrowRight");
  const moved = Date.now();
  await page.waitForSelector('#numbers[data-degree="16"]', { timeout: 60000 });
  await idle();
  console.log(`info: M = 16 drawn ${Date.now() - moved} ms after the last key press ` +
              `(${await page.textContent("#n-times")})`);
  const want = cli(zubovArgs(16));
  const shown = async (id) => ({
    text: await page.textContent(`#${id}`),
    value: Number(await page.getAttribute(`#${id}`, "data-value")),
  });
  const c = await shown("n-c"), ecct = await shown("n-ecct");
  check(c.value === want.c && c.text === want.c.toFixed(6),
        "M = 16: c on the page is the CLI's (--double)", `${c.text} (${c.value}) vs ${want.c}`);
  check(ecct.value === want.ecct && ecct.text === want.ecct.toFixed(5),
        "M = 16: eCCT on the page is the CLI's (--double)",
        `${ecct.text} (${ecct.value}) vs ${want.ecct}`);

  // A state inside the region and one outside: the decision text against `simulate --from`.
  const sep = cli(["model", ...sets]).sep[0];
  for (const [delta, omega, inside] of [[sep + 0.3, 3, true], [sep + 2.4, 22, false]]) {
    const point = await page.evaluate(([d, o]) => {
      const f = frame(), r = $("plane").getBoundingClientRect();
      return [r.left + (f.px(d) * r.width) / f.canvas.width,
              r.top + (f.py(o) * r.height) / f.canvas.height];
    }, [delta, omega]);
    const answer = page.waitForResponse((r) => r.url().includes("/api/simulate"));
    await page.mouse.click(point[0], point[1]);
    const from = new URL((await answer).url()).searchParams.get("from");
    await page.waitForSelector('#decision[data-state="idle"]', { timeout: 60000 });
    const text = await page.textContent("#decision");
    const sim = cli(["simulate", "--from", from, "--degree", "16", "--phi", "1,0,0.05", ...sets]);
    check(sim.inside === inside, `the state ${from} is ${inside ? "inside" : "outside"} the region`);
    check(text.includes(sim.inside ? "is_inside accepts the state" : "is_inside rejects the state"),
          `decision text for ${from} says ${sim.inside ? "accepts" : "rejects"}`, text);
    const fate = sim.synchronized ? "settles on the original SEP"
               : sim.settled ? `settles on SEP ${sim.settled_sep_k}` : "loses synchronism";
    check(text.includes(fate), `decision text for ${from} says it ${fate}`, text);
  }
  await page.screenshot({ path: join(buildDir, "explorer_screenshot.png") });

  // The header: downloaded, compiled with a tiny main, and its is_inside at the inside state.
  const download = page.waitForEvent("download");
  await page.click("#download");
  const header = join(buildDir, "explorer_lyapkit_v.h");
  await (await download).saveAs(header);
  const main = join(buildDir, "explorer_header_main.c");
  writeFileSync(main, `#include <stdio.h>\n#include "explorer_lyapkit_v.h"\nint main(void) {\n` +
    `  printf("%d %d\\n", lyapkit_v_is_inside(${sep + 0.3}, 3.0), ` +
    `lyapkit_v_is_inside(${sep + 2.4}, 22.0));\n  return 0;\n}\n`);
  const exe = join(buildDir, "explorer_header_main");
  execFileSync("cc", ["-std=c99", "-Wall", "-Wextra", "-Werror", "-pedantic", "-I", buildDir,
                      main, "-o", exe, "-lm"]);
  check(execFileSync(exe, { encoding: "utf8" }).trim() === "1 0",
        "the downloaded header compiles and is_inside accepts/rejects the two states");

  // ABLM: c, eCCT and the warning against `lyapkit ablm`, a region drawn, no header offered.
  for (const approx of ["ray", "trapezoid"]) {
    await page.selectOption("#method", `ablm-${approx}`);
    await page.waitForFunction((a) => {
      const t = document.getElementById("n-times").textContent;
      return t.startsWith("ablm") && document.getElementById("status").dataset.state === "idle";
    }, approx, { timeout: 60000 });
    const ablm = cli(["ablm", "--approx", approx, "--rf", "1", ...sets]);
    const c = await shown("n-c"), ecct = await shown("n-ecct");
    check(c.value === ablm.c && c.text === ablm.c.toFixed(6), `ABLM ${approx}: c is the CLI's`,
          `${c.text} (${c.value}) vs ${ablm.c}`);
    check(ecct.value === ablm.ecct && ecct.text === ablm.ecct.toFixed(5),
          `ABLM ${approx}: eCCT is the CLI's`, `${ecct.text} (${ecct.value}) vs ${ablm.ecct}`);
    const warning = await page.textContent("#warning");
    check(await page.isVisible("#warning") && warning === ablm.warning &&
          /not conservative/.test(ablm.warning),
          `ABLM ${approx}: the page says it is not conservative`, warning);
    check((await page.textContent("#n-conservative")).startsWith("no"),
          `ABLM ${approx}: conservative says no`);
    const region = await page.evaluate(() => view.result.region.length);
    check(region > 100, `ABLM ${approx}: its region is drawn`, `${region} points`);
    check(await page.isDisabled("#download"), `ABLM ${approx}: no header offered`);
  }
  await page.selectOption("#method", "zubov");
  await idle();
  check(!(await page.isVisible("#warning")), "back to Zubov: no ABLM warning");

  // A bad parameter: the command's message, no stack trace.
  await page.fill("#Ki", "abc");
  await page.press("#Ki", "Enter");
  await page.$eval("#Ki", (el) => el.dispatchEvent(new Event("change")));
  await page.waitForSelector("#error:not([hidden])", { timeout: 60000 });
  const error = (await page.textContent("#error")).trim();
  const message = cliError(["sd", "--set", "Xc=0.36", "--set", "Ki=abc", "--set", "Kp=10",
                            "--set", "Ic=1", "--json"]);
  check(error === message, "a bad Ki shows the command's message", `'${error}' vs '${message}'`);
  check(!/\bat \S+ \(|\.js:\d|\.cpp:\d|Traceback|stack/i.test(error), "no stack trace shown", error);
} finally {
  await context.close();
  server.kill("SIGTERM");
  rmSync(profile, { recursive: true, force: true });
}
console.log(failures ? `${failures} check(s) failed` : "all checks passed");
process.exit(failures ? 1 : 0);
