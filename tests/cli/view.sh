#!/usr/bin/env bash
# mobshift view: the page of a one-module run where the module moves (a 0.5 m/s move to
# a waypoint 60 m north, 30 m east, and fp1 stopped at 5 min) and of the shipped MOB
# assembling in calm water (mob-3-apart.yaml, modules 60 m apart closing at 0.2 m/s):
# one self-contained HTML file (no script src, link, http or url reference; every
# element closed), then headless Chromium at two times (#t=SECONDS): no page error (the
# page's own error trap, data-errors="0" in the dumped DOM) and no console error; in each
# screenshot the modules' reference markers (pure magenta) lie where the CSV puts the
# modules at that time, within 2 px (the page's map transform, data-map, from the DOM;
# positions from the CSV here); the two screenshots differ. Usage errors exit 2, a run
# without time column exits 1. Chromium is skipped with a message if it cannot run.
# $1 = mobshift binary, $2 = source dir, $3 = scratch dir.
set -u
bin=$1 src=$(cd "$2" && pwd) dir=$3
rm -rf "$dir"
mkdir -p "$dir"
dir=$(cd "$dir" && pwd)
fail=0
die() { echo "FAIL: $*" >&2; fail=1; }
m=$src/models/mob

"$bin" --help | grep -q '^  view ' || die "view missing from mobshift --help"
"$bin" view --help | grep -q -- '--frames' || die "view --help"
"$bin" view "$dir" > /dev/null 2>&1
[ $? -eq 2 ] || die "view without -o: not a usage error"
"$bin" view "$dir" -o "$dir/x.html" --frames 1 > /dev/null 2>&1
[ $? -eq 2 ] || die "--frames 1 accepted"
mkdir -p "$dir/bad"
printf 'x[m],t[s]\n0,1\n1,2\n' > "$dir/bad/timeseries.csv"
"$bin" view "$dir/bad" -o "$dir/x.html" 2> "$dir/err"
[ $? -eq 1 ] && grep -q 'no time column' "$dir/err" || die "no time column: $(cat "$dir/err")"
[ -e "$dir/x.html" ] && die "a failed view left x.html"

cat > "$dir/move.yaml" <<EOF
kind: scenario
name: a move and a failure
ramp: 1min
commands:
  - at: 1min
    command: move
    speed: 0.5
    waypoints:
      - {north: 60, east: 30, heading_deg: 10}
  - {at: 5min, command: fail, target: fp1, failure: stopped}
EOF
"$bin" run "$m/module.yaml" --env "$m/env-ss5.yaml" --scenario "$dir/move.yaml" --duration 10min \
  --warmup 2min --out "$dir/one" --quiet > /dev/null 2> "$dir/err" || die "run: $(cat "$dir/err")"
"$bin" view "$dir/one" -o "$dir/one.html" --model "$m/module.yaml" --env "$m/env-ss5.yaml" \
  2> "$dir/err" || die "view: $(cat "$dir/err")"
grep -q '1 module, 0 bridges, 1201 frames' "$dir/err" || die "view said: $(cat "$dir/err")"
cat > "$dir/assemble.yaml" <<EOF
kind: scenario
name: assembly
ramp: 0
commands:
  - {at: 30s, command: assemble}
EOF
"$bin" run "$m/mob-3-apart.yaml" --env "$m/env-calm.yaml" --scenario "$dir/assemble.yaml" \
  --duration 8min --warmup 1min --out "$dir/mob" --quiet > /dev/null 2> "$dir/err" ||
  die "MOB run: $(cat "$dir/err")"
"$bin" view "$dir/mob" -o "$dir/mob.html" --model "$m/mob-3-apart.yaml" --env "$m/env-calm.yaml" \
  --frames 500 2> "$dir/err" || die "MOB view: $(cat "$dir/err")"
grep -q '3 modules, 2 bridges, 481 frames' "$dir/err" || die "MOB view said: $(cat "$dir/err")"

