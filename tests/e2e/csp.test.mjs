// The page under the dev server's Content-Security-Policy, in headless Chromium: a whole session
// (the overlay loads, collections and outlines are switched, the colour ramp changes, the probe
// and a tooltip show, a search runs, a route is planned in the worker and one is checked) causes
// no policy violation and no console error; and the policy is really enforced (an inline script
// is refused).
import assert from "node:assert/strict";
import { test } from "node:test";
import { HOSPITAL, openPage, planFreeRoute, recordViolations, routeDone, routeRequest, RUNWAY, screenPoint, serverAndBrowser, settled } from "./page.mjs";

const env = serverAndBrowser();

const violations = (page) => page.evaluate(() => window.__violations);
const cspMessages = (problems) => problems.filter((p) => /Content.Security.Policy|Refused to/i.test(p));

test("the policy: no 'unsafe-eval' nor 'unsafe-inline', WebAssembly allowed, on the page and what it loads", async () => {
  assert.doesNotMatch(env.dev.policy, /'unsafe-eval'|'unsafe-inline'/);
  assert.match(env.dev.policy, /script-src 'self' 'wasm-unsafe-eval' 'sha256-[A-Za-z0-9+/]+=*'(;|$)/);
  assert.match(env.dev.policy, /style-src 'self'(;|$)/);
  assert.match(env.dev.policy, /worker-src 'self'(;|$)/);
  for (const path of ["", "main.js", "app/route-worker.js", "pkg/rgeofield.js", "pkg/rgeofield_bg.wasm", "style.css", "locs/40.42,-86.92,100/0"]) {
    const response = await fetch(`${env.dev.url}${path}`);
    assert.equal(response.headers.get("content-security-policy"), env.dev.policy, `/${path}`);
  }
});

test("a whole session under the policy: no violation, no console error", async () => {
  const s = await openPage(env.chrome, env.dev, "?tiles=none", { init: recordViolations });
  try {
    const { page } = s;
    assert.deepEqual(await violations(page), [], "loading the page and the overlay");

    // Collections off and on, outlines off and on, another ramp (the legend is drawn by the wasm).
    await page.click('input[data-collection="HOSPITALS"]');
    await page.click('input[data-collection="FIRESTATIONS"]');
    await settled(page);
    await page.click('input[data-collection="HOSPITALS"]');
    await page.click('input[data-collection="FIRESTATIONS"]');
    await page.uncheck("#outlines");
    await page.check("#outlines");
    await page.selectOption("#ramp", "viridis");
    await page.fill("#opacity", "0.7");
    await settled(page);

    // The probe and an outline's tooltip.
    const p = await screenPoint(page, HOSPITAL);
    await page.mouse.move(p.x, p.y);
    await page.waitForFunction(() => document.getElementById("probe-units").childElementCount > 0 && document.querySelector(".leaflet-tooltip"));

    // A search (the backend geocodes), then a route planned in the worker and one checked.
    await page.fill("#search-text", "Purdue University");
    await page.press("#search-text", "Enter");
    await settled(page);
    const planned = await planFreeRoute(page);
    assert.equal(planned.state, "ready", planned.message);
    const across = { type: "LineString", coordinates: [[RUNWAY[1], RUNWAY[0] + 0.005], [RUNWAY[1], RUNWAY[0] - 0.005]] };
    await routeRequest(page, () => page.setInputFiles("#route-file", { name: "across.geojson", mimeType: "application/geo+json", buffer: Buffer.from(JSON.stringify(across)) }));
    const checked = await routeDone(page);
    assert.equal(checked.state, "ready", checked.message);
    assert.ok(checked.violations.length >= 1, "the check ran in the worker (the runway is crossed)");

    assert.deepEqual(await violations(page), []);
    assert.deepEqual(cspMessages(s.problems), []);
    assert.deepEqual(s.problems, []);

    // The policy is enforced, not merely sent: an inline script does not run. (eval cannot be
    // tried from here: the DevTools protocol's own evaluations are exempt from the policy.)
    const inline = await page.evaluate(() => {
      const script = document.createElement("script");
      script.textContent = "window.__inline = 1";
      document.head.append(script);
      return window.__inline;
    });
    assert.equal(inline, undefined);
    await page.waitForFunction(() => window.__violations.length >= 1);
    assert.ok((await violations(page)).some((v) => /^script-src(-elem)? blocked inline/.test(v)), (await violations(page)).join("\n"));
  } finally {
    await s.close();
  }
});
