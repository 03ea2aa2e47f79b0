#!/usr/bin/env bash
# mobshift report: the small plan (models/plans/small.yaml, 20 cases, every one
# recorded) into a store, its report: well-formed HTML (python3 html.parser, every
# element closed in order), one table per environment variant (5) with every design in
# the header and every stored metric as a row "name [unit]", the best cells marked, 41
# inline <svg> plots (a footprint and an error series per recorded case, and the
# designs' DP capability polar; for the MOB plan, none: a MOB design is noted), nothing
# external (no script, link, src or http reference); a missing gnuplot and one that
# hangs (killed with its process group at --timeout) are clear errors leaving no file;
# usage errors exit 2. Then headless Chromium: the rendered DOM holds the tables and the
# plots, and a 1200 x 2000 screenshot is a PNG of that size that is not one colour
# (decoded here with zlib). Chromium is skipped with a message if it cannot run.
# $1 = mobshift binary, $2 = source dir, $3 = scratch dir.
set -u
bin=$1 src=$(cd "$2" && pwd) dir=$3
rm -rf "$dir"
mkdir -p "$dir"
dir=$(cd "$dir" && pwd)
fail=0
die() { echo "FAIL: $*" >&2; fail=1; }

"$bin" --help | grep -q '^  report ' || die "report missing from mobshift --help"
"$bin" report --help | grep -q -- '--max-cases' || die "report --help"
"$bin" report "$dir/none.db" > /dev/null 2>&1
[ $? -eq 2 ] || die "report without -o: not a usage error"
"$bin" report "$dir/none.db" -o "$dir/x.html" --bogus > /dev/null 2>&1
[ $? -eq 2 ] || die "unknown option: not a usage error"
"$bin" report "$dir/none.db" -o "$dir/x.html" --max-cases -1 > /dev/null 2>&1
[ $? -eq 2 ] || die "--max-cases -1 accepted"
"$bin" report "$dir/none.db" -o "$dir/x.html" 2> "$dir/err"
[ $? -eq 1 ] && grep -q 'no such store' "$dir/err" || die "missing store: $(cat "$dir/err")"
[ -e "$dir/x.html" ] && die "a missing store left $dir/x.html"

"$bin" plan run "$src/models/plans/small.yaml" --db "$dir/small.db" -j 2 2> "$dir/plan_err" ||
  die "plan run: $(cat "$dir/plan_err")"

# --- the report
"$bin" report "$dir/small.db" -o "$dir/report.html" 2> "$dir/err"
rc=$?
[ $rc -eq 0 ] || die "report: exit $rc: $(cat "$dir/err")"
grep -q 'plan small: 20 cases (20 done, 0 failed), 2 designs, 5 tables, 41 plots' "$dir/err" ||
  die "summary line: $(cat "$dir/err")"
ls "$dir"/report.html.part > /dev/null 2>&1 && die "a .part left beside the report"

python3 - "$dir/report.html" "$dir/small.db" <<'EOF' || fail=1
import sqlite3, sys
from html.parser import HTMLParser

path, db = sys.argv[1], sys.argv[2]
text = open(path, encoding="utf-8").read()
VOID = {"meta", "br", "img", "hr", "link", "input", "col", "wbr", "source"}
errors = []


class Inner(HTMLParser):
    """What a view page (an iframe's srcdoc) loads from elsewhere: nothing allowed."""

    def __init__(self):
        super().__init__(convert_charrefs=True)
        self.external = []

    def handle_starttag(self, tag, attrs):
        a = dict(attrs)
        if tag in ("link", "iframe", "img") or "src" in a:
            self.external.append(tag)
        for k, v in attrs:
            if k.endswith("href") and v and not v.startswith("#"):
                self.external.append(f"{tag} {k}={v}")

