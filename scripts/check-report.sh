#!/usr/bin/env bash
# Render a caskdrop report in headless Chromium and fail on a script error, a console error or a
# missing plot.
#
#   scripts/check-report.sh DIR        (DIR holds report.html, as written by `caskdrop report`)
#
# Checks, on the DOM Chromium renders (--dump-dom, after the page's scripts ran, in a
# 1280 x 1000 window):
#   * the page's own check (body[data-plot-check]) says "ok": every <figure class="plot"> holds
#     an <svg> with drawn lines, every data line of every plot lies inside its axes frame
#     (rect.plot-area), and no script error was caught;
#   * at least MIN_PLOTS (default 5) plot figures and as many <svg> elements;
#   * a table of contents (nav#toc), and no more than a screenful before it
#     (body[data-layout-check]: its top within the window's height);
#   * Chromium's log (stderr, --enable-logging=stderr) has no console error or uncaught exception;
#   * print media expands every collapsed section: the page printed to PDF (--print-to-pdf)
#     holds the first line of every <details> block's content (needs pdftotext and python3:
#     Debian's poppler-utils; skipped with a warning without them);
#   * with SCREENSHOT=FILE.png, also writes a screenshot of the page's first screen.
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
timeout 120 "$browser" "${flags[@]}" --window-size=1280,1000 --dump-dom "$url" >"$dom" 2>"$log" || {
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
layout=$(grep -o 'data-layout-check="[^"]*"' "$dom" | head -1 || true)
echo "  layout: ${layout:-none}"
if ! grep -q '<nav id="toc"' "$dom"; then
  echo "  FAIL: no table of contents (nav#toc)"; fail=1
fi
toc_top=$(echo "$layout" | sed -n 's/.*toc-top=\(-\{0,1\}[0-9]*\).*/\1/p')
viewport=$(echo "$layout" | sed -n 's/.*viewport=\([0-9]*\).*/\1/p')
if [ -z "$toc_top" ] || [ -z "$viewport" ] || [ "$toc_top" -lt 0 ] || [ "$toc_top" -gt "$viewport" ]; then
  echo "  FAIL: more than a screenful before the table of contents (top ${toc_top:-?} px, window ${viewport:-?} px)"; fail=1
fi
if grep -E 'CONSOLE\(|Uncaught|console.error' "$log" | grep -vi 'devtools' >"$profile/errors" && [ -s "$profile/errors" ]; then
  echo "  FAIL: console errors:"; sed 's/^/    /' "$profile/errors"; fail=1
fi
# print media: every collapsed section in the PDF
if command -v pdftotext >/dev/null 2>&1 && command -v python3 >/dev/null 2>&1; then
  pdf="$profile/page.pdf"
  timeout 180 "$browser" "${flags[@]}" --no-pdf-header-footer --print-to-pdf="$pdf" "$url" >/dev/null 2>>"$log" || true
  if [ -s "$pdf" ]; then
    pdftotext -layout "$pdf" "$profile/page.txt"
    missing=$(python3 - "$dom" "$profile/page.txt" <<'PY'
import html.parser, re, sys
class P(html.parser.HTMLParser):
    def __init__(self):
        super().__init__(); self.depth = 0; self.in_summary = False; self.skip = 0; self.cur = None; self.found = []
    def handle_starttag(self, tag, attrs):
        if tag == "details":
            self.depth += 1
            if self.depth == 1: self.cur = ""
        elif tag == "summary": self.in_summary = True
        elif tag in ("caption", "th"): self.skip += 1
    def handle_endtag(self, tag):
        if tag == "summary": self.in_summary = False
        elif tag in ("caption", "th"): self.skip -= 1
        elif tag == "details":
            if self.depth == 1 and self.cur is not None: self.found.append(self.cur)
            self.depth -= 1
    def handle_data(self, d):
        if self.depth >= 1 and not self.in_summary and not self.skip and self.cur is not None and len(self.cur.split()) < 40:
            self.cur += " " + d
p = P(); p.feed(open(sys.argv[1], encoding="utf-8").read())
text = re.sub(r"\s+", " ", open(sys.argv[2], encoding="utf-8", errors="replace").read())
bad = 0
for f in p.found:
    words = f.split()[:6]
    if not words: continue
    probe = " ".join(words)
    if probe not in text:
        print(probe); bad += 1
print(f"{len(p.found)} collapsed sections, {bad} not in the printed page", file=sys.stderr) if bad else None
PY
)
    echo "  print: $(python3 -c 'print()' >/dev/null; echo "${missing:+missing: }${missing:-every collapsed section printed}" | tr '\n' ';')"
    if [ -n "$missing" ]; then echo "  FAIL: print media does not expand every section"; fail=1; fi
  else
    echo "  FAIL: print to PDF failed"; fail=1
  fi
else
  echo "  warning: pdftotext or python3 missing (Debian: poppler-utils): print check skipped"
fi
if [ -n "${SCREENSHOT:-}" ]; then
  timeout 120 "$browser" "${flags[@]}" --hide-scrollbars --window-size=1280,${SCREENSHOT_HEIGHT:-1000} \
    --screenshot="$SCREENSHOT" "$url" >/dev/null 2>>"$log" || { echo "  FAIL: screenshot"; fail=1; }
  [ -s "$SCREENSHOT" ] && echo "  screenshot: $SCREENSHOT"
fi
if [ "$fail" -ne 0 ]; then echo "check-report: FAIL"; exit 1; fi
echo "check-report: ok"
