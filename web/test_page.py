"""The editor's web page in a real headless browser (Debian's Chromium driven by Playwright; WebGL2 on the
SwiftShader software renderer). Run by `web/test.sh` after `web/build.sh`:

    python3 web/test_page.py DIST RATBEZ_CLI [DRAG_EVENT_MS_BINARY]

- opens the page on the default document, waits for the first frame, takes a screenshot;
- drags the degree-4 example's inner control point with the mouse and checks that the weights the page
  shows after the release are the library's `fair_segment` result for the moved polygon (the `ratbez fair`
  command line run on that polygon, outside the browser);
- loads a document by `?doc=` (a surface asset: the 3-D view opens and draws it, checked in the pixels) and
  by dropping a file on the page, then saves it (a download) and reads the download back;
- measures the first frame, the drag's re-fairs and `window.ratbezBench` (the native bench's drag-event
  workload) with `performance.now()`, and, given the native build of the same timing
  (`crates/ratbez-editor/examples/drag_event_ms.rs`), runs it right after the page's runs for the ratio.

Screenshots and `timings.json` are written to target/web-test/. No timing is asserted.
"""

import functools
import http.server
import json
import os
import struct
import subprocess
import sys
import tempfile
import threading
import zlib

from playwright.sync_api import sync_playwright

CHROMIUM = "/usr/bin/chromium"
# The drag-event comparison: runs of this many events, this many runs (in the page and natively).
EVENTS, RUNS = 400, 20
ARGS = [
    "--no-sandbox",
    "--enable-unsafe-swiftshader",
    "--use-angle=swiftshader",
    "--ignore-gpu-blocklist",
    "--disable-background-networking",
    "--disable-component-update",
    "--disable-sync",
    "--no-first-run",
    "--disable-quic",
]


class Handler(http.server.SimpleHTTPRequestHandler):
    """Static files, cross-origin isolated (performance.now() at 5 µs instead of 100 µs)."""

    def end_headers(self):
        self.send_header("Cross-Origin-Opener-Policy", "same-origin")
        self.send_header("Cross-Origin-Embedder-Policy", "require-corp")
        self.send_header("Cache-Control", "no-store")
        super().end_headers()

    def log_message(self, *args):
        pass


Handler.extensions_map[".wasm"] = "application/wasm"
Handler.extensions_map[".js"] = "text/javascript"


def serve(dist):
    server = http.server.ThreadingHTTPServer(("127.0.0.1", 0), functools.partial(Handler, directory=dist))
    threading.Thread(target=server.serve_forever, daemon=True).start()
    return server, f"http://127.0.0.1:{server.server_address[1]}"


def png_pixels(data):
    """(width, height, rows of (r, g, b)) of an 8-bit RGB or RGBA, non-interlaced PNG (what Chromium writes)."""
    assert data[:8] == b"\x89PNG\r\n\x1a\n", "not a PNG"
    pos, idat, width = 8, b"", None
    while pos < len(data):
        (length,) = struct.unpack(">I", data[pos : pos + 4])
        kind, body = data[pos + 4 : pos + 8], data[pos + 8 : pos + 8 + length]
        if kind == b"IHDR":
            width, height, depth, colour, _, _, interlace = struct.unpack(">IIBBBBB", body)
            assert depth == 8 and colour in (2, 6) and interlace == 0, (depth, colour, interlace)
            bpp = 3 if colour == 2 else 4
        elif kind == b"IDAT":
            idat += body
        pos += 12 + length
    raw, stride, rows, prev = zlib.decompress(idat), width * bpp, [], bytearray(width * bpp)
    for y in range(height):
        f, line = raw[y * (stride + 1)], bytearray(raw[y * (stride + 1) + 1 : (y + 1) * (stride + 1)])
        for i in range(stride):
            a = line[i - bpp] if i >= bpp else 0
            b, c = prev[i], prev[i - bpp] if i >= bpp else 0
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
        rows.append([tuple(line[x * bpp : x * bpp + 3]) for x in range(width)])
        prev = line
    return width, height, rows


def state(page):
    text = page.evaluate("window.ratbezState || null")
    return json.loads(text) if text else None


def wait_state(page, predicate, what, timeout=60):
    """The first published state that satisfies `predicate` (polled once per animation frame)."""
    page.wait_for_function("() => !!window.ratbezState", timeout=timeout * 1000)
    deadline = page.evaluate("performance.now()") + timeout * 1000
    while True:
        s = state(page)
        if s is not None and predicate(s):
            return s
        if page.evaluate("performance.now()") > deadline:
            raise AssertionError(f"timed out waiting for {what}; last state: {json.dumps(s)[:2000]}")
        page.wait_for_timeout(50)


