"""Puts the summary page bench_accuracy wrote into docs/benchmarks.md, between the lines
'<!-- accuracy: begin -->' and '<!-- accuracy: end -->' (added at the end when absent).
A partial run (some parts only) replaces the whole section: rerun every part before committing.
    splice_summary.py SUMMARY BENCHMARKS_MD MACHINE"""
import sys

summary_path, page_path, machine = sys.argv[1:4]
begin, end = "<!-- accuracy: begin -->", "<!-- accuracy: end -->"
with open(summary_path) as f:
    summary = f.read().strip()
with open(page_path) as f:
    page = f.read()
section = f"{begin}\n_Written by `scripts/bench accuracy` ({machine})._\n\n{summary}\n{end}"
if begin in page and end in page:
    head, rest = page.split(begin, 1)
    tail = rest.split(end, 1)[1]
    page = head + section + tail
else:
    page = page.rstrip("\n") + "\n\n" + section + "\n"
with open(page_path, "w") as f:
    f.write(page)
