#!/usr/bin/env python3
"""Loads the live view in headless Chromium and checks it as a person would look at it.

Drives Chromium over the DevTools protocol on a pipe (--remote-debugging-pipe: no port is
opened, nothing leaves the machine) and checks, with bounded waits (no timing is judged):
  - the page loads: every request answered (no failed load), no console message of any
    kind, no uncaught exception, and the page's own error count (body data-errors) is 0;
  - it shows every drone given (--drones): each is listed in the scene's drone table, with a
    position from motion capture;
  - it updates: two snapshots of what it shows (the newest mocap stamp and the drone table)
    taken after the page drew more scenes differ;
  - the mesh panel was drawn (isolation status and the topic table).
A screenshot of the page is written to --screenshot. Chromium may be started before the page
is served: it navigates once the URL answers (bounded by --wait). Prints one line per check;
exits 0 when all pass, 1 otherwise.

  browser_check.py URL --drones drone1,drone2 --screenshot FILE [--chromium chromium] [--wait 30]
                   [--screenshot-when JS]
"""
import argparse
import base64
import json
import os
import subprocess
import sys
import tempfile
import time
import urllib.request


class Browser:
    """Chromium with the DevTools protocol on fds 3 (commands in) and 4 (replies, events out)."""

    def __init__(self, chromium, profile):
        cmd_r, self._cmd_w = os.pipe()
        self._out_r, out_w = os.pipe()
        # The child's fds 3 and 4 must be the pipe ends: dup'ed there before exec (os.pipe's own
        # fds close at exec, so nothing else is inherited; close_fds would close 3 and 4 again).
        def child_fds():
            tmp = (os.dup(cmd_r), os.dup(out_w))  # neither is 3 or 4: those are taken by the pipes
            for fd, target in zip(tmp, (3, 4)):
                os.dup2(fd, target)  # the copy is inheritable
                os.close(fd)
        self.proc = subprocess.Popen(
            [chromium, "--headless", "--no-sandbox", "--disable-gpu", "--no-first-run", "--no-default-browser-check",
             "--disable-extensions", "--disable-background-networking", "--disable-sync", "--mute-audio",
             "--remote-debugging-pipe", "--user-data-dir=" + profile, "--window-size=1400,1000", "about:blank"],
            close_fds=False, preexec_fn=child_fds, stdout=subprocess.DEVNULL, stderr=open(os.environ.get("CHROMIUM_LOG", os.devnull), "w"))
        os.close(cmd_r)
        os.close(out_w)
        self._buf = b""
        self._id = 0
        self.events = []

    def _read_message(self, deadline):
        while b"\0" not in self._buf:
            if time.monotonic() > deadline:
                raise TimeoutError("no reply from chromium")
            chunk = os.read(self._out_r, 1 << 16)
            if not chunk:
                raise EOFError("chromium closed the DevTools pipe")
            self._buf += chunk
        msg, self._buf = self._buf.split(b"\0", 1)
        return json.loads(msg)

    def call(self, method, params=None, session=None, timeout=20.0):
        self._id += 1
        msg = {"id": self._id, "method": method, "params": params or {}}
        if session:
            msg["sessionId"] = session
        os.write(self._cmd_w, json.dumps(msg).encode() + b"\0")
        deadline = time.monotonic() + timeout
        while True:
            m = self._read_message(deadline)
            if m.get("id") == self._id:
                if "error" in m:
                    raise RuntimeError("%s: %s" % (method, m["error"]))
                return m.get("result", {})
            self.events.append(m)

    def close(self):
        try:
            self.call("Browser.close", timeout=5.0)
        except Exception:
            pass
        try:
            self.proc.wait(timeout=10)
        except subprocess.TimeoutExpired:
            self.proc.kill()
            self.proc.wait()


