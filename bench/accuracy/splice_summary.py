"""Puts the summary page bench_accuracy wrote into docs/benchmarks.md, between the lines
'<!-- accuracy: begin -->' and '<!-- accuracy: end -->' (added at the end when absent), and
writes the merged page back to SUMMARY. Each part of the suite sits between
'<!-- part: NAME -->' and '<!-- part end: NAME -->': a run of some parts replaces those and
keeps the others as the page had them, in the suite's order; a fresh part gets the line
'_Run MACHINE._' under its marker.
    splice_summary.py SUMMARY BENCHMARKS_MD MACHINE"""
import re
import sys

ORDER = ["aa", "aa_large", "area_light", "filters", "trace_depth", "sandbox", "scaling", "stability"]
PART = re.compile(r"<!-- part: (\w+) -->\n(.*?)<!-- part end: \1 -->\n?", re.S)


def split_parts(text):
    """The text before the first part, and each part's text (markers included) by name."""
    parts = {m.group(1): m.group(0).rstrip("\n") + "\n" for m in PART.finditer(text)}
    first = PART.search(text)
    return (text[: first.start()] if first else text).strip(), parts


summary_path, page_path, machine = sys.argv[1:4]
begin, end = "<!-- accuracy: begin -->", "<!-- accuracy: end -->"
with open(summary_path) as f:
    intro, fresh = split_parts(f.read())
with open(page_path) as f:
    page = f.read()
kept = {}
if begin in page and end in page:
    head, rest = page.split(begin, 1)
    old_section, tail = rest.split(end, 1)
    kept = split_parts(old_section)[1]
else:
    head, tail = page.rstrip("\n") + "\n\n", "\n"
# When and where each fresh part ran, under its marker.
fresh = {n: t if "-->\n_Run " in t else t.replace("-->\n", f"-->\n_Run {machine}._\n", 1) for n, t in fresh.items()}
merged = {**kept, **fresh}
names = [n for n in ORDER if n in merged] + sorted(n for n in merged if n not in ORDER)
summary = "\n\n".join(p for p in [intro, "\n".join(merged[n] for n in names)] if p)
with open(summary_path, "w") as f:
    f.write(summary.rstrip("\n") + "\n")
section = f"{begin}\n_Written by `scripts/bench accuracy`; each part says when and where it ran._\n\n{summary.rstrip()}\n{end}"
with open(page_path, "w") as f:
    f.write(head + section + tail)
