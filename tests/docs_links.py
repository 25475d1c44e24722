"""Every link in the docs resolves: in README.md, docs/*.md and the examples' READMEs, each
Markdown link to a relative target, and each `path` in backticks that names a file or folder of
the repository (starting with one of its top-level folders), must exist. Anchors and globs are
not checked. Usage: docs_links.py SOURCE_DIR"""
import glob
import os
import re
import sys

root = sys.argv[1]
top = {"docs", "examples", "scripts", "tests", "bench", "tools", "core", "formats", "simulate", "analyze", "cmake",
       "fuzz", ".ci"}
link = re.compile(r"\[[^\]]*\]\(([^)\s]+)\)")
code = re.compile(r"`([^`\s]+)`")
# design.md and style.md are the starting notes as they were given: their paths name other
# projects' files (the codebases the style notes point to) and the layout before it grew.
quoted = {"design.md", "style.md"}
files = [os.path.join(root, "README.md")] + \
    sorted(p for p in glob.glob(os.path.join(root, "docs", "*.md")) if os.path.basename(p) not in quoted) + \
    sorted(glob.glob(os.path.join(root, "examples", "**", "README.md"), recursive=True))
broken = []
for path in files:
    here = os.path.dirname(path)
    in_block = False
    for number, line in enumerate(open(path, encoding="utf-8"), 1):
        if line.lstrip().startswith("```"):
            in_block = not in_block
            continue
        if in_block:
            continue
        for target in link.findall(line):
            if re.match(r"^[a-z]+:", target) or target.startswith("#"):
                continue
            target = target.split("#")[0]
            if not os.path.exists(os.path.normpath(os.path.join(here, target))):
                broken.append(f"{os.path.relpath(path, root)}:{number}: link to {target} does not resolve")
        for token in code.findall(line):
            token = token.rstrip(".,;:)")
            first = token.split("/")[0]
            if first not in top or "/" not in token or any(c in token for c in "*<>{}…$=|"):
                continue
            if not os.path.exists(os.path.join(root, token)):
                broken.append(f"{os.path.relpath(path, root)}:{number}: `{token}` is not in the repository")
for b in broken:
    print(b)
print(f"{len(files)} documents checked, {len(broken)} broken references")
sys.exit(1 if broken else 0)
