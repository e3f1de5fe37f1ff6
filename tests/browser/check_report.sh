#!/usr/bin/env bash
# check_report.sh LAKECAST SOURCE_DIR -- the demo's report in a real browser: makes a small
# demo, opens a copy of its index.html (with tests/browser/check_report.js) in headless
# Chromium and checks that every image and the movie load; then spoils one image and checks
# that the same run reports it. Exit 77 (ctest: skipped) when Debian's chromium is absent.
set -euo pipefail
LAKECAST=$1
SRC=$2
BROWSER=$(command -v chromium || command -v chromium-browser || true)
if [ -z "$BROWSER" ]; then
  echo "SKIPPED: no chromium on PATH (Debian: apt-get install chromium)"
  exit 77
fi
TMP=$(mktemp -d "${TMPDIR:-/tmp}/lakecast_browser.XXXXXX")
mkdir -p "$TMP/home"
trap 'rm -rf "$TMP"' EXIT
fail() { echo "FAIL: $*"; exit 1; }

# What the browser says about the report in folder $1 (the LAKECAST-* lines)
browse() {
  local dir=$1
  cp "$SRC/tests/browser/check_report.js" "$dir/"
  sed 's|</body>|<script src="check_report.js"></script></body>|' "$dir/index.html" >"$dir/check.html"
  grep -q 'check_report.js' "$dir/check.html" || fail "$dir/index.html has no </body>"
  # As root on a fresh machine: no sandbox (it refuses root), a private profile, home and
  # caches in $TMP, no first-run or crash-reporter prompts; never longer than 300 s (then
  # KILL 10 s after TERM), stdin closed so nothing can wait for input.
  HOME="$TMP/home" XDG_CONFIG_HOME="$TMP/home/.config" XDG_CACHE_HOME="$TMP/home/.cache" \
    timeout -k 10 300 "$BROWSER" --headless --no-sandbox --disable-gpu --disable-dev-shm-usage \
    --no-first-run --no-default-browser-check --disable-crash-reporter --disable-extensions \
    --user-data-dir="$TMP/profile" --autoplay-policy=no-user-gesture-required \
    --virtual-time-budget=30000 --dump-dom "file://$dir/check.html" </dev/null 2>"$TMP/browser.log" |
    grep -o 'LAKECAST-[A-Z]*.*' | sed 's|</pre>.*||' || true
}

"$LAKECAST" demo -q --size 320x180 --spp 1 -o "$TMP/demo_out" || fail "lakecast demo failed"
out=$(browse "$TMP/demo_out")
echo "$out"
expected=$(grep -o '<img ' "$TMP/demo_out/index.html" | wc -l)
videos=$(grep -o '<video ' "$TMP/demo_out/index.html" | wc -l)
[ "$expected" -gt 0 ] || fail "index.html has no images"
echo "$out" | grep -q "^LAKECAST-DONE $expected images $videos videos" ||
  { tail -5 "$TMP/browser.log"; fail "the browser did not report $expected images and $videos videos"; }
[ "$(echo "$out" | grep -c '^LAKECAST-OK img ')" -eq "$expected" ] || fail "not every image loaded"
[ "$(echo "$out" | grep -c '^LAKECAST-OK video ')" -eq "$videos" ] || fail "the movie did not load"
if [ -f "$TMP/demo_out/demo.mp4" ]; then
  [ "$videos" -eq 1 ] || fail "demo.mp4 exists but index.html shows $videos videos"
fi
! echo "$out" | grep -q '^LAKECAST-FAIL' || fail "the browser reported a failure"

# The check can fail: a cut image is reported
cp -r "$TMP/demo_out" "$TMP/spoilt"
first=$(grep -o '<img src="[^"]*"' "$TMP/spoilt/index.html" | head -1 | sed 's/.*src="//; s/"$//')
truncate -s 60 "$TMP/spoilt/$first"
bad=$(browse "$TMP/spoilt")
echo "$bad" | grep -q "^LAKECAST-FAIL img $first " || fail "a cut $first was not reported"
echo "OK: $expected images and $videos videos load in $(HOME="$TMP/home" timeout -k 5 30 "$BROWSER" --version </dev/null 2>/dev/null | head -1)"
