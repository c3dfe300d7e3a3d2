#!/usr/bin/env python3
"""sprung tests — browser_test.py: the animated view (`--animate`, `sprung view`) in a real
browser. Debian's chromium runs headless and is driven over the DevTools protocol on a pipe
(--remote-debugging-pipe; Python standard library only). For each page the test checks that it
loads without a script error or console error, moves the time slider to three times, takes a
screenshot of the 3-D view at each (kept in ARTEFACTS/ as test artefacts) and checks that the
robot's pixels move between them. A joint named like a script injection must show as text and
run nothing.

The layout: each page at 1200x800 and 1920x1080 (screenshots kept too) has every plot, the scene
and the controls inside the window (getBoundingClientRect). A 24-joint chain's plots give their 24
series 24 distinct (colour, dash) pairs. A model with link geoms (box_feet.urdf) shows its link's
ground force as an arrow and the robot's shadow on the ground.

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
CHAIN_JOINTS = 24


def chain_urdf(n):
    """A hanging chain of n revolute joints about y (fixed base): n series per joint plot."""
    links = ['<link name="l0"><inertial><mass value="1"/><inertia ixx="0.01" iyy="0.01" izz="0.01" ixy="0" ixz="0" '
             'iyz="0"/></inertial></link>']
    joints = []
    for i in range(1, n + 1):
        links.append('<link name="l%d"><inertial><origin xyz="0 0 -0.02"/><mass value="0.1"/><inertia ixx="1e-4" '
                     'iyy="1e-4" izz="1e-4" ixy="0" ixz="0" iyz="0"/></inertial></link>' % i)
        joints.append('<joint name="j%02d" type="revolute"><parent link="l%d"/><child link="l%d"/>'
                      '<origin xyz="0 0 %s" rpy="0 %.2f 0"/><axis xyz="0 1 0"/>'
                      '<limit lower="-3" upper="3" effort="1" velocity="1"/></joint>'
                      % (i, i - 1, i, "1.5" if i == 1 else "-0.04", 0.3 if i == 1 else 0.05))
    return '<?xml version="1.0"?>\n<robot name="chain">\n%s\n%s\n</robot>\n' % ("\n".join(links), "\n".join(joints))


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


def set_window(br, s, w, h):
    br.call("Emulation.setDeviceMetricsOverride", {"width": w, "height": h, "deviceScaleFactor": 1, "mobile": False},
            session=s)
    js(br, s, "window.dispatchEvent(new Event('resize')); 0")


INSIDE = """(function(){
  const W = window.innerWidth, H = window.innerHeight, out = [];
  const els = [].concat([].slice.call(document.querySelectorAll('#plots .panel')),
                        [document.getElementById('scene'), document.getElementById('controls')]);
  for (const e of els) {
    const r = e.getBoundingClientRect();
    const name = e.id || ('plot ' + (e.querySelector('.title') || e).textContent.slice(0, 30));
    if (!(r.left >= 0 && r.top >= 0 && r.right <= W + 0.5 && r.bottom <= H + 0.5 && r.width > 0 && r.height > 0))
      out.push(name + ' at ' + [r.left, r.top, r.right, r.bottom].map(Math.round).join(','));
  }
  return JSON.stringify({n: els.length, plots: document.querySelectorAll('#plots .panel').length, outside: out});
})()"""


def fit_check(br, s, name, outdir):
    """At each window size every plot, the scene and the controls lie inside the viewport."""
    for w, h in ((1200, 800), (1920, 1080)):
        set_window(br, s, w, h)
        r = json.loads(js(br, s, INSIDE))
        check(not r["outside"] and r["plots"] > 0,
              "%s at %dx%d: all %d plots, the scene and the controls inside the window%s" %
              (name, w, h, r["plots"], (": outside: " + "; ".join(r["outside"])) if r["outside"] else ""))
        shot = br.call("Page.captureScreenshot", {"format": "png"}, session=s)
        with open(os.path.join(outdir, "%s_%dx%d.png" % (name, w, h)), "wb") as f:
            f.write(base64.b64decode(shot["data"]))
    set_window(br, s, 1280, 720)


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
    fit_check(br, s, name, outdir)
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

        # 24 joints: 24 series in each joint plot
        chain = os.path.join(work, "chain.urdf")
        with open(chain, "w") as f:
            f.write(chain_urdf(CHAIN_JOINTS))
        chainpage = os.path.join(outdir, "chain.html")
        run([sprung, "sim", chain, "--duration", "1", "--quiet", "--animate", chainpage])
        # box feet from <collision> shapes: a ground force per link
        boxpage = os.path.join(outdir, "box_feet.html")
        run([sprung, "sim", os.path.join(src, "examples/urdf/box_feet.urdf"), "--duration", "1", "--quiet",
             "--animate", boxpage])
        check('"links":[{"name":' in open(boxpage, encoding="utf-8").read(), "box_feet: the page carries its links' ground force")

        # a hand-edited two-row trace spanning 10^6 s: the view lowers its frame rate (200 frames
        # at most, 100 per row) instead of writing 6e7 frames; the page must still load and play
        short_csv, span_csv = os.path.join(work, "short.csv"), os.path.join(work, "span.csv")
        run([sprung, "sim", os.path.join(src, "examples/urdf/double_pendulum.urdf"), "--duration", "0.01", "--quiet",
             "--poses", "--out", short_csv])
        lines, rows = [], 0
        for line in open(short_csv):
            if line[:1].isdigit() or line[:1] == "-":
                rows += 1
                if rows > 2:
                    break
                if rows == 2:
                    line = "1e6" + line[line.index(","):]
            lines.append(line)
        with open(span_csv, "w") as f:
            f.writelines(lines)
        spanpage = os.path.join(outdir, "span.html")
        run([sprung, "view", span_csv, "--out", spanpage])
        check(os.path.getsize(spanpage) < 200000, "span: the view of a 10^6 s two-row trace is %d bytes" %
              os.path.getsize(spanpage))

        br = Browser(exe, os.path.join(work, "profile"))
        try:
            play_check(br, drop, "drop", [0.05, 0.30, 0.60], outdir)   # falling, at touchdown, rebounding
            play_check(br, pend, "pendulum", [0.0, 0.5, 1.0], outdir)
            play_check(br, meshpage, "mesh", [0.0, 0.3, 0.6], outdir)  # a swing lasts 1.2 s
            s = play_check(br, chainpage, "chain", [0.0, 0.3, 0.6], outdir)
            styles = json.loads(js(br, s, """JSON.stringify([].map.call(document.querySelectorAll('#plots .panel'),
                (p) => [].map.call(p.querySelectorAll('.legend .item'), (i) => [i.dataset.color, i.dataset.dash])))"""))
            check(len(styles) >= 1 and all(len(p) == CHAIN_JOINTS for p in styles[:1]),
                  "chain: the joint-angle plot has %d series (legends: %s)" % (CHAIN_JOINTS, [len(p) for p in styles]))
            for i, p in enumerate(styles):
                pairs = set(tuple(x) for x in p)
                check(len(pairs) == len(p), "chain: plot %d's %d series get %d distinct (colour, dash) pairs" %
                      (i + 1, len(p), len(pairs)))
            api = json.loads(js(br, s, "JSON.stringify([...Array(24).keys()].map((i) => {"
                                       "const st = window.sprungSeriesStyle(i); return st.color + '/' + st.dash.join(','); }))"))
            check(len(set(api)) == 24, "the page's series styles 0..23 are 24 distinct (colour, dash) pairs")
            s = play_check(br, boxpage, "box_feet", [0.0, 0.2, 0.8], outdir)
            js(br, s, "(function(){const e=document.getElementById('time'); e.value='48';"
                      "e.dispatchEvent(new Event('input')); return 0;})()")
            check(int(js(br, s, "document.body.dataset.linkArrows")) >= 1,
                  "box_feet: the link's ground force is drawn as an arrow at t = 0.8 s")
            check(int(js(br, s, "document.body.dataset.shadow")) >= 1, "box_feet: the robot casts a shadow on the ground")
            help_text = js(br, s, "document.getElementById('help').textContent")
            check(all(k in help_text for k in ("t=", "view=", "follow=", "play=")),
                  "the page's help documents the URL options t=, view=, follow=, play=")
            s = open_page(br, evil_html)
            check(js(br, s, "document.body.dataset.status") == "ok" and "PWNED" not in js(br, s, "document.title"),
                  "injection: the page loads and the injected script did not run")
            legend = js(br, s, "document.getElementById('plots').textContent")
            check("</script><script>alert(1);document.title='PWNED'</script>" in legend,
                  "injection: the joint name is shown as text in the legend")
            check(js(br, s, "document.scripts.length") == 2, "injection: the page has its two script elements only")
            errs = errors_in(br.events)
            check(not errs, "injection: no dialogs, script or console errors" + ((": " + "; ".join(errs)) if errs else ""))
            br.events.clear()
            s = open_page(br, spanpage)
            check(js(br, s, "document.body.dataset.status") == "ok", "span: the page of a lowered frame rate loads")
            last = int(js(br, s, "document.getElementById('time').max"))
            js(br, s, "(function(){const e=document.getElementById('time'); e.value='%d';"
                      "e.dispatchEvent(new Event('input')); return 0;})()" % last)
            check(last == 199 and int(js(br, s, "document.body.dataset.frame")) == last,
                  "span: 200 frames, and the slider's end shows the last (max %d)" % last)
            errs = errors_in(br.events)
            check(not errs, "span: no script or console errors" + ((": " + "; ".join(errs)) if errs else ""))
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
