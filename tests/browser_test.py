#!/usr/bin/env python3
"""sprung tests — browser_test.py: the animated view (`--animate`, `sprung view`) in a real
browser. Debian's chromium runs headless and is driven over the DevTools protocol on a pipe
(--remote-debugging-pipe; Python standard library only). For each page the test checks that it
loads without a script error or console error, moves the time slider to three times, takes a
screenshot of the 3-D view at each (kept in ARTEFACTS/ as test artefacts) and checks that the
robot's pixels move between them. A joint named like a script injection must show as text and
run nothing.

usage: browser_test.py SPRUNG SOURCE_DIR ARTEFACTS [CHROMIUM]   exit 77 (skip) without chromium
"""
import base64
import json
import os
import select
import shutil
import struct
import subprocess
import sys
import tempfile
import time
import zlib

SKIP = 77
MESHBOT = """<?xml version="1.0"?>
<robot name="meshbot">
  <material name="orange"><color rgba="0.85 0.4 0.15 1"/></material>
  <link name="base"><inertial><mass value="1"/><inertia ixx="0.01" iyy="0.01" izz="0.01" ixy="0" ixz="0" iyz="0"/></inertial></link>
  <link name="arm">
    <inertial><origin xyz="0 0 -0.3"/><mass value="1"/><inertia ixx="0.01" iyy="0.01" izz="0.01" ixy="0" ixz="0" iyz="0"/></inertial>
    <visual><origin xyz="0 0 -0.3"/><geometry><mesh filename="%s" scale="2 2 2"/></geometry><material name="orange"/></visual>
  </link>
  <joint name="swing" type="revolute"><parent link="base"/><child link="arm"/><origin xyz="0 0 1" rpy="0 0.8 0"/>
    <axis xyz="0 1 0"/><limit lower="-3" upper="3" effort="1" velocity="1"/></joint>
</robot>
"""
fails = []


def check(ok, what):
    print(("ok: " if ok else "FAIL: ") + what)
    if not ok:
        fails.append(what)


