#!/usr/bin/env python3
"""The web client in a real browser: Debian's Chromium driven by Playwright (no browser
download). It starts `hpr serve --web-client` on loopback, and a second static server for the
same files on another port, so that the page calls the API across origins as any front end
would (CORS). In the page: an example is loaded, a flight is flown and drawn line by line, a
sweep runs to its aggregate with its scatter and ellipses, GeoJSON and KML are downloaded;
then the page served by hpr itself at / flies too. Screenshots go to --out.

Every wait is bounded; the servers are stopped at the end whatever happens.

    python3 clients/web/tests/test_browser.py --binary target/release/hpr --out target/web-test
"""

import argparse
import functools
import http.server
import json
import os
import signal
import subprocess
import sys
import threading
import time
import xml.etree.ElementTree as ET

from playwright.sync_api import sync_playwright

HERE = os.path.dirname(os.path.abspath(__file__))
WEB = os.path.dirname(HERE)
CHROMIUM_ARGS = ["--no-sandbox", "--disable-gpu", "--disable-quic", "--no-first-run",
                 "--disable-background-networking", "--disable-component-update", "--disable-sync"]

results = []


def check(name, ok, detail=""):
    results.append((name, bool(ok)))
    print(("ok   " if ok else "FAIL ") + name + (f": {detail}" if detail else ""), flush=True)


def start_hpr(binary, cors_origin):
    env = dict(os.environ, RUST_LOG="warn", HPR_CORS_ORIGINS=cors_origin)
    p = subprocess.Popen([binary, "serve", "--addr", "127.0.0.1:0", "--web-client", "--worker-threads", "2"],
                         stderr=subprocess.PIPE, env=env)
    deadline = time.monotonic() + 30
    while time.monotonic() < deadline:
        line = p.stderr.readline().decode()
        if not line:
            raise RuntimeError("hpr serve exited before listening")
        if "listening on " in line and line.startswith("hpr:"):
            port = int(line.strip().rsplit(":", 1)[1])
            # Keep reading stderr so that the server never blocks on a full pipe.
            threading.Thread(target=lambda: [None for _ in p.stderr], daemon=True).start()
            return p, port
    raise RuntimeError("hpr serve did not start within 30 s")


class Quiet(http.server.SimpleHTTPRequestHandler):
    def log_message(self, *args):
        pass


def static_server():
    handler = functools.partial(Quiet, directory=WEB)
    httpd = http.server.ThreadingHTTPServer(("127.0.0.1", 0), handler)
    threading.Thread(target=httpd.serve_forever, daemon=True).start()
    return httpd


def fly_and_sweep(page, base, out, runs, tag):
    page.goto(base, timeout=30_000)
    page.wait_for_selector("body[data-ready=yes]", timeout=30_000)
    check(f"{tag}: examples listed", page.locator("#examples option").count() >= 2)
    page.fill("#rows", "0.25")
    page.click("#fly")
    page.wait_for_function("document.getElementById('flight-status').textContent.startsWith('done')", timeout=60_000)
    npts = page.evaluate("document.getElementById('height-line').getAttribute('points').trim().split(/\\s+/).length")
    rows = page.evaluate("JSON.parse(document.getElementById('summary').textContent).impact_time_s") / 0.25
    check(f"{tag}: flight drawn line by line", npts >= rows, f"{npts} points for about {rows:.0f} rows")
    check(f"{tag}: events marked", page.locator("#height-plot line.event").count() >= 5)
    page.screenshot(path=os.path.join(out, f"{tag}-flight.png"), full_page=True)
    if runs == 0:
        return
    page.fill("#runs", str(runs))
    page.click("#sweep")
    page.wait_for_function("document.getElementById('sweep-status').textContent.startsWith('done')", timeout=120_000)
    dots = page.locator("#landings circle").count()
    agg = json.loads(page.text_content("#aggregate"))
    check(f"{tag}: sweep scatter has every landing", dots == agg["landing"]["count"] and dots > 0.9 * runs,
          f"{dots} dots, {agg['landing']['count']} landed of {runs}")
    check(f"{tag}: three ellipses drawn", page.locator("#scatter polygon.ellipse").count() == 3)
    check(f"{tag}: progress reached the end", page.evaluate("document.getElementById('progress').value") == 1)
    check(f"{tag}: waiver verdict shown", "outside the waiver" in page.text_content("#sweep-status"))
    page.screenshot(path=os.path.join(out, f"{tag}-sweep.png"), full_page=True)
    for button, ext in [("#geojson", "geojson"), ("#kml", "kml")]:
        with page.expect_download(timeout=120_000) as d:
            page.click(button)
        path = os.path.join(out, f"{tag}-sweep.{ext}")
        d.value.save_as(path)
        text = open(path, encoding="utf-8").read()
        if ext == "geojson":
            doc = json.loads(text)
            landings = [f for f in doc["features"] if f["properties"]["kind"] == "landing"]
            check(f"{tag}: GeoJSON downloaded", doc["type"] == "FeatureCollection" and len(landings) == dots,
                  f"{len(landings)} landings")
        else:
            root = ET.fromstring(text)
            ns = "{http://www.opengis.net/kml/2.2}"
            marks = root.findall(f".//{ns}Folder[{ns}name='landings']/{ns}Placemark")
            check(f"{tag}: KML downloaded", root.tag == ns + "kml" and len(marks) == dots, f"{len(marks)} placemarks")