class Check(HTMLParser):
    def __init__(self):
        super().__init__(convert_charrefs=True)
        self.stack, self.svg, self.tables, self.heads, self.rows = [], 0, 0, [], []
        self.cell, self.in_th, self.in_thead, self.best = None, False, False, 0
        self.external = []

    def handle_starttag(self, tag, attrs):
        a = dict(attrs)
        if tag == "iframe" and "srcdoc" in a and "src" not in a:
            # a recorded case's view: its page inline; inside it an inline script is
            # allowed, nothing that loads from elsewhere
            self.views = getattr(self, "views", 0) + 1
            inner = Inner()
            inner.feed(a["srcdoc"])
            self.external += [f"view: {x}" for x in inner.external]
        elif tag in ("script", "link", "iframe", "img") or "src" in a:
            self.external.append(tag)
        for k, v in attrs:
            if k.endswith("href") and v and not v.startswith("#"):
                self.external.append(f"{tag} {k}={v}")
        if tag == "svg" and self.stack and self.stack[-1] != "svg":
            self.svg += 1
        if tag == "table" and a.get("class") == "moe":
            self.tables += 1
            self.heads.append([])
            self.rows.append([])
        if tag == "thead":
            self.in_thead = True
        if tag == "th":
            self.in_th, self.cell = True, ""
        if tag == "td" and a.get("class") == "best":
            self.best += 1
        if tag not in VOID:
            self.stack.append(tag)

    def handle_startendtag(self, tag, attrs):
        if tag == "svg":
            self.svg += 1  # an empty svg: counted, nothing pushed

    def handle_endtag(self, tag):
        if tag in VOID:
            return
        if not self.stack or self.stack[-1] != tag:
            errors.append(f"</{tag}> closes <{self.stack[-1] if self.stack else None}>")
            return
        self.stack.pop()
        if tag == "thead":
            self.in_thead = False
        if tag == "th" and self.tables and self.stack and "table" in self.stack:
            (self.heads if self.in_thead else self.rows)[-1].append(self.cell.strip())
            self.in_th = False

    def handle_data(self, data):
        if self.in_th and self.cell is not None:
            self.cell += data

p = Check()
p.feed(text)
p.close()
if p.stack:
    errors.append(f"unclosed: {p.stack}")
if not text.startswith("<!DOCTYPE html>"):
    errors.append("no doctype")
if p.external:
    errors.append(f"external references: {p.external[:5]}")
if getattr(p, "views", 0) != 20:
    errors.append(f"{getattr(p, 'views', 0)} case views, expected 20 (one per plotted case)")
if p.tables != 5:
    errors.append(f"{p.tables} moe tables, expected 5")
if p.svg != 41:
    errors.append(f"{p.svg} svg plots, expected 41")
if p.best < 5:
    errors.append(f"only {p.best} best cells marked")
con = sqlite3.connect(db)
designs = [r[0] for r in con.execute("SELECT name FROM designs ORDER BY rowid")]
metrics = [f"{n} [{u or '-'}]" for n, u in con.execute(
    "SELECT DISTINCT name, unit FROM metrics ORDER BY name")]
if len(metrics) < 15:
    errors.append(f"only {len(metrics)} metrics in the store")
for i, (head, rows) in enumerate(zip(p.heads, p.rows)):
    if head[0] != "measure [unit]":
        errors.append(f"table {i}: first header {head[0]!r}")
    for d, h in zip(designs, head[1:]):
        if not h.startswith(d + " ("):
            errors.append(f"table {i}: design header {h!r}, expected {d}")
    if len(head) != 1 + len(designs):
        errors.append(f"table {i}: {len(head) - 1} design columns")
    missing = [m for m in metrics if m not in rows]
    if missing:
        errors.append(f"table {i}: rows missing {missing[:3]}")
for e in errors:
    print("FAIL:", e, file=sys.stderr)
sys.exit(1 if errors else 0)
EOF

# --- a MOB case (3 modules, 2 min): its modules' and bridges' rows, a bridge plot
cat > "$dir/mob.yaml" <<EOF
kind: plan
name: mob_small
seed: 7
duration: 2min
dt: 0.5
replications: 1
record_every: 5s
criteria:
  warmup: 30s
designs:
  - name: mob3
    file: $src/models/mob/mob-3.yaml
    record: true
environments:
  - name: ss5
    file: $src/models/mob/env-ss5.yaml
EOF
"$bin" plan run "$dir/mob.yaml" --db "$dir/mob.db" -j 1 2> "$dir/err" || die "MOB plan: $(cat "$dir/err")"
"$bin" report "$dir/mob.db" -o "$dir/mob.html" 2> "$dir/err" || die "MOB report: $(cat "$dir/err")"
for row in 'bridge_2.rel_vertical_max \[m\]' 'mob.air_ops_uptime \[-\]' 'm3.rel_error_max \[m\]'; do
  grep -q "<th scope=\"row\"[^>]*>$row</th>" "$dir/mob.html" || die "MOB report: no row $row"
done
[ "$(grep -c '<figure class="plot bridge">' "$dir/mob.html")" -eq 1 ] || die "MOB report: no bridge plot"
[ "$(grep -o '<svg' "$dir/mob.html" | wc -l)" -eq 3 ] || die "MOB report: svgs"
grep -q "distance 2-3" "$dir/mob.html" || die "MOB report: bridge plot without the second pair"
grep -q "mob3: a MOB design: the polar is computed for one module" "$dir/mob.html" ||
  die "MOB report: no note on the MOB design's capability"
grep -q '<figure class="plot capability">' "$dir/report.html" || die "report: no capability polar"
grep -q "Level 1 (static), intact" "$dir/report.html" || die "report: capability polar untitled"

