#!/usr/bin/env bash
# The report as a reviewer opens it (report issue): the front page under 300 kB,
# and, in headless Chromium, the front page and every study page load and show
# their tables (the scoreboard has a row per study; a study page its checks), no
# page is wider than a 1280-pixel window, every local link and image is there, and
# every plot draws something.
# Chromium is installed with apt-get where it is missing; where it cannot be
# installed the size check still runs and the render check says it was skipped.
set -euo pipefail
out="${1:-target/ci-report}"
index="$out/index.html"
size=$(stat -c %s "$index")
echo "front page: ${size} bytes"
if [ "$size" -ge 300000 ]; then echo "front page ${index} is ${size} bytes (limit 300 kB)"; exit 1; fi
if ! command -v chromium >/dev/null 2>&1; then
    (apt-get install -y chromium >/dev/null 2>&1 || (apt-get update >/dev/null 2>&1 && apt-get install -y chromium >/dev/null 2>&1)) || true
fi
if ! command -v chromium >/dev/null 2>&1; then
    echo "render check SKIPPED: chromium could not be installed"
    exit 0
fi
dom() { chromium --headless --no-sandbox --disable-gpu --dump-dom "file://$(realpath "$1")" 2>/dev/null; }
# the study pages the front page links to (a nested report such as paper/ is not one)
pages=$(grep -oE 'href="[^"/]+/index.html"' "$index" | sed -E 's/^href="//; s/"$//' | sort -u | sed "s|^|$out/|")
studies=$(echo "$pages" | grep -c . || true)
rows=$(dom "$index" | grep -c '<tr' || true)
echo "front page rendered: ${rows} table rows for ${studies} study pages"
if [ "$rows" -ne $((studies + 1)) ]; then echo "the scoreboard should have a header and one row per study"; exit 1; fi
for page in $pages; do
    if ! dom "$page" | grep -q '<h3>Checks</h3>'; then echo "study page ${page} did not render its checks"; exit 1; fi
done
# links and plots (no browser needed)
for page in "$index" $pages; do
    dir=$(dirname "$page")
    for ref in $(grep -oE '(href|src)="[^"#:]+"' "$page" | sed -E 's/^(href|src)="//; s/"$//' | sort -u); do
        if [ ! -e "$dir/$ref" ]; then echo "broken link in ${page}: ${ref}"; exit 1; fi
        case "$ref" in
            *.svg) if ! grep -qE '<(path|polyline|circle|rect|line)' "$dir/$ref"; then echo "empty plot ${dir}/${ref} (linked from ${page})"; exit 1; fi ;;
        esac
    done
done
# width: a copy of each page with a probe script that records how far the page is
# wider than the window (≤ 0 when it fits; a vertical scroll bar makes it negative)
for page in "$index" $pages; do
    probe="$(dirname "$page")/.width_probe.html"
    { cat "$page"; echo "<script>document.body.setAttribute('data-overflow', String(document.documentElement.scrollWidth - window.innerWidth));</script>"; } > "$probe"
    over=$(chromium --headless --no-sandbox --disable-gpu --window-size=1280,1000 --dump-dom "file://$(realpath "$probe")" 2>/dev/null | grep -oE 'data-overflow="-?[0-9]+"' | grep -oE -- '-?[0-9]+' || echo "?")
    rm -f "$probe"
    if [ "$over" = "?" ] || [ "$over" -gt 0 ]; then echo "page ${page} is ${over} px wider than a 1280 px window"; exit 1; fi
done
# screenshots of the front page and the first study page, for a reviewer's eye
shots="${RENDER_SHOTS:-target/render_check}"
mkdir -p "$shots"
first=$(echo "$pages" | head -1)
chromium --headless --no-sandbox --disable-gpu --window-size=1280,1600 --screenshot="$shots/front_page.png" "file://$(realpath "$index")" >/dev/null 2>&1 || true
chromium --headless --no-sandbox --disable-gpu --window-size=1280,1600 --screenshot="$shots/study_page.png" "file://$(realpath "$first")" >/dev/null 2>&1 || true
for png in "$shots/front_page.png" "$shots/study_page.png"; do
    if [ ! -s "$png" ]; then echo "no screenshot ${png}"; exit 1; fi
done
echo "screenshots: $shots/front_page.png, $shots/study_page.png"
echo "render check passed: front page and ${studies} study pages (links, plots, width)"
