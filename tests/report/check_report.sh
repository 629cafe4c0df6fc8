#!/bin/sh
# check_report.sh: open the default study's report.html in headless Chromium and check that every <img>
# loads and that the page fetches nothing (no network, no other file), as issue 6 asks.
# usage: check_report.sh DAMPSPEC SCRATCH_DIR [CHROMIUM]   (exit 0 pass, 1 fail)
# DS_CHECK_SELFTEST=1 adds an image from an outside address to the checked copy: the check must then fail
# (registered as a WILL_FAIL test, so the check is seen to be able to fail).
# SPDX-License-Identifier: MIT
set -eu
dampspec=$1
scratch=$2
chromium=${3:-}
here=$(cd "$(dirname "$0")" && pwd)
if [ -z "$chromium" ] || ! command -v "$chromium" >/dev/null 2>&1; then
    chromium=$(command -v chromium || command -v chromium-browser || true)
fi
if [ -z "$chromium" ]; then
    echo "check_report: chromium not found (scripts/setup installs it)" >&2
    exit 1
fi
rm -rf "$scratch"
mkdir -p "$scratch"
"$dampspec" run -o "$scratch/out" --quiet
page="$scratch/out/report.html"

# Static: no address outside the page (base64 data cannot contain ':' or '/' followed by '/').
if grep -n -E 'https?://|src="/|src="\.\./|url\(' "$page" >/dev/null; then
    echo "check_report: report.html refers to something outside itself:" >&2
    grep -o -E '.{0,40}(https?://|src="/|src="\.\./|url\().{0,40}' "$page" | head -5 >&2
    exit 1
fi

# Dynamic: a copy with check.js appended, loaded with every host unresolvable.
sed 's#</body></html>##' "$page" > "$scratch/check.html"
if [ "${DS_CHECK_SELFTEST:-0}" = 1 ]; then
    printf '<img alt="outside" src="http://example.invalid/plot.png">\n' >> "$scratch/check.html"
fi
{ printf '<script>\n'; cat "$here/check.js"; printf '</script>\n</body></html>\n'; } >> "$scratch/check.html"
profile=$(mktemp -d)
"$chromium" --headless --no-sandbox --disable-gpu --disable-background-networking --disable-component-update \
    --no-first-run --disable-sync --user-data-dir="$profile" --host-resolver-rules="MAP * ~NOTFOUND" \
    --virtual-time-budget=20000 --dump-dom "file://$scratch/check.html" > "$scratch/dom.html" 2> "$scratch/chromium.log" || true
rm -rf "$profile"
line=$(grep -o 'DSCHECK images=[0-9][^<]*' "$scratch/dom.html" || true)
if [ -z "$line" ]; then
    echo "check_report: chromium did not report (see $scratch/chromium.log)" >&2
    tail -5 "$scratch/chromium.log" >&2
    exit 1
fi
echo "$line"
images=$(echo "$line" | sed -n 's/.*images=\([0-9]*\).*/\1/p')
loaded=$(echo "$line" | sed -n 's/.*loaded=\([0-9]*\).*/\1/p')
fetched=$(echo "$line" | sed -n 's/.*fetched=\([0-9]*\).*/\1/p')
pngs=$(ls "$scratch/out"/*.png | wc -l)
[ "${DS_CHECK_SELFTEST:-0}" = 1 ] && pngs=$((pngs + 1))
status=0
if [ "$images" -ne "$pngs" ]; then
    echo "check_report: the page has $images images but the folder $pngs PNG plots" >&2
    status=1
fi
if [ "$images" -lt 10 ] || [ "$loaded" -ne "$images" ]; then
    echo "check_report: $loaded of $images images loaded" >&2
    status=1
fi
if [ "$fetched" -ne 0 ]; then
    echo "check_report: the page fetched $fetched resources" >&2
    status=1
fi
if [ "$status" -eq 0 ]; then
    echo "check_report: all $images images loaded, nothing fetched"
fi
exit "$status"
