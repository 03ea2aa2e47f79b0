#!/usr/bin/env bash
# The docs name only what exists: every repository path in README.md and docs/*.md
# (models/..., docs/..., examples/..., tests/..., src/..., globs included), every
# relative Markdown link, every `mobshift COMMAND [SUB]` in code and the options given
# to it. Commands, sub-commands and options are read from the built binary's --help
# texts, not from a list kept here, so a new command or option is known at once; and
# every command must answer --help with exit 0.
# $1 = mobshift binary, $2 = source dir, $3 = scratch dir.
set -euo pipefail
bin=$1 src=$2 out=$3
rm -rf "$out"
mkdir -p "$out"
"$bin" --help > "$out/help.txt"
for c in $(sed -n '/^commands:/,/^$/p' "$out/help.txt" | awk 'NF > 1 {print $1}'); do
  "$bin" "$c" --help > "$out/help-$c.txt" 2>&1 || { echo "docs.sh: mobshift $c --help failed"; exit 1; }
done
cat > "$out/check_docs.py" <<'PY'
import glob, os, re, sys

# check_docs.py SOURCE_DIR HELP_DIR FILE.md...: the stale references, exit 1 if any
src, out, files = sys.argv[1], sys.argv[2], sys.argv[3:]
checked = 0

def read(p):
    with open(p, encoding="utf-8") as f:
        return f.read()

# --- what the binary says it has
top = read(os.path.join(out, "help.txt"))
block = re.search(r"\ncommands:\n((?:  [a-z].*\n)+)", top).group(1)
commands = {}
for line in block.splitlines():
    name = line.split()[0]
    text = read(os.path.join(out, "help-%s.txt" % name))
    opts = set(re.findall(r"(?<![\w-])(--[a-z][a-z0-9-]*|-[a-zA-Z])(?![\w])", text))
    opts |= {"--help", "-h"}
    subs = set(re.findall(r"mobshift %s ([a-z][a-z-]*)[ \n]" % name, text))
    commands[name] = (opts, subs)
top_opts = {"--help", "-h", "--version"}

errors = []
def error(path, lineno, msg):
    errors.append("%s:%d: %s" % (os.path.relpath(path, src), lineno, msg))

# --- repository paths: the folders of the source tree
roots = ("models", "docs", "examples", "tests", "src", "include", "apps", "bench",
         "scripts", "python", "cmake")  # (share/..., lib/...: installed paths)
path_re = re.compile(r"(?<![\w./-])((?:%s)/[\w./*<>{}+-]*)" % "|".join(roots))

def check_path(path, lineno, p):
    p = p.rstrip(".,:;)")
    if re.search(r"[<>{}]|\.\.\.|[A-Z]{2,}", p):  # a placeholder: models/hydro/<hull>/
        return
    full = os.path.join(src, p)
    if any(ch in p for ch in "*?["):
        if not glob.glob(full):
            error(path, lineno, "no file matches %s" % p)
    elif not os.path.exists(full) and not glob.glob(full + ".*"):
        # (a WAMIT run is named by its stem: models/hydro/semisub/semisub)
        error(path, lineno, "no such file or folder: %s" % p)

link_re = re.compile(r"\]\(([^)\s#]+)(?:#[^)]*)?\)")
def check_link(path, lineno, target):
    if re.match(r"[a-z]+:", target):  # http:, https:, mailto:
        return
    if not os.path.exists(os.path.join(os.path.dirname(path), target)):
        error(path, lineno, "broken link: %s" % target)

# --- commands in code: `mobshift CMD [SUB] [--opt ...]`, in code spans and code blocks
cmd_re = re.compile(r"(?:(?<=bin/)|(?<![\w./:-]))mobshift((?:[ \t]+[^ \t|;&>]+)*)")

