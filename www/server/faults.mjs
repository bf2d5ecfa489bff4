// A test-only fault switch for the LAR-backend routes. The dev server mounts it only when started
// with --faults (or RGEOFIELD_DEV_FAULTS=1); otherwise /__fault does not exist.
//
//   POST /__fault?mode=MODE[&count=N][&delay=MS]   the next N backend requests (default: all, until
//                                                  mode=none) fail as MODE says
//   GET  /__fault                                  the current setting, as JSON
//
// MODE: none | 500 (HTTP 500 with a JSON error) | invalid-json (HTTP 200, a body that is not JSON)
// | timeout (never answers; the connection stays open until the client gives up) | slow (answers
// normally after `delay` ms, default 1500).
import { sendJSON } from "./lar-backend.mjs";

const MODES = ["none", "500", "invalid-json", "timeout", "slow"];

export function faultSwitch() {
  let setting = { mode: "none", count: null, delay: 1500 };

  /** The /__fault route. */
  const control = (req, res) => {
    const query = new URL(req.url, "http://localhost").searchParams;
    if (req.method === "GET") return sendJSON(res, 200, setting);
    if (req.method !== "POST") {
      res.setHeader("allow", "GET, POST");
      return sendJSON(res, 405, { error: "GET shows the fault setting, POST ?mode=… changes it" });
    }
    const mode = query.get("mode") ?? "none";
    const count = query.has("count") ? Number(query.get("count")) : null;
    const delay = query.has("delay") ? Number(query.get("delay")) : 1500;
    if (!MODES.includes(mode)) return sendJSON(res, 400, { error: `mode must be one of ${MODES.join(", ")}` });
    if (count !== null && !(Number.isInteger(count) && count >= 0)) return sendJSON(res, 400, { error: "count must be an integer >= 0" });
    if (!(Number.isFinite(delay) && delay >= 0)) return sendJSON(res, 400, { error: "delay must be a number of ms >= 0" });
    setting = { mode, count, delay };
    sendJSON(res, 200, setting);
  };

  /** `handler` with the current fault applied first. */
  const wrap = (handler) => async (req, res, rest) => {
    const { mode, count, delay } = setting;
    if (mode === "none" || count === 0) return handler(req, res, rest);
    if (count !== null) setting = { ...setting, count: count - 1 };
    switch (mode) {
      case "500":
        return sendJSON(res, 500, { error: "injected fault: internal server error" });
      case "invalid-json":
        res.writeHead(200, { "content-type": "application/json; charset=utf-8", "cache-control": "no-store" });
        return res.end('{"search": {"longitude": -86.9, "latitude": 40.4, "radius": 10');
      case "timeout":
        return new Promise((done) => req.socket.once("close", done)); // never answers
      case "slow":
        await new Promise((done) => setTimeout(done, delay));
        return handler(req, res, rest);
    }
  };

  return { control, wrap };
}
