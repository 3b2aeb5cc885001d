#!/usr/bin/env python3
"""Fails when a file of the repository reads, links or cites a path outside it, or cites a
document of the repository that does not exist.

btit must stand alone: a clone with nothing beside it builds, tests and documents itself
(docs/ holds the architecture and the specifications, tests/*/data the reference data). This
check lists every file git tracks or would track (`git ls-files`; without git, every file under the root except
build and results directories) and reports each line that mentions a path into the briefing
folder that sat beside the repository while btit was written. The patterns are assembled from
parts, so this file does not mention them itself (and other tools that grep for them stay quiet).

A cited document is a Markdown file named in a text file (documentation, code, scripts):
`docs/MEET_SPEC.md` or `../../common/README.md` must exist relative to the citing file's folder
or to the root whenever its folder is one of the repository's (a path into results/, out/ or a
temporary folder is an output, not a citation); a bare document name in capitals, such as
`MEET_SPEC.md`, must be the name of some file of the repository (unless it is an option's
placeholder value, `--setup FILE.md`). A name that a script (.py, .sh, .cmake) mentions is taken
for a file btit writes, such as a study's `REPLICATION.md`, and is not a citation.

usage: check_standalone.py [ROOT]   (default: the repository containing this file)
"""
import os
import re
import subprocess
import sys

_BRIEFING = "sha" + "red"
FORBIDDEN = ("../" + _BRIEFING, _BRIEFING + "/reference", _BRIEFING + "/DESIGN",
             _BRIEFING + "/seed", "/work/" + _BRIEFING)
SKIPPED_DIRS = {".git", "results", "__pycache__"}
# Where documents are cited: text files, but not fuzz inputs, committed results or data, nor
# this check's own tests (whose trees cite missing documents on purpose).
CITING = (".md", ".h", ".cpp", ".py", ".sh", ".cmake", ".txt", ".in")
SCRIPTS = (".py", ".sh", ".cmake")  # where the names of written files appear
NOT_CITING = ("tests/fuzz/corpus/", "tests/fuzz/regressions/", "paper/results/",
              "tests/repository/test_check_standalone.py")
DOCUMENT = re.compile(r"[A-Za-z0-9_.{}/-]*[A-Za-z0-9_]\.md\b")
CAPITALS = re.compile(r"[A-Z][A-Z0-9_]{2,}\.md")
PLACEHOLDER = re.compile(r"-[A-Za-z-]*\s+$")  # "--setup FILE.md", "-o OUT.md"


def tracked_files(root):
    """Paths relative to root: git's tracked files, or a walk of the tree without git."""
    try:
        out = subprocess.run(["git", "-C", root, "ls-files", "-z", "--cached", "--others",
                              "--exclude-standard"], check=True, capture_output=True).stdout
        files = [f for f in out.decode("utf-8", "replace").split("\0") if f]
        if files:
            return files
    except (OSError, subprocess.CalledProcessError):
        pass
    files = []
    for top, dirs, names in os.walk(root):
        dirs[:] = [d for d in dirs if d not in SKIPPED_DIRS and not d.startswith("build")]
        files += [os.path.relpath(os.path.join(top, n), root) for n in names]
    return files


def missing_documents(root, files):
    """Lines of files (paths relative to root) that cite a Markdown document of the repository
    that does not exist, as "path:line: cites 'name' ..." strings."""
    tracked = {os.path.normpath(f) for f in files}
    folders = {os.path.dirname(f) for f in tracked}
    folders |= {os.path.normpath(os.path.join(*p.split(os.sep)[:k]))
                for p in folders for k in range(1, len(p.split(os.sep)))}
    names = {os.path.basename(f) for f in tracked}
    texts = {}
    for rel in files:
        if not rel.endswith(CITING) or rel.startswith(NOT_CITING):
            continue
        try:
            with open(os.path.join(root, rel), encoding="utf-8") as f:
                texts[rel] = f.read().splitlines()
        except (OSError, UnicodeDecodeError):
            continue
    written = {os.path.normpath(m.group(0).rstrip("."))
               for rel, lines in texts.items() if rel.endswith(SCRIPTS)
               and os.path.basename(rel) != "check_standalone.py"
               for line in lines for m in DOCUMENT.finditer(line)}
    written_names = {os.path.basename(w) for w in written}
    hits = []
    for rel, lines in texts.items():
        here = os.path.dirname(rel)
        for number, line in enumerate(lines, 1):
            for match in DOCUMENT.finditer(line):
                cited = match.group(0).rstrip(".")
                if "{" in cited or "://" in line[max(0, match.start() - 8):match.start() + 1]:
                    continue
                if os.path.normpath(cited) in written or ("/" not in cited
                                                          and cited in written_names):
                    continue  # a file a script writes (an output), not a document
                if "/" in cited:
                    candidates = [os.path.normpath(os.path.join(here, cited)),
                                  os.path.normpath(cited)]
                    if any(c in tracked for c in candidates):
                        continue
                    if not any(os.path.dirname(c) in folders or os.path.dirname(c) == ""
                               for c in candidates if not c.startswith("..")):
                        continue  # an output path (results/, out/, a temporary folder)
                elif (not CAPITALS.fullmatch(cited) or cited in names
                      or PLACEHOLDER.search(line[:match.start()])):
                    continue
                hits.append(f"{rel}:{number}: cites '{cited}', which is not in the repository: "
                            f"{line.strip()[:120]}")
    return hits


def main():
    root = os.path.abspath(sys.argv[1] if len(sys.argv) > 1 else
                           os.path.join(os.path.dirname(__file__), "..", ".."))
    files = tracked_files(root)
    hits = []
    for rel in files:
        if not os.path.isfile(os.path.join(root, rel)):
            continue  # a tracked file deleted from the work tree
        try:
            with open(os.path.join(root, rel), "rb") as f:
                data = f.read()
        except OSError as e:
            hits.append(f"{rel}: cannot read ({e})")
            continue
        for number, line in enumerate(data.decode("utf-8", "replace").splitlines(), 1):
            for pattern in FORBIDDEN:
                if pattern in line:
                    hits.append(f"{rel}:{number}: mentions '{pattern}': {line.strip()[:160]}")
    if hits:
        print("check_standalone: these lines point outside the repository "
              "(cite docs/ or commit the data under tests/):")
        print("\n".join(hits))
        return 1
    missing = missing_documents(root, files)
    if missing:
        print("check_standalone: these lines cite documents that do not exist "
              "(write them, or cite the document that says it):")
        print("\n".join(missing))
        return 1
    if len(files) < 100:  # a vacuous pass (wrong root, empty listing) must not look like success
        print(f"check_standalone: only {len(files)} files under {root}: wrong root?")
        return 1
    print(f"check_standalone: {len(files)} files checked, none points outside the repository "
          "or cites a document it does not hold")
    return 0


if __name__ == "__main__":
    sys.exit(main())
