#!/usr/bin/env bash
# Loads `cgda replay` pages in headless Chromium and checks, from the DOM
# the page leaves, that its script ran without an error and that the frame
# at a given time shows the painted cells cgda itself computes
# (`cgda replay --state-at`). A copy of the page with a broken script must
# fail the same check, so the check is known to catch a throwing page.
#
# Usage: tools/check_replay.sh [path/to/cgda]   (default: the release cgda in CARGO_TARGET_DIR or target/)
# Installs Debian's chromium with apt-get when it is missing.
set -euo pipefail
cd "$(dirname "$0")/.."
cgda="$(realpath "${1:-${CARGO_TARGET_DIR:-target}/release/cgda}")"
if ! command -v chromium >/dev/null; then
    apt-get update -qq
    DEBIAN_FRONTEND=noninteractive apt-get install -y -qq chromium >/dev/null
fi
work="$(mktemp -d)"
trap 'rm -rf "$work"' EXIT
cd "$work"

# A paint solution, through the pipeline.
"$cgda" guide simulate -o guided.csv >/dev/null
"$cgda" primitives guided.csv --count 15 -o lib.json >/dev/null
"$cgda" demos paint -o paint >/dev/null
"$cgda" generalize paint/paint_*.csv -o paint.csv >/dev/null
"$cgda" search --task teo-paint --library lib.json --reference paint.csv -o sol.json >/dev/null

# The DOM's #state element of PAGE opened at #t=TIME.
state_of() {
    chromium --headless --no-sandbox --disable-gpu --virtual-time-budget=3000 \
        --dump-dom "file://$work/$1#t=$2" 2>/dev/null | grep -o '<div id="state"[^>]*>' || true
}
attribute() { sed -n "s/.* $1=\"\\([^\"]*\\)\".*/\\1/p" <<<"$2"; }

# Whether PAGE at TIME shows what `cgda replay --state-at TIME` says.
check() {
    local page="$1" time="$2" expected="$3" state errors frame painted
    state="$(state_of "$page" "$time")"
    errors="$(attribute data-errors "$state")"
    frame="$(attribute data-frame "$state")"
    painted="$(attribute data-painted "$state")"
    if [[ -z "$state" ]]; then
        echo "$page#t=$time: no #state element in the page"
        return 1
    fi
    if [[ "$errors" != "0" ]]; then
        echo "$page#t=$time: $errors script errors: $state"
        return 1
    fi
    if [[ -z "$frame" ]]; then
        echo "$page#t=$time: the script did not run: $state"
        return 1
    fi
    if [[ "$frame:$painted" != "$expected" ]]; then
        echo "$page#t=$time: shows frame:cells $frame:$painted, cgda says $expected"
        return 1
    fi
    echo "$page#t=$time: frame $frame, painted cells [$painted], no script error"
}

status=0
painting=0
for time in 0 5.3 12.5 100; do
    line="$("$cgda" replay --solution sol.json --library lib.json -o replay.html --state-at "$time" | tail -1)"
    frame="$(sed -n 's/.*"frame":\([0-9]*\).*/\1/p' <<<"$line")"
    cells="$(sed -n 's/.*"painted":\[\([0-9,]*\)\].*/\1/p' <<<"$line")"
    [[ -n "$cells" ]] && painting=1
    check replay.html "$time" "$frame:$cells" || status=1
done
# A solution that paints nothing would make the cell check vacuous.
if [[ "$painting" != 1 ]]; then
    echo "error: the solution paints no cell at the checked times; the check would compare nothing" >&2
    exit 1
fi

# Changing `#t=` on an open page moves it: a copy that sets the hash to
# 100 after loading at 5.3 must show the frame of 100 (the last loop's).
sed 's|</body>|<script>setTimeout(function () { window.location.hash = "t=100"; }, 200);</script></body>|' \
    replay.html >hash.html
if check hash.html 5.3 "$frame:$cells"; then
    echo "hash.html: a #t= change on the open page is followed"
else
    echo "error: the page did not follow a #t= change" >&2
    status=1
fi

# The check must catch a page whose script throws.
sed 's/const frames = data.rows.length;/const frames = data.rows.length; undefinedFunction();/' replay.html >broken.html
if cmp -s replay.html broken.html; then
    echo "error: could not break the page's script for the negative check" >&2
    exit 1
fi
if check broken.html 100 "$frame:$cells"; then
    echo "error: a page whose script throws passed the check" >&2
    status=1
else
    echo "broken.html: a throwing script is caught, as it must be"
fi
exit "$status"