python3 - "$dir/one.html" "$dir/mob.html" <<'EOF' || fail=1
import sys
from html.parser import HTMLParser
VOID = {"meta", "br", "img", "hr", "link", "input", "col", "wbr", "source"}
for path in sys.argv[1:]:
    text = open(path, encoding="utf-8").read()
    class Check(HTMLParser):
        def __init__(self):
            super().__init__(convert_charrefs=True)
            self.stack, self.bad = [], []
        def handle_starttag(self, tag, attrs):
            a = dict(attrs)
            if tag in ("link", "iframe", "img") or "src" in a or "href" in a:
                self.bad.append(tag)
            if tag not in VOID:
                self.stack.append(tag)
        def handle_endtag(self, tag):
            if tag in VOID:
                return
            if not self.stack or self.stack.pop() != tag:
                self.bad.append(f"</{tag}> out of order")
    p = Check()
    p.feed(text)
    p.close()
    if p.stack or p.bad or "http" in text or "url(" in text or not text.startswith("<!DOCTYPE html>"):
        sys.exit(f"FAIL: {path}: unclosed {p.stack}, external or bad {p.bad[:3]}")
    if "/*@MOBSHIFT_DATA@*/" in text:
        sys.exit(f"FAIL: {path}: the data mark left in the page")
EOF

chrome=""
for c in chromium chromium-browser google-chrome; do
  command -v "$c" > /dev/null 2>&1 && { chrome=$c; break; }
done
if [ -z "$chrome" ]; then
  echo "SKIP: chromium not found (scripts/deps.sh installs the Debian package chromium)"
  [ $fail -eq 0 ] && echo "view: ok"
  exit $fail
fi
flags=(--headless --no-sandbox --disable-gpu --hide-scrollbars --user-data-dir="$dir/profile"
       --window-size=940,700 --enable-logging=stderr --v=0)

# Dumps the DOM and takes a screenshot of page $1 at time $2 into $3.dom and $3.png.
shoot() {
  timeout 60 "$chrome" "${flags[@]}" --dump-dom "file://$1#t=$2" > "$3.dom" 2> "$3.log"
  timeout 60 "$chrome" "${flags[@]}" --screenshot="$3.png" "file://$1#t=$2" > /dev/null 2>> "$3.log"
}
shoot "$dir/one.html" 150 "$dir/one_a"
if ! [ -s "$dir/one_a.dom" ]; then
  echo "SKIP: $chrome cannot run here: $(tail -2 "$dir/one_a.log")"
  [ $fail -eq 0 ] && echo "view: ok"
  exit $fail
fi
shoot "$dir/one.html" 580 "$dir/one_b"
shoot "$dir/mob.html" 60 "$dir/mob_a"
shoot "$dir/mob.html" 470 "$dir/mob_b"

python3 - "$dir" <<'EOF' || fail=1
import csv, json, re, struct, sys, zlib
d = sys.argv[1]
errors = []

