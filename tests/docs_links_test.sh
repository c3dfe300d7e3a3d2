#!/bin/sh
# sprung tests, docs_links_test.sh: every relative link in the repository's Markdown files
# resolves: the file or folder exists and a #fragment names a heading of the target (GitHub's
# anchors: lower case, punctuation dropped, spaces to hyphens). Links to http(s) and mailto are
# not followed. Exits 77 (skipped) without python3.
# usage: docs_links_test.sh SOURCE_DIR
set -u
src=${1:-.}
command -v python3 >/dev/null 2>&1 || { echo "SKIP: python3 not installed"; exit 77; }
exec python3 - "$src" <<'PY'
import os, re, sys, unicodedata
root = os.path.abspath(sys.argv[1])
skip = {'.git', 'build', '.mirror'}
def md_files():
    for d, dirs, files in os.walk(root):
        dirs[:] = [x for x in dirs if x not in skip and not x.startswith('build')]
        for f in files:
            if f.endswith('.md'):
                yield os.path.join(d, f)
def slug(h):
    h = re.sub(r'`|\*\*|\*', '', h.strip()).lower()
    h = ''.join(c for c in h if c.isalnum() or c in ' -_' or unicodedata.category(c).startswith('L'))
    return h.replace(' ', '-')
anchors = {}
def anchors_of(path):
    if path not in anchors:
        seen = {}; out = set(); fence = False
        for line in open(path, encoding='utf-8'):
            if line.lstrip().startswith('```'):
                fence = not fence
            if fence: continue
            m = re.match(r'^(#{1,6})\s+(.*?)\s*#*\s*$', line)
            if m:
                s = slug(m.group(2)); n = seen.get(s, 0); seen[s] = n + 1
                out.add(s if n == 0 else f'{s}-{n}')
        anchors[path] = out
    return anchors[path]
link = re.compile(r'(?<!\!)\[(?:[^\]\[]|\[[^\]]*\])*\]\(([^)\s]+)(?:\s+"[^"]*")?\)')
bad = 0; checked = 0
for f in sorted(md_files()):
    fence = False
    for no, line in enumerate(open(f, encoding='utf-8'), 1):
        if line.lstrip().startswith('```'):
            fence = not fence
        if fence: continue
        text = re.sub(r'`[^`]*`', '', line)
        for m in link.finditer(text):
            target = m.group(1)
            if re.match(r'^[a-z][a-z0-9+.-]*:', target): continue
            checked += 1
            path, _, frag = target.partition('#')
            dest = os.path.normpath(os.path.join(os.path.dirname(f), path)) if path else f
            rel = os.path.relpath(f, root)
            if not os.path.exists(dest):
                print(f'{rel}:{no}: {target}: no such file or folder'); bad += 1; continue
            if frag and dest.endswith('.md') and frag not in anchors_of(dest):
                print(f'{rel}:{no}: {target}: no heading #{frag} in {os.path.relpath(dest, root)}'); bad += 1
if bad:
    print(f'FAIL: {bad} of {checked} relative links do not resolve'); sys.exit(1)
print(f'OK: {checked} relative links resolve')
PY
