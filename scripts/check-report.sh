#!/usr/bin/env bash
# Render a caskdrop report in headless Chromium and fail on a script error, a console error or a
# missing plot.
#
#   scripts/check-report.sh DIR        (DIR holds report.html, as written by `caskdrop report`)
#
# Checks, on the DOM Chromium renders (--dump-dom, after the page's scripts ran):
#   * the page's own check (body[data-plot-check]) says "ok": every <figure class="plot"> holds
#     an <svg> with drawn lines, and no script error was caught;
#   * at least MIN_PLOTS (default 5) plot figures and as many <svg> elements;
#   * Chromium's log (stderr, --enable-logging=stderr) has no console error or uncaught exception;
#   * with SCREENSHOT=FILE.png, also writes a screenshot of the page.
# The browser runs with no network access to anything but the local file (the page is
# self-contained) and a fresh profile.
set -euo pipefail
dir=${1:?usage: scripts/check-report.sh DIR}
page="$dir/report.html"
[ -f "$page" ] || { echo "check-report: no $page" >&2; exit 2; }
min_plots=${MIN_PLOTS:-5}
browser=""
for b in chromium chromium-browser google-chrome; do
  if command -v "$b" >/dev/null 2>&1; then browser=$b; break; fi
done
[ -n "$browser" ] || { echo "check-report: chromium not found (Debian: apt-get install chromium)" >&2; exit 3; }
profile=$(mktemp -d)
trap 'rm -rf "$profile"' EXIT
url="file://$(cd "$(dirname "$page")" && pwd)/$(basename "$page")"
flags=(--headless --no-sandbox --disable-gpu --disable-background-networking
  --disable-component-update --disable-sync --no-first-run --disable-extensions
  --user-data-dir="$profile" --enable-logging=stderr --v=0)
dom="$profile/dom.html"
log="$profile/log.txt"
timeout 120 "$browser" "${flags[@]}" --dump-dom "$url" >"$dom" 2>"$log" || {
  echo "check-report: chromium failed" >&2; tail -20 "$log" >&2; exit 1; }
fail=0
check=$(grep -o 'data-plot-check="[^"]*"' "$dom" | head -1 || true)
figs=$(grep -o '<figure class="plot"' "$dom" | wc -l)
svgs=$(grep -o '<svg' "$dom" | wc -l)
echo "check-report: $url"
echo "  page check: ${check:-none}"
echo "  plot figures: $figs, svg elements: $svgs"
case "$check" in
  'data-plot-check="ok '*) ;;
  *) echo "  FAIL: the page's own check did not pass (missing plot or script error)"; fail=1 ;;
esac
if [ "$figs" -lt "$min_plots" ] || [ "$svgs" -lt "$figs" ]; then
  echo "  FAIL: expected at least $min_plots plot figures, each with an <svg>"; fail=1
fi
if grep -E 'CONSOLE\(|Uncaught|console.error' "$log" | grep -vi 'devtools' >"$profile/errors" && [ -s "$profile/errors" ]; then
  echo "  FAIL: console errors:"; sed 's/^/    /' "$profile/errors"; fail=1
fi
if [ -n "${SCREENSHOT:-}" ]; then
  timeout 120 "$browser" "${flags[@]}" --hide-scrollbars --window-size=1200,2000 \
    --screenshot="$SCREENSHOT" "$url" >/dev/null 2>>"$log" || { echo "  FAIL: screenshot"; fail=1; }
  [ -s "$SCREENSHOT" ] && echo "  screenshot: $SCREENSHOT"
fi
if [ "$fail" -ne 0 ]; then echo "check-report: FAIL"; exit 1; fi
echo "check-report: ok"