def fair_with_cli(cli, curve, segment):
    """The weights `ratbez fair` gives the segment's polygon from unit weights (the library, outside the page)."""
    doc = {
        "ratbez": 1,
        "curves": [
            {
                "name": "probe",
                "closed": False,
                "segments": [{"points": segment["points"], "weights": [1.0] * len(segment["points"])}],
                "fairing": curve["fairing"],
            }
        ],
    }
    with tempfile.TemporaryDirectory() as d:
        src, out = os.path.join(d, "in.json"), os.path.join(d, "out.json")
        with open(src, "w") as f:
            json.dump(doc, f)
        subprocess.run([cli, "fair", "--quiet", src, "-o", out], check=True, capture_output=True)
        with open(out) as f:
            return json.load(f)["curves"][0]["segments"][0]["weights"]


def drag_and_check(page, cli, timings):
    s = wait_state(page, lambda s: s["curves"] and s["curves"][0]["segments"][0]["screen"], "the first frame")
    before = s["curves"][0]["segments"][0]
    x, y = before["screen"][2]
    count = s["lastRefair"]["count"]
    page.mouse.move(x, y)
    page.mouse.down()
    for k in range(1, 21):
        page.mouse.move(x + 0.5 * k, y - 2.0 * k)
        page.wait_for_timeout(20)
    page.mouse.up()
    # The release re-fairs with the full budget: the last re-fair is a converged one after the drag.
    s = wait_state(
        page,
        lambda s: s["lastRefair"]["count"] > count + 1 and s["lastRefair"]["ok"] and s["dirty"],
        "the re-fair after the drag",
    )
    after = s["curves"][0]["segments"][0]
    moved = [abs(a - b) for p, q in zip(after["points"], before["points"]) for a, b in zip(p, q)]
    assert max(moved) > 1e-3, f"the point did not move: {after['points']} vs {before['points']}"
    expected = fair_with_cli(cli, s["curves"][0], after)
    got = after["weights"]
    # Weights up to one common factor (a rational segment is unchanged by it).
    got = [w / got[0] for w in got]
    expected = [w / expected[0] for w in expected]
    for a, b in zip(got, expected):
        assert abs(a - b) <= 1e-7 * max(1.0, abs(b)), f"page {got} vs ratbez fair {expected}"
    assert max(abs(w - 1.0) for w in got) > 1e-6, "the fair weights are not all one for this polygon"
    timings["drag_refairs"] = len(s["refairMs"]) - count
    drag = s["refairMs"][count:]
    timings["drag_refair_ms_median"] = sorted(drag)[len(drag) // 2]
    timings["drag_refair_ms_max"] = max(drag)
    print(f"drag: {len(drag)} re-fairs, weights {got} equal `ratbez fair`'s", file=sys.stderr)


def open_surface_by_url(browser, base, out):
    page = browser.new_page(viewport={"width": 1280, "height": 800})
    page.goto(f"{base}/?probe=1&doc=assets/fig20-biquintic-2x2.json")
    s = wait_state(page, lambda s: s["surfaceView"]["triangles"] > 0, "the 3-D view of the surface")
    assert s["mode"] == "surfaces" and s["surfaces"] == 1, s
    assert "fig20-biquintic-2x2.json" in s["title"], s["title"]
    assert s["surfaceView"]["gpu"], "the surfaces are drawn with wgpu (WebGL2)"
    page.wait_for_timeout(500)
    shot = page.screenshot(path=os.path.join(out, "surface.png"))
    width, height, rows = png_pixels(shot)
    # The 3-D view (left of the side panel): the shaded, colour-mapped patches fill part of it.
    colours = {rows[y][x] for y in range(100, height - 100, 4) for x in range(100, width - 400, 4)}
    assert len(colours) > 200, f"the 3-D view shows {len(colours)} colours: not a shaded surface"
    page.close()


def drop_and_save(browser, base, out):
    page = browser.new_page(viewport={"width": 1280, "height": 800}, accept_downloads=True)
    page.goto(f"{base}/?probe=1")
    wait_state(page, lambda s: s["curves"], "the first frame")
    with open(os.path.join(os.path.dirname(__file__), "..", "assets", "fig15-closed-5-4-4-5.json")) as f:
        text = f.read()
    page.evaluate(
        """(text) => {
            const dt = new DataTransfer();
            dt.items.add(new File([text], "fig15-closed-5-4-4-5.json", { type: "application/json" }));
            const canvas = document.getElementById("ratbez");
            for (const kind of ["dragenter", "dragover", "drop"]) {
                canvas.dispatchEvent(new DragEvent(kind, { dataTransfer: dt, bubbles: true, cancelable: true }));
            }
        }""",
        text,
    )
    s = wait_state(page, lambda s: "fig15" in s["title"], "the dropped document")
    want = json.loads(text)
    assert [len(c["segments"]) for c in s["curves"]] == [len(c["segments"]) for c in want["curves"]]
    assert s["curves"][0]["segments"][0]["points"] == want["curves"][0]["segments"][0]["points"]
    page.screenshot(path=os.path.join(out, "dropped.png"))
    # Save (Ctrl+S: the document has a name now) is a download of that name, the document as JSON.
    page.mouse.click(300, 400)
    with page.expect_download(timeout=30000) as d:
        page.keyboard.press("Control+S")
    download = d.value
    assert download.suggested_filename == "fig15-closed-5-4-4-5.json", download.suggested_filename
    saved = json.loads(open(download.path()).read())
    assert saved["ratbez"] == 1 and len(saved["curves"]) == len(want["curves"]), saved
    for c, w in zip(saved["curves"], want["curves"]):
        for a, b in zip(c["segments"], w["segments"]):
            assert a["points"] == b["points"], "the saved document has the dropped one's points"
    page.close()


def bad_inputs(browser, base):
    """A missing `?doc=`, a malformed and an unreadable dropped file: a visible error, the document unchanged."""
    page = browser.new_page(viewport={"width": 1280, "height": 800})
    page.goto(f"{base}/?probe=1&doc=assets/no-such-document.json")
    s = wait_state(page, lambda s: s["curves"], "the first frame")
    assert s["status"]["level"] == "error" and "HTTP 404" in s["status"]["text"], s["status"]
    assert "default document" in s["title"] and len(s["curves"]) == 2, s["title"]
    before = [c["segments"] for c in s["curves"]]
    page.evaluate(
        """() => {
            const dt = new DataTransfer();
            dt.items.add(new File(['{"ratbez": 1, "curves": [{"name": "x", "segments": [{"points": [[0, 0]], "weights": [-1]}]}]}'],
                                  "broken.json", { type: "application/json" }));
            document.getElementById("ratbez").dispatchEvent(new DragEvent("drop", { dataTransfer: dt, bubbles: true, cancelable: true }));
        }"""
    )
    s = wait_state(page, lambda s: "broken.json" in s["status"]["text"], "the refusal of the broken file")
    assert s["status"]["level"] == "error" and "not opened" in s["status"]["text"], s["status"]
    assert [c["segments"] for c in s["curves"]] == before and "default document" in s["title"]
    # A file the browser fails to read (its read rejected): refused with the browser's reason.
    page.evaluate(
        """() => {
            File.prototype.arrayBuffer = () => Promise.reject(new Error("the disk went away"));
            const dt = new DataTransfer();
            dt.items.add(new File(["{}"], "unreadable.json"));
            document.getElementById("ratbez").dispatchEvent(new DragEvent("drop", { dataTransfer: dt, bubbles: true, cancelable: true }));
        }"""
    )
    s = wait_state(page, lambda s: "unreadable.json" in s["status"]["text"], "the refusal of the unreadable file")
    assert s["status"]["level"] == "error" and "the disk went away" in s["status"]["text"], s["status"]
    assert [c["segments"] for c in s["curves"]] == before and "default document" in s["title"]
    page.close()


def main():
    dist, cli = sys.argv[1], sys.argv[2]
    native = sys.argv[3] if len(sys.argv) > 3 else None
    out = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "target", "web-test")
    os.makedirs(out, exist_ok=True)
    server, base = serve(dist)
    timings = {"wasm_bytes": os.path.getsize(os.path.join(dist, "ratbez_bg.wasm"))}
    with sync_playwright() as p:
        browser = p.chromium.launch(executable_path=CHROMIUM, headless=True, args=ARGS)
        page = browser.new_page(viewport={"width": 1280, "height": 800})
        errors = []
        page.on("pageerror", lambda e: errors.append(str(e)))
        page.goto(f"{base}/?probe=1")
        s = wait_state(page, lambda s: s["curves"], "the first frame")
        timings["first_frame_ms"] = s["firstFrameMs"]
        assert s["mode"] == "curves" and len(s["curves"]) == 2, s
        page.wait_for_timeout(300)
        page.screenshot(path=os.path.join(out, "default.png"))
        drag_and_check(page, cli, timings)
        page.screenshot(path=os.path.join(out, "dragged.png"))
        # Twenty runs of 400 events: V8 runs the wasm on its baseline compiler first and moves the hot
        # functions to its optimising one during the first few runs; the best run is the optimised code.
        runs = [page.evaluate(f"ratbezBench({EVENTS})") for _ in range(RUNS)]
        timings["bench_drag_event_ms_runs"] = runs
        timings["bench_drag_event_ms_first_run"] = runs[0]
        timings["bench_drag_event_ms"] = min(runs)
        if native:
            # The same workload compiled natively, timed the same way, right after the page's runs.
            out_native = subprocess.run([native, str(EVENTS), str(RUNS)], check=True, capture_output=True, text=True)
            timings["native_drag_event_ms"] = json.loads(out_native.stdout)["best"]
            timings["page_over_native"] = timings["bench_drag_event_ms"] / timings["native_drag_event_ms"]
        assert not errors, errors
        page.close()
        open_surface_by_url(browser, base, out)
        drop_and_save(browser, base, out)
        bad_inputs(browser, base)
        browser.close()
    server.shutdown()
    with open(os.path.join(out, "timings.json"), "w") as f:
        json.dump(timings, f, indent=2)
    print(json.dumps(timings, indent=2))


if __name__ == "__main__":
    main()