STATE_JS = """JSON.stringify({
  data: Object.assign({}, document.body.dataset),
  drones: Array.from(document.querySelectorAll('#drones tbody tr')).map(r => Array.from(r.cells).map(c => c.textContent)),
  topics: document.querySelectorAll('#topics tbody tr').length,
  isolation: document.getElementById('isolation').textContent
})"""


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("url")
    ap.add_argument("--drones", required=True)
    ap.add_argument("--screenshot", required=True)
    ap.add_argument("--chromium", default="chromium")
    ap.add_argument("--wait", type=float, default=30.0, help="bound of each wait, s")
    ap.add_argument("--screenshot-when", default="",
                    help="a JavaScript condition to wait for (bounded by --wait) before the screenshot, e.g. "
                         "'Number(document.body.dataset.t) > 10'")
    a = ap.parse_args()
    drones = a.drones.split(",")
    fails = 0

    def check(ok, what):
        nonlocal fails
        print(("ok: " if ok else "FAIL: ") + what)
        fails += 0 if ok else 1

    with tempfile.TemporaryDirectory(prefix="liveview-chromium-") as profile:
        b = Browser(a.chromium, profile)
        try:
            target = b.call("Target.createTarget", {"url": "about:blank"})["targetId"]
            s = b.call("Target.attachToTarget", {"targetId": target, "flatten": True})["sessionId"]
            for m in ("Page.enable", "Runtime.enable", "Log.enable", "Network.enable"):
                b.call(m, session=s)
            b.call("Emulation.setDeviceMetricsOverride",
                   {"width": 1400, "height": 1000, "deviceScaleFactor": 1, "mobile": False}, session=s)
            # Chromium is started before the page is served (its start-up is slow on a loaded
            # machine): navigate once the server answers.
            deadline = time.monotonic() + a.wait
            while True:
                try:
                    urllib.request.urlopen(a.url, timeout=2).close()
                    break
                except OSError:
                    if time.monotonic() > deadline:
                        break  # navigate anyway: the failed load is reported below
                    time.sleep(0.25)
            b.call("Page.navigate", {"url": a.url}, session=s)

            def state():
                r = b.call("Runtime.evaluate", {"expression": STATE_JS, "returnByValue": True}, session=s)
                return json.loads(r["result"]["value"])

            def wait_for(pred, what):
                deadline = time.monotonic() + a.wait
                st = None
                while time.monotonic() < deadline:
                    try:
                        st = state()
                        if pred(st):
                            return st
                    except (RuntimeError, KeyError, ValueError):
                        pass  # the page is still loading
                    time.sleep(0.25)
                print("FAIL: %s within %.0f s; last state: %s" % (what, a.wait, json.dumps(st)))
                return None

            def shows_all(st):
                names = [row[0] for row in st["drones"] if len(row) > 1 and row[1] != "no truth"]
                return int(st["data"].get("scenes", "0")) >= 1 and all(d in names for d in drones)

            first = wait_for(shows_all, "the page shows every drone (%s) with a position" % a.drones)
            check(first is not None, "the page shows every drone (%s) with a position from motion capture" % a.drones)
            if first is not None:
                n0 = int(first["data"]["scenes"])
                second = wait_for(lambda st: int(st["data"]["scenes"]) >= n0 + 5 and st["data"]["stamp"] != first["data"]["stamp"],
                                  "the page draws newer scenes")
                check(second is not None and second["drones"] != first["drones"],
                      "the page updates: two snapshots differ (scenes %s -> %s, stamp %s -> %s)" %
                      (n0, second and second["data"]["scenes"], first["data"]["stamp"], second and second["data"]["stamp"]))
                mesh = wait_for(lambda st: int(st["data"].get("meshes", "0")) >= 1 and st["topics"] > 0, "the mesh panel is drawn")
                check(mesh is not None, "the mesh panel is drawn (%s topics, %s)" %
                      (mesh and mesh["topics"], mesh and mesh["isolation"]))
                final = mesh or second or first
                check(final["data"].get("errors") == "0", "the page counted no error (data-errors=%s)" % final["data"].get("errors"))
            if a.screenshot_when:
                deadline = time.monotonic() + a.wait
                while time.monotonic() < deadline:
                    r = b.call("Runtime.evaluate", {"expression": "Boolean(%s)" % a.screenshot_when, "returnByValue": True},
                               session=s)
                    if r.get("result", {}).get("value") is True:
                        break
                    time.sleep(0.1)
                else:
                    print("note: the screenshot condition did not hold within %.0f s" % a.wait)
            png = b.call("Page.captureScreenshot", {"format": "png"}, session=s)["data"]
            with open(a.screenshot, "wb") as f:
                f.write(base64.b64decode(png))
            print("screenshot: " + a.screenshot)
        finally:
            b.close()

    console = [e for e in b.events if e.get("method") == "Runtime.consoleAPICalled"]
    exceptions = [e for e in b.events if e.get("method") == "Runtime.exceptionThrown"]
    log = [e for e in b.events if e.get("method") == "Log.entryAdded"]
    failed = [e for e in b.events if e.get("method") == "Network.loadingFailed"]
    for e in console:
        p = e["params"]
        print("  console %s: %s" % (p.get("type"), " ".join(str(x.get("value", x.get("description"))) for x in p.get("args", []))))
    for e in exceptions:
        print("  exception: %s" % e["params"]["exceptionDetails"].get("exception", {}).get("description"))
    for e in log:
        print("  log %s: %s %s" % (e["params"]["entry"].get("level"), e["params"]["entry"].get("text"), e["params"]["entry"].get("url", "")))
    for e in failed:
        print("  failed load: %s" % e["params"].get("errorText"))
    check(not console and not exceptions and not log and not failed,
          "no console message, exception, log entry or failed load (%d, %d, %d, %d)" %
          (len(console), len(exceptions), len(log), len(failed)))
    print("browser check: %d failed" % fails)
    return 1 if fails else 0


if __name__ == "__main__":
    sys.exit(main())