def render_svgs(page, binary, out):
    """The server's SVG outputs render in Chromium: each loads as an image of its size."""
    example = os.path.join(os.path.dirname(os.path.dirname(WEB)), "service", "examples", "sweeps", "club.json")
    club = json.load(open(example))
    club["runs"] = 200
    req = os.path.join(out, "club-200.json")
    json.dump(club, open(req, "w"))
    jobs = {"flight.svg": [binary, "fly", "--example", "hpr98-l", "--format", "svg"],
            "sweep.svg": [binary, "sweep", req, "--format", "svg"]}
    for name, cmd in jobs.items():
        path = os.path.join(out, name)
        with open(path, "wb") as f:
            subprocess.run(cmd, stdout=f, check=True, timeout=300)
        page.goto("file://" + os.path.abspath(path))
        size = page.evaluate("[document.documentElement.width.baseVal.value, document.documentElement.height.baseVal.value]")
        ok = page.evaluate("""() => new Promise(res => { const i = new Image(); i.onload = () => res([i.naturalWidth, i.naturalHeight]);
                                i.onerror = () => res(null); i.src = location.href; })""")
        page.screenshot(path=path + ".png", full_page=True)
        check(f"{name} renders", ok is not None and ok[0] > 0 and ok[0] == size[0], f"{ok} for {size}")


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--binary", required=True)
    ap.add_argument("--out", default="target/web-test")
    ap.add_argument("--chromium", default="/usr/bin/chromium")
    ap.add_argument("--runs", type=int, default=200)
    a = ap.parse_args()
    os.makedirs(a.out, exist_ok=True)
    static = static_server()
    origin = f"http://127.0.0.1:{static.server_address[1]}"
    hpr, port = start_hpr(a.binary, origin)
    api = f"http://127.0.0.1:{port}"
    try:
        with sync_playwright() as p:
            browser = p.chromium.launch(executable_path=a.chromium, args=CHROMIUM_ARGS)
            page = browser.new_page(viewport={"width": 1400, "height": 1000}, accept_downloads=True)
            page.set_default_timeout(60_000)
            errors = []
            page.on("pageerror", lambda e: errors.append(str(e)))
            # Across origins: the page from the static server, the API from hpr (CORS).
            fly_and_sweep(page, f"{origin}/index.html?api={api}", a.out, a.runs, "cors")
            # The page hpr serves itself at /.
            fly_and_sweep(page, f"{api}/", a.out, 0, "served")
            render_svgs(page, a.binary, a.out)
            check("no script errors in the page", not errors, "; ".join(errors))
            browser.close()
    finally:
        hpr.send_signal(signal.SIGTERM)
        try:
            hpr.wait(timeout=30)
        except subprocess.TimeoutExpired:
            hpr.kill()
        static.shutdown()
    passed = sum(1 for _, ok in results if ok)
    print(f"browser: {passed} passed, {len(results) - passed} failed", flush=True)
    return 0 if passed == len(results) else 1


if __name__ == "__main__":
    sys.exit(main())