# --- gnuplot missing, or hanging: a clear error, no file
"$bin" report "$dir/small.db" -o "$dir/nognu.html" --gnuplot "$dir/no-such-gnuplot" 2> "$dir/err"
[ $? -eq 1 ] && grep -q 'cannot run .*no-such-gnuplot.*gnuplot-nox' "$dir/err" ||
  die "missing gnuplot: $(cat "$dir/err")"
env PATH=/nonexistent "$bin" report "$dir/small.db" -o "$dir/nognu.html" 2> "$dir/err"
[ $? -eq 1 ] && grep -q 'cannot run gnuplot' "$dir/err" || die "gnuplot not on PATH: $(cat "$dir/err")"
ls "$dir"/nognu.html* > /dev/null 2>&1 && die "a failed report left a file"
cat > "$dir/hang-gnuplot" <<'EOF'
#!/bin/sh
sleep 37.25 &
exec sleep 37.5
EOF
chmod +x "$dir/hang-gnuplot"
t0=$(date +%s)
"$bin" report "$dir/small.db" -o "$dir/hang.html" --gnuplot "$dir/hang-gnuplot" --timeout 1 2> "$dir/err"
rc=$? t1=$(date +%s)
[ $rc -eq 1 ] && grep -q 'wall-clock limit of 1 s' "$dir/err" || die "hanging gnuplot: exit $rc: $(cat "$dir/err")"
[ $((t1 - t0)) -le 10 ] || die "hanging gnuplot took $((t1 - t0)) s"
sleep 0.2
pgrep -f 'sleep 37\.[25]' > /dev/null && die "the hanging gnuplot's group was left running"
ls "$dir"/hang.html* > /dev/null 2>&1 && die "a killed report left a file"

# --- headless Chromium: the rendered page and a screenshot
chrome=""
for c in chromium chromium-browser google-chrome; do
  command -v "$c" > /dev/null 2>&1 && { chrome=$c; break; }
done
if [ -z "$chrome" ]; then
  echo "SKIP: chromium not found (scripts/deps.sh installs the Debian package chromium)"
else
  flags=(--headless --no-sandbox --disable-gpu --hide-scrollbars --user-data-dir="$dir/profile"
         --window-size=1200,2000)
  timeout 90 "$chrome" "${flags[@]}" --dump-dom "file://$dir/report.html" > "$dir/dom.html" 2> "$dir/chrome_err"
  crc=$?
  if [ $crc -ne 0 ] && ! [ -s "$dir/dom.html" ]; then
    echo "SKIP: $chrome cannot run here (exit $crc): $(tail -2 "$dir/chrome_err")"
  else
    [ "$(grep -o '<table class="moe">' "$dir/dom.html" | wc -l)" -eq 5 ] || die "rendered DOM: tables"
    [ "$(grep -o '<svg' "$dir/dom.html" | wc -l)" -eq 41 ] || die "rendered DOM: svgs"
    timeout 90 "$chrome" "${flags[@]}" --screenshot="$dir/shot.png" "file://$dir/report.html" > /dev/null 2>> "$dir/chrome_err" ||
      die "screenshot: $(tail -2 "$dir/chrome_err")"
    python3 - "$dir/shot.png" <<'EOF' || fail=1
import struct, sys, zlib
data = open(sys.argv[1], "rb").read()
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
if (w, h) != (1200, 2000):
    sys.exit(f"FAIL: screenshot {w} x {h}, expected 1200 x 2000")
assert depth == 8 and ctype in (2, 6) and interlace == 0, f"PNG type {head}"
bpp = 3 if ctype == 2 else 4
raw, stride = zlib.decompress(idat), w * bpp
prev, colours = bytearray(stride), set()
for y in range(h):  # undo the row filters (PNG spec 9.2) until the page shows colours
    f, row = raw[y * (stride + 1)], bytearray(raw[y * (stride + 1) + 1:(y + 1) * (stride + 1)])
    for i in range(stride):
        a = row[i - bpp] if i >= bpp else 0
        b, c = prev[i], prev[i - bpp] if i >= bpp else 0
        if f == 1: row[i] = (row[i] + a) & 255
        elif f == 2: row[i] = (row[i] + b) & 255
        elif f == 3: row[i] = (row[i] + (a + b) // 2) & 255
        elif f == 4:
            p = a + b - c; pa, pb, pc = abs(p - a), abs(p - b), abs(p - c)
            row[i] = (row[i] + (a if pa <= pb and pa <= pc else b if pb <= pc else c)) & 255
    colours.update(bytes(row[i:i + 3]) for i in range(0, stride, bpp * 7))
    prev = row
    if len(colours) >= 16:
        break
if len(colours) < 16:
    sys.exit(f"FAIL: screenshot nearly blank ({len(colours)} colours)")
print(f"screenshot 1200 x 2000, {len(colours)}+ colours by row {y}")
EOF
  fi
fi

[ $fail -eq 0 ] && echo "report: ok"
exit $fail