def png_pixels(path):
    """RGB rows of a PNG (8-bit RGB or RGBA, not interlaced): the filters undone (PNG
    specification, section 9.2)."""
    data = open(path, "rb").read()
    assert data[:8] == b"\x89PNG\r\n\x1a\n", "not a PNG"
    pos, idat, head = 8, b"", None
    while pos < len(data):
        n, kind = struct.unpack(">I4s", data[pos:pos + 8])
        body = data[pos + 8:pos + 8 + n]
        if kind == b"IHDR":
            head = struct.unpack(">IIBBBBB", body)
        elif kind == b"IDAT":
            idat += body
        pos += 12 + n
    w, h, depth, ctype, _, _, interlace = head
    assert depth == 8 and ctype in (2, 6) and interlace == 0, f"PNG type {head}"
    bpp = 3 if ctype == 2 else 4
    raw, stride = zlib.decompress(idat), w * bpp
    prev, rows = bytearray(stride), []
    for y in range(h):
        f = raw[y * (stride + 1)]
        row = bytearray(raw[y * (stride + 1) + 1:(y + 1) * (stride + 1)])
        if f == 1:
            for i in range(bpp, stride):
                row[i] = (row[i] + row[i - bpp]) & 255
        elif f == 2:
            row = bytearray((a + b) & 255 for a, b in zip(row, prev))
        elif f == 3:
            for i in range(stride):
                row[i] = (row[i] + ((row[i - bpp] if i >= bpp else 0) + prev[i]) // 2) & 255
        elif f == 4:
            for i in range(stride):
                a = row[i - bpp] if i >= bpp else 0
                b, c = prev[i], prev[i - bpp] if i >= bpp else 0
                p = a + b - c
                pa, pb, pc = abs(p - a), abs(p - b), abs(p - c)
                row[i] = (row[i] + (a if pa <= pb and pa <= pc else b if pb <= pc else c)) & 255
        rows.append(bytes(row))
        prev = row
    return w, h, bpp, rows

def magenta(w, h, bpp, rows, x0, y0, x1, y1):
    """The pure magenta pixels (the reference markers) inside the box."""
    out = []
    for y in range(max(0, y0), min(h, y1)):
        r = rows[y]
        start = r.find(b"\xff\x00\xff")
        while start >= 0:
            if start % bpp == 0 and x0 <= start // bpp < x1:
                out.append((start // bpp, y))
            start = r.find(b"\xff\x00\xff", start + 1)
    return out

def dom_data(path):
    text = open(path, encoding="utf-8").read()
    body = re.search(r"<body([^>]*)>", text).group(1)
    attrs = dict(re.findall(r'data-(\w+)="([^"]*)"', body))
    trap = re.search(r'<pre id="errors">(.*?)</pre>', text, re.S).group(1)
    return attrs, trap

def poses(csvpath, t):
    rows = list(csv.DictReader(open(csvpath)))
    for r in rows:
        if abs(float(r["t[s]"]) - t) < 1e-6:
            return float(r["x[m]"]), float(r["y[m]"])
    raise AssertionError(f"{csvpath}: no row at t = {t}")

def check(name, csvs, shots):
    pictures = []
    for shot in shots:
        attrs, trap = dom_data(f"{d}/{shot}.dom")
        if attrs.get("errors") != "0" or trap.strip():
            errors.append(f"{shot}: page errors {attrs.get('errors')}: {trap.strip()[:200]}")
            continue
        log = open(f"{d}/{shot}.log", encoding="utf-8", errors="replace").read()
        bad = [l for l in log.splitlines() if "CONSOLE" in l and ("rror" in l or "Uncaught" in l)]
        if bad:
            errors.append(f"{shot}: console: {bad[:2]}")
        left, top, s, ox, oy = json.loads(attrs["map"].replace("&quot;", '"'))
        t = float(attrs["time"])
        w, h, bpp, rows = png_pixels(f"{d}/{shot}.png")
        pictures.append(b"".join(rows))
        for k, c in enumerate(csvs):
            north, east = poses(c, t)
            ex, ey = left + ox + s * east, top + oy - s * north
            px = magenta(w, h, bpp, rows, int(ex) - 12, int(ey) - 12, int(ex) + 13, int(ey) + 13)
            if len(px) < 20:
                errors.append(f"{shot}: module {k} marker not found near ({ex:.1f}, {ey:.1f})")
                continue
            cx = sum(p[0] for p in px) / len(px) + 0.5
            cy = sum(p[1] for p in px) / len(px) + 0.5
            if abs(cx - ex) > 2 or abs(cy - ey) > 2:
                errors.append(f"{shot}: module {k} drawn at ({cx:.1f}, {cy:.1f}), "
                              f"the CSV says ({ex:.1f}, {ey:.1f})")
            else:
                print(f"{shot}: t = {t:g} s module {k}: CSV ({ex:.1f}, {ey:.1f}) px, "
                      f"drawn ({cx:.1f}, {cy:.1f})")
    if len(pictures) == 2 and pictures[0] == pictures[1]:
        errors.append(f"{name}: the two screenshots are the same")

check("one module", [f"{d}/one/timeseries.csv"], ["one_a", "one_b"])
check("MOB", [f"{d}/mob/module_m{k}.csv" for k in (1, 2, 3)], ["mob_a", "mob_b"])
for e in errors:
    print("FAIL:", e, file=sys.stderr)
sys.exit(1 if errors else 0)
EOF

[ $fail -eq 0 ] && echo "view: ok"
exit $fail
