#!/usr/bin/python3
"""The figures under docs/ that the repository keeps: exactly those a page embeds (results/README.md,
"What is kept"). Every other figure is made again from results/ by the report scripts
(scripts/results_report.sh, scripts/scenes_report.sh, ...), which write into docs/results/ where
.gitignore leaves their output untracked.

  tools/docs_figures.py            list the tracked figures no page embeds, and the embedded ones
                                   not tracked; exit 1 if there are any
  tools/docs_figures.py --untrack  git rm --cached the first kind (the files stay on disk)

Exit 77 (ctest: skipped) where git is missing or this is not a checkout. A page is any tracked .md
file; a figure is embedded when the page names its path (relative to the
page, or to the repository root). An embedded figure that is ignored is added with git add -f."""
import os
import re
import subprocess
import sys


def tracked(root):
    out = subprocess.run(["git", "-C", root, "ls-files", "-z"], capture_output=True, text=True,
                         check=True).stdout
    return [f for f in out.split("\0") if f]


def embedded(root, files):
    ref = set()
    for md in (f for f in files if f.endswith(".md")):
        with open(os.path.join(root, md), encoding="utf-8") as fh:
            text = fh.read()
        for p in re.findall(r"[(\"'\s<`=]([A-Za-z0-9_./-]+\.png)", text):
            ref.add(os.path.normpath(os.path.join(os.path.dirname(md), p)))
            ref.add(os.path.normpath(p))
    return ref


def main():
    try:
        root = subprocess.run(["git", "rev-parse", "--show-toplevel"], capture_output=True,
                              text=True, cwd=os.path.dirname(os.path.abspath(__file__))).stdout.strip()
    except FileNotFoundError:
        root = ""
    if not root:  # exit 77: ctest's "skipped" (SKIP_RETURN_CODE)
        print("docs_figures: no git here, or not a git checkout: nothing to check (skipped)")
        return 77
    files = tracked(root)
    figs = [f for f in files if f.startswith("docs/") and f.endswith(".png")]
    ref = embedded(root, files)
    extra = sorted(f for f in figs if f not in ref)
    have = set(figs)
    missing = sorted(r for r in ref if r.startswith("docs/") and r not in have
                     and os.path.exists(os.path.join(root, r)))
    if "--untrack" in sys.argv[1:] and extra:
        subprocess.run(["git", "-C", root, "rm", "-q", "--cached", "--"] + extra, check=True)
        print(f"docs_figures: {len(extra)} figures no page embeds untracked (still on disk)")
        figs = [f for f in figs if f not in set(extra)]
        extra = []
    for f in extra:
        print(f"tracked but no page embeds it: {f}")
    for f in missing:
        print(f"embedded but not tracked (git add -f): {f}")
    print(f"docs_figures: {len(figs) - len(extra)} figures tracked, all embedded"
          if not extra and not missing else
          f"docs_figures: {len(extra)} tracked and not embedded, {len(missing)} embedded and "
          f"not tracked")
    return 1 if extra or missing else 0


if __name__ == "__main__":
    sys.exit(main())