def check_command(path, lineno, words):
    global checked
    if not words:
        return
    checked += 1
    if words[0].startswith("-"):
        if words[0] not in top_opts:
            error(path, lineno, "mobshift has no option %s" % words[0])
        return
    name = words[0].rstrip(":,.")
    if not re.fullmatch(r"[a-z][a-z-]*", name):
        return  # mobshift 0.1.0, mobshift COMMAND
    if name not in commands:
        error(path, lineno, "no command 'mobshift %s'" % name)
        return
    opts, subs = commands[name]
    rest = words[1:]
    if subs and rest and re.fullmatch(r"[a-z][a-z-]*", rest[0]) and rest[0] not in subs:
        error(path, lineno, "no sub-command 'mobshift %s %s'" % (name, rest[0]))
    for w in rest:
        m = re.match(r"(--[a-z][a-z0-9-]*|-[a-zA-Z])", w)
        if m and m.group(1) not in opts:
            error(path, lineno, "mobshift %s has no option %s" % (name, m.group(1)))

def scan_code(path, lineno, text):
    for m in cmd_re.finditer(text):
        words = m.group(1).split()
        # stop at what is not an argument of mobshift any more
        cut = [i for i, w in enumerate(words) if w in ("|", "&&", ";", "#", ">", "2>")]
        check_command(path, lineno, words[: cut[0]] if cut else words)

for path in files:
    lines = read(path).split("\n")
    fence = False
    i = 0
    while i < len(lines):
        line, lineno = lines[i], i + 1
        if line.lstrip().startswith("```"):
            fence = not fence
            i += 1
            continue
        for m in path_re.finditer(line):
            check_path(path, lineno, m.group(1))
        for m in link_re.finditer(line):
            check_link(path, lineno, m.group(1))
        if fence:
            # a command continued over lines ending in a backslash
            code = line
            while code.endswith("\\") and i + 1 < len(lines):
                i += 1
                code = code[:-1] + " " + lines[i]
            scan_code(path, lineno, code)
        else:
            # a span that starts with the command (not a message quoted in a table:
            # `... wrong ABI version 99 (this mobshift expects 1)`)
            for span in re.findall(r"`([^`]+)`", line):
                if re.match(r"(?:\S*bin/|mpirun [^`]*)?mobshift\b", span):
                    scan_code(path, lineno, span)
        i += 1

if errors:
    print("\n".join(errors))
    print("docs.sh: %d stale references in README.md and docs/" % len(errors))
    sys.exit(1)
print("docs.sh: %d files, %d commands of mobshift, %d uses checked: ok"
      % (len(files), len(commands), checked))
PY

# The checker finds what it should: a made-up page with one stale reference of each kind.
cat > "$out/page.md" <<'MD'
See [the guide](nosuch.md) and `models/mob/module_a.yaml`, `models/nosuch/*.yaml`.
Fine: [ok](ok.md), `models/mob/module.yaml`, `models/hydro/semisub/semisub`.
`mobshift frobnicate x.yaml` and `mobshift run m.yaml --no-such-option`, `mobshift plan walk`.
```sh
build/bin/mobshift simulate m.yaml --env e.yaml \
    --bogus 3 | grep --whatever x
mobshift --versoin
```
MD
touch "$out/ok.md"
rc=0
python3 "$out/check_docs.py" "$src" "$out" "$out/page.md" > "$out/fake.txt" || rc=$?
test $rc -eq 1 || { echo "docs.sh: the checker passed a stale page"; exit 1; }
for want in "broken link: nosuch.md" "no such file or folder: models/mob/module_a.yaml" \
            "no file matches models/nosuch/\*.yaml" "no command 'mobshift frobnicate'" \
            "mobshift run has no option --no-such-option" "no sub-command 'mobshift plan walk'" \
            "mobshift simulate has no option --bogus" "mobshift has no option --versoin"; do
  grep -q "$want" "$out/fake.txt" || { echo "docs.sh: the checker missed '$want'"; cat "$out/fake.txt"; exit 1; }
done
test "$(grep -c '^.*page.md:' "$out/fake.txt")" -eq 8 || { cat "$out/fake.txt"; exit 1; }

python3 "$out/check_docs.py" "$src" "$out" "$src/README.md" "$src"/docs/*.md
