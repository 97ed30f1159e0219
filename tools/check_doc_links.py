#!/usr/bin/env python3
"""Check that every relative link in the repository's Markdown files points
at a file or folder that exists, and that every #anchor names a heading of
its target (GitHub's heading slugs). Prints each broken link and exits 1 if
there is one.

    tools/check_doc_links.py            # from anywhere inside the repository
"""
import pathlib
import re
import sys

ROOT = pathlib.Path(__file__).resolve().parent.parent
SKIP = {".git", "build", "node_modules"}
LINK = re.compile(r"\[(?:[^\]\[]|\[[^\]]*\])*\]\(\s*<?([^)\s>]+)>?(?:\s+\"[^\"]*\")?\s*\)")
FENCE = re.compile(r"^(```|~~~)")


def markdown_files():
    for path in ROOT.rglob("*.md"):
        if not SKIP.intersection(path.relative_to(ROOT).parts):
            yield path


def prose(text):
    """The text outside fenced and indented code blocks and inline code."""
    out, fenced, previous_blank = [], False, True
    for line in text.split("\n"):
        if FENCE.match(line.lstrip()):
            fenced = not fenced
            out.append("")
            continue
        indented = line.startswith("    ") and previous_blank
        if fenced or indented:
            out.append("")
            continue
        previous_blank = line.strip() == ""
        out.append(re.sub(r"`[^`]*`", "", line))
    return "\n".join(out)


def slug(heading):
    text = re.sub(r"`", "", heading.strip().lower())
    text = re.sub(r"[^\w\- ]", "", text)
    return text.replace(" ", "-")


def anchors(path, cache={}):
    if path not in cache:
        seen, result = {}, set()
        for line in path.read_text(encoding="utf-8").split("\n"):
            match = re.match(r"^#{1,6}\s+(.*?)\s*#*\s*$", line)
            if match:
                base = slug(match.group(1))
                count = seen.get(base, 0)
                seen[base] = count + 1
                result.add(base if count == 0 else f"{base}-{count}")
        cache[path] = result
    return cache[path]


def main():
    broken = 0
    for source in sorted(markdown_files()):
        text = prose(source.read_text(encoding="utf-8"))
        for match in LINK.finditer(text):
            target = match.group(1)
            if re.match(r"^[a-z][a-z0-9+.-]*:", target):  # http:, mailto:, ...
                continue
            file_part, _, anchor = target.partition("#")
            resolved = (source.parent / file_part).resolve() if file_part else source
            line = text.count("\n", 0, match.start()) + 1
            where = f"{source.relative_to(ROOT)}:{line}: {target}"
            if not resolved.exists():
                print(f"{where}: no such file")
                broken += 1
            elif anchor and resolved.is_file() and resolved.suffix == ".md" \
                    and anchor not in anchors(resolved):
                print(f"{where}: no heading #{anchor} in {resolved.relative_to(ROOT)}")
                broken += 1
    if broken:
        print(f"{broken} broken link(s)")
        return 1
    print("every relative link resolves")
    return 0


if __name__ == "__main__":
    sys.exit(main())
