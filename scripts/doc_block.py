#!/usr/bin/python3
"""Rewrite the block of a document between its markers <!-- NAME:begin --> and <!-- NAME:end -->
(the reports' tables in docs/): the text in between becomes BLOCK, one newline after the begin
marker and one before the end marker. A document without the markers is refused.

usage: doc_block.py DOC NAME FILE   (or import: replace(doc, name, text))"""
import re
import sys


def replace(doc, name, text):
    with open(doc) as f:
        s = f.read()
    pat = re.compile(r"(<!-- %s:begin -->\n).*?(\n?<!-- %s:end -->)" % (name, name), re.S)
    if not pat.search(s):
        sys.exit(f"{doc} has no <!-- {name}:begin/end --> markers")
    s = pat.sub(lambda m: m.group(1) + text.strip("\n") + "\n<!-- %s:end -->" % name, s, count=1)
    with open(doc, "w") as f:
        f.write(s)


if __name__ == "__main__":
    if len(sys.argv) != 4:
        sys.exit(__doc__.split("\n\n")[-1])
    with open(sys.argv[3]) as f:
        replace(sys.argv[1], sys.argv[2], f.read())
