#!/usr/bin/env bash
# The web page in a real headless browser: build it (web/build.sh), then web/test_page.py with Debian's
# Chromium (/usr/bin/chromium) and Playwright from PyPI (never `playwright install`: it downloads).
# Screenshots and timings land in target/web-test/.
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
cd "$root"
[ -x /usr/bin/chromium ] || { echo "web/test.sh: /usr/bin/chromium is missing (apt-get install chromium)" >&2; exit 1; }
python3 -c "import playwright" 2>/dev/null || { echo "web/test.sh: python3 -m pip install playwright" >&2; exit 1; }
web/build.sh target/web
cargo build -q --bin ratbez
# The drag-event workload compiled natively (release), for the page's figure to be compared with.
cargo build -q --release -p ratbez-editor --example drag_event_ms
python3 web/test_page.py target/web target/debug/ratbez target/release/examples/drag_event_ms