# ------------------------------------------------------------------ PNG (8-bit RGB/RGBA, no interlace)
def png_decode(data):
    assert data[:8] == b"\x89PNG\r\n\x1a\n", "not a PNG"
    pos, idat, w = 8, b"", 0
    while pos < len(data):
        n, kind = struct.unpack(">I4s", data[pos:pos + 8])
        body = data[pos + 8:pos + 8 + n]
        if kind == b"IHDR":
            w, h, depth, ctype, _, _, interlace = struct.unpack(">IIBBBBB", body)
            assert depth == 8 and ctype in (2, 6) and interlace == 0, "unsupported PNG"
            bpp = 3 if ctype == 2 else 4
        elif kind == b"IDAT":
            idat += body
        pos += 12 + n
    raw = zlib.decompress(idat)
    stride = w * bpp
    rows, prev = [], bytearray(stride)
    for y in range(h):
        f = raw[y * (stride + 1)]
        line = bytearray(raw[y * (stride + 1) + 1:(y + 1) * (stride + 1)])
        if f == 0:
            rows.append(bytes(line))
            prev = line
            continue
        if f == 2:  # up: one pass without the per-byte branches
            line = bytearray((x + p) & 255 for x, p in zip(line, prev))
            rows.append(bytes(line))
            prev = line
            continue
        for i in range(stride):
            a = line[i - bpp] if i >= bpp else 0
            b = prev[i]
            c = prev[i - bpp] if i >= bpp else 0
            if f == 1:
                line[i] = (line[i] + a) & 255
            elif f == 2:
                line[i] = (line[i] + b) & 255
            elif f == 3:
                line[i] = (line[i] + (a + b) // 2) & 255
            elif f == 4:
                p = a + b - c
                pa, pb, pc = abs(p - a), abs(p - b), abs(p - c)
                line[i] = (line[i] + (a if pa <= pb and pa <= pc else b if pb <= pc else c)) & 255
        rows.append(bytes(line))
        prev = line
    return w, h, bpp, rows


def robot_mask(png):
    """The robot's pixels: the view draws bodies in orange-red shades (r well above g and b);
    the ground is grey-green, the background grey-blue, contacts blue, force arrows green."""
    w, h, bpp, rows = png_decode(png)
    mask = set()
    for y in range(h):
        r = rows[y]
        for x, (R, G, B) in enumerate(zip(r[0::bpp], r[1::bpp], r[2::bpp])):
            if R > 120 and R - B > 60 and R - G > 30:
                mask.add((x, y))
    return mask


# ------------------------------------------------------------------ DevTools protocol over a pipe
class Browser:
    def __init__(self, exe, profile):
        to_child_r, self.to_child = os.pipe()
        self.from_child, from_child_w = os.pipe()

        def fds():  # the protocol's pipe is fd 3 (commands in) and fd 4 (replies out)
            a, b = os.dup(to_child_r), os.dup(from_child_w)
            os.dup2(a, 3)  # inheritable; every other descriptor here is close-on-exec
            os.dup2(b, 4)

        args = [exe, "--headless", "--no-sandbox", "--disable-gpu", "--disable-background-networking",
                "--disable-component-update", "--disable-sync", "--no-first-run", "--user-data-dir=" + profile,
                "--remote-debugging-pipe", "--hide-scrollbars", "about:blank"]
        self.log = open(os.path.join(profile + ".log"), "w")
        self.proc = subprocess.Popen(args, close_fds=False, preexec_fn=fds, stdout=self.log, stderr=self.log)
        os.close(to_child_r)
        os.close(from_child_w)
        self.buf, self.next_id, self.events = b"", 0, []

    def _read(self, deadline):
        while b"\0" not in self.buf:
            left = deadline - time.time()
            if left <= 0 or not select.select([self.from_child], [], [], left)[0]:
                raise TimeoutError("no reply from chromium")
            chunk = os.read(self.from_child, 1 << 20)
            if not chunk:
                raise EOFError("chromium closed the protocol pipe")
            self.buf += chunk
        msg, self.buf = self.buf.split(b"\0", 1)
        return json.loads(msg)

    def call(self, method, params=None, session=None, timeout=30):
        self.next_id += 1
        msg = {"id": self.next_id, "method": method, "params": params or {}}
        if session:
            msg["sessionId"] = session
        os.write(self.to_child, json.dumps(msg).encode() + b"\0")
        deadline = time.time() + timeout
        while True:
            m = self._read(deadline)
            if m.get("id") == self.next_id:
                if "error" in m:
                    raise RuntimeError("%s: %s" % (method, m["error"]))
                return m.get("result", {})
            self.events.append(m)

    def wait_event(self, name, timeout=30):
        deadline = time.time() + timeout
        for i, m in enumerate(self.events):
            if m.get("method") == name:
                del self.events[i]
                return m
        while True:
            m = self._read(deadline)
            if m.get("method") == name:
                return m
            self.events.append(m)

    def close(self):
        try:
            self.call("Browser.close", timeout=5)
        except Exception:
            pass
        try:
            self.proc.wait(timeout=10)
        except subprocess.TimeoutExpired:
            self.proc.kill()
        self.log.close()


def errors_in(events):
    out = []
    for m in events:
        meth, p = m.get("method"), m.get("params", {})
        if meth == "Runtime.exceptionThrown":
            out.append("exception: " + json.dumps(p.get("exceptionDetails", {}).get("exception", {}).get("description")))
        elif meth == "Runtime.consoleAPICalled" and p.get("type") in ("error", "assert"):
            out.append("console.error: " + json.dumps(p.get("args")))
        elif meth == "Log.entryAdded" and p.get("entry", {}).get("level") == "error":
            out.append("log: " + p["entry"].get("text", ""))
        elif meth == "Page.javascriptDialogOpening":
            out.append("dialog opened: " + p.get("message", ""))
    return out


def open_page(br, path):
    t = br.call("Target.createTarget", {"url": "about:blank"})
    s = br.call("Target.attachToTarget", {"targetId": t["targetId"], "flatten": True})["sessionId"]
    for m in ("Runtime.enable", "Page.enable", "Log.enable"):
        br.call(m, session=s)
    br.call("Emulation.setDeviceMetricsOverride", {"width": 1280, "height": 720, "deviceScaleFactor": 1, "mobile": False},
            session=s)
    br.events.clear()
    br.call("Page.navigate", {"url": "file://" + os.path.abspath(path)}, session=s)
    br.wait_event("Page.loadEventFired")
    return s


def js(br, s, expr):
    r = br.call("Runtime.evaluate", {"expression": expr, "returnByValue": True}, session=s)
    if "exceptionDetails" in r:
        raise RuntimeError("evaluating %s: %s" % (expr, r["exceptionDetails"]))
    return r["result"].get("value")


def play_check(br, html, name, times, outdir):
    """Load html, step the slider to each time, screenshot the 3-D view, check motion."""
    s = open_page(br, html)
    status = js(br, s, "document.body.dataset.status")
    check(status == "ok", "%s: the page loaded (data-status=%s, title %r)" % (name, status, js(br, s, "document.title")))
    scene = [int(v) for v in js(br, s, "document.body.dataset.scene").split(",")]
    nframe = int(js(br, s, "document.getElementById('time').max")) + 1
    masks = []
    for t in times:
        frame = min(nframe - 1, round(t * 60))
        # move the slider as a user would: set its value and fire the input event
        js(br, s, "(function(){const e=document.getElementById('time'); e.value='%d';"
                  "e.dispatchEvent(new Event('input')); return 0;})()" % frame)
        shown = int(js(br, s, "document.body.dataset.frame"))
        check(shown == frame, "%s: slider at frame %d shows frame %d" % (name, frame, shown))
        shot = br.call("Page.captureScreenshot", {"format": "png", "clip": {"x": scene[0], "y": scene[1], "width": scene[2],
                                                  "height": scene[3], "scale": 0.5}}, session=s)
        png = base64.b64decode(shot["data"])
        with open(os.path.join(outdir, "%s_t%.2f.png" % (name, t)), "wb") as f:
            f.write(png)
        masks.append(robot_mask(png))
    for t, m in zip(times, masks):
        check(len(m) > 80, "%s: robot visible at t = %.2f s (%d pixels)" % (name, t, len(m)))
    for i in range(1, len(masks)):
        a, b = masks[i - 1], masks[i]
        moved = len(a ^ b) / max(1, len(a | b))
        check(moved > 0.05, "%s: robot pixels change between t = %.2f and %.2f s (%.0f %% of them differ)" %
              (name, times[i - 1], times[i], 100 * moved))
    errs = errors_in(br.events)
    check(not errs, "%s: no script or console errors%s" % (name, (": " + "; ".join(errs)) if errs else ""))
    br.events.clear()
    return s


def run(cmd):
    r = subprocess.run(cmd, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    if r.returncode != 0:
        print("FAIL: %s exited %d: %s" % (" ".join(cmd), r.returncode, r.stderr.strip()[:400]))
        sys.exit(1)


def main():
    if len(sys.argv) < 4:
        print(__doc__)
        return 2
    sprung, src, outdir = sys.argv[1:4]
    exe = sys.argv[4] if len(sys.argv) > 4 and sys.argv[4] else shutil.which("chromium") or shutil.which("chromium-browser")
    if not exe or not os.path.exists(exe):
        print("SKIP: chromium not found (Debian package chromium; scripts/deps installs it)")
        return SKIP
    os.makedirs(outdir, exist_ok=True)
    work = tempfile.mkdtemp(prefix="sprung-browser-")
    try:
        drop = os.path.join(outdir, "drop.html")
        run([sprung, "drop", "--variant", "bsea", "--height", "0.3", "--t-max", "1.2", "--animate", drop])
        pend = os.path.join(outdir, "pendulum.html")
        run([sprung, "sim", os.path.join(src, "examples/urdf/double_pendulum.urdf"), "--duration", "2", "--quiet",
             "--animate", pend])
        # a link drawn as its visual mesh (an icosphere in orange)
        mesh_urdf = os.path.join(work, "meshbot.urdf")
        with open(mesh_urdf, "w") as f:
            f.write(MESHBOT % os.path.join(os.path.abspath(src), "tests/data/meshes/icosphere.obj"))
        meshpage = os.path.join(outdir, "mesh.html")
        run([sprung, "sim", mesh_urdf, "--duration", "1.5", "--quiet", "--animate", meshpage])
        check('"meshes":[{"body":1,' in open(meshpage, encoding="utf-8").read(), "mesh: the page carries the mesh")
        # a joint whose name is a script injection: the page must show it as text and run nothing
        with open(os.path.join(src, "examples/urdf/double_pendulum.urdf")) as f:
            urdf = f.read()
        evil = "&lt;/script&gt;&lt;script&gt;alert(1);document.title='PWNED'&lt;/script&gt;"
        import re
        first = re.search(r'<joint name="([^"]+)"', urdf).group(1)
        urdf = urdf.replace('"%s"' % first, '"%s"' % evil)
        evil_urdf = os.path.join(work, "evil.urdf")
        with open(evil_urdf, "w") as f:
            f.write(urdf)
        evil_csv, evil_html = os.path.join(work, "evil.csv"), os.path.join(outdir, "injection.html")
        run([sprung, "sim", evil_urdf, "--duration", "0.5", "--quiet", "--poses", "--out", evil_csv])
        run([sprung, "view", evil_csv, "--out", evil_html])
        page = open(evil_html, encoding="utf-8").read()
        check("</script><script>alert" not in page, "injection: the raw joint name does not appear in the page")

        br = Browser(exe, os.path.join(work, "profile"))
        try:
            play_check(br, drop, "drop", [0.05, 0.30, 0.60], outdir)   # falling, at touchdown, rebounding
            play_check(br, pend, "pendulum", [0.0, 0.5, 1.0], outdir)
            play_check(br, meshpage, "mesh", [0.0, 0.3, 0.6], outdir)  # a swing lasts 1.2 s
            s = open_page(br, evil_html)
            check(js(br, s, "document.body.dataset.status") == "ok" and "PWNED" not in js(br, s, "document.title"),
                  "injection: the page loads and the injected script did not run")
            legend = js(br, s, "document.getElementById('plots').textContent")
            check("</script><script>alert(1);document.title='PWNED'</script>" in legend,
                  "injection: the joint name is shown as text in the legend")
            check(js(br, s, "document.scripts.length") == 2, "injection: the page has its two script elements only")
            errs = errors_in(br.events)
            check(not errs, "injection: no dialogs, script or console errors" + ((": " + "; ".join(errs)) if errs else ""))
        finally:
            br.close()
    finally:
        shutil.rmtree(work, ignore_errors=True)
    print("screenshots in " + outdir)
    if fails:
        print("%d browser check(s) failed" % len(fails))
        return 1
    print("all browser checks passed")
    return 0


if __name__ == "__main__":
    sys.exit(main())
