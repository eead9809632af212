#!/usr/bin/env python3
"""Every relative link in README.md, CHANGELOG.md and docs/*.md resolves: the file (or
folder) exists, and a #fragment names a heading of the target page as GitHub makes its
anchors. Links inside code (fenced blocks, `inline`) are not links; http(s): and mailto:
are not checked (no network in the tests).

  doc_links.py REPOSITORY      exit 0 when every link resolves, 1 naming each one that does not
"""
import pathlib
import re
import sys

LINK = re.compile(r'!?\[(?:[^\[\]]|\[[^\]]*\])*\]\(\s*<?([^)\s>]+)>?(?:\s+"[^"]*")?\s*\)')


def prose_lines(path):
    """(line number, text) of the page outside fenced code, inline code blanked."""
    fenced = False
    for n, line in enumerate(path.read_text(encoding="utf-8").split("\n"), 1):
        if re.match(r"^\s*(```|~~~)", line):
            fenced = not fenced
            continue
        if not fenced:
            yield n, re.sub(r"`[^`]*`", "``", line)


def anchors(path):
    """GitHub's anchors of a page's headings: lower case, punctuation but - and _ dropped,
    spaces to -, a repeated one suffixed -1, -2, ..."""
    seen, out = {}, set()
    fenced = False
    for line in path.read_text(encoding="utf-8").split("\n"):
        if re.match(r"^\s*(```|~~~)", line):
            fenced = not fenced
            continue
        m = None if fenced else re.match(r"^#{1,6}\s+(.*?)\s*#*\s*$", line)
        if not m:
            continue
        text = re.sub(r"\[([^\]]*)\]\([^)]*\)", r"\1", m.group(1))  # a link's text only
        slug = re.sub(r"[^\w\- ]", "", text.strip().lower()).replace(" ", "-")
        k = seen.get(slug, 0)
        seen[slug] = k + 1
        out.add(slug if k == 0 else f"{slug}-{k}")
    return out


def main():
    root = pathlib.Path(sys.argv[1]).resolve()
    pages = [root / "README.md", root / "CHANGELOG.md", *sorted((root / "docs").glob("*.md"))]
    broken, checked = [], 0
    for page in pages:
        if not page.is_file():
            broken.append(f"{page.relative_to(root)}: missing (the README links it)")
            continue
        for n, line in prose_lines(page):
            for target in LINK.findall(line):
                if re.match(r"^[a-z][a-z0-9+.-]*:", target, re.I):  # http:, https:, mailto:
                    continue
                checked += 1
                file_part, _, fragment = target.partition("#")
                dest = (page.parent / file_part).resolve() if file_part else page
                where = f"{page.relative_to(root)}:{n}: ({target})"
                if not dest.exists():
                    broken.append(f"{where}: {file_part} does not exist")
                elif fragment and dest.suffix == ".md" and fragment not in anchors(dest):
                    broken.append(f"{where}: no heading #{fragment} in {dest.relative_to(root)}")
    for b in broken:
        print(b, file=sys.stderr)
    print(f"doc_links: {checked} relative links in {len(pages)} pages, {len(broken)} broken")
    return 1 if broken else 0


if __name__ == "__main__":
    sys.exit(main())
