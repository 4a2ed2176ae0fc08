#!/usr/bin/env python3
"""Points the tree's citations of the product spec and the seed report into the repo's own docs.

Code comments cite "SPEC §N" (the product spec, kept outside the repository) and the seed report
("seed eqn 2.14", "seed eqns 3.4-3.7", "seed §3.4": A. Halwah's report on the original web app).
docs/design.md restates the spec with the SAME section numbers and docs/math.md the seed's
equations and sections with the SAME numbers, so a citation keeps its number and changes its name:

    SPEC §4.7            -> design §4.7         SPEC §1.2-1.3, §5   -> design §1.2-1.3, §5
    SPEC's W             -> design §3's W       SPEC hand frame     -> design §3 hand frame
    (../shared/)SPEC.md  -> docs/design.md
    seed eqn 2.14        -> math (2.14)         seed eqns 3.4-3.7   -> math (3.4)-(3.7)
    seed eqns 2.13, 2.8  -> math (2.13), (2.8)  seed eqn 2.5/2.7    -> math (2.5)/(2.7)
    seed §3.4, §5.4.1    -> math §3.4, §5.4.1   seed §4.1, eqn 4.1  -> math §4.1, (4.1)
    (../shared/)reference/seed_app.md, seed_app.md        -> docs/seed_app.md
    (../shared/)reference/tflite_format.md, tflite_format.md -> docs/tflite.md

A citation may wrap onto the next comment line ("... (seed eqn\\n//  2.8)"). Only comments are
rewritten: `//` and `/* */` in C++ and JavaScript, `#` in CMake, shell and Python; in Markdown
the prose outside code (fenced blocks and `inline code` are left alone). Strings in code are left
alone. Files: C++ (.cpp .hpp .h .cc), JavaScript (.js .mjs), CMake (CMakeLists.txt, .cmake),
Python (.py), shell (.sh, or a shebang naming sh/bash), Markdown (.md); docs/design.md,
docs/math.md and docs/architecture.md (which name the spec and the seed as their origin) and
data files (CSV, JSON, the fuzz corpus and regressions) are not touched; data/viewer/viewer.js is
code (embedded in the viewer page) and is.

Usage:
    tools/retarget-citations.py [ROOT]           rewrite in place, print the counts
    tools/retarget-citations.py --dry-run [ROOT] print what would change, write nothing
    tools/retarget-citations.py --check [ROOT]   exit 1, listing every comment that still cites
                                                 SPEC or the seed, or cites a design/math section
                                                 or equation the docs do not define, or cites a
                                                 Markdown file that is not in the repository
                                                 (a path from ROOT, from the citing file's folder
                                                 or from docs/), or a heading of such a file that
                                                 it does not have (`docs/seed_app.md "3D view"`)
    --strings (with --check): also list string literals that cite SPEC or the seed (not an error)
    tools/retarget-citations.py --self-test      the rules on fixed cases (exit 1 if one fails)

ROOT defaults to the repository holding this script. Python 3, standard library only.
"""

import argparse
import os
import re
import sys
from collections import Counter

DOCS_EXCLUDED = {"docs/design.md", "docs/math.md", "docs/architecture.md", "tools/retarget-citations.py"}
SKIP_DIRS = {".git", "build", "out", "node_modules", "corpus", "regressions", "shared"}

CPP_EXT = {".cpp", ".hpp", ".h", ".cc", ".c", ".cxx", ".js", ".mjs"}
HASH_EXT = {".cmake", ".py", ".sh"}

# ---------------------------------------------------------------------------------------------
# Which files, and which characters of them are comments
# ---------------------------------------------------------------------------------------------


def kind_of(path, text):
    base = os.path.basename(path)
    ext = os.path.splitext(base)[1]
    if ext in CPP_EXT:
        return "cpp"
    if base == "CMakeLists.txt" or ext == ".cmake":
        return "cmake"
    if ext == ".py":
        return "python"
    if ext == ".sh":
        return "shell"
    if ext == ".md":
        return "markdown"
    if ext == "" and text.startswith("#!"):
        first = text.split("\n", 1)[0]
        if "python" in first:
            return "python"
        if re.search(r"\b(ba|da|z)?sh\b", first):
            return "shell"
    return None


def spans_cpp(t):
    """(comments, strings) as lists of (start, end) for C++ / JavaScript text."""
    comments, strings = [], []
    i, n = 0, len(t)
    while i < n:
        c = t[i]
        if t.startswith("//", i):
            j = t.find("\n", i)
            j = n if j < 0 else j
            comments.append((i, j))
            i = j
        elif t.startswith("/*", i):
            j = t.find("*/", i + 2)
            j = n if j < 0 else j + 2
            comments.append((i, j))
            i = j
        elif c == "R" and t.startswith('R"', i) and (i == 0 or not (t[i - 1].isalnum() or t[i - 1] == "_")):
            m = re.match(r'R"([^()\\ ]{0,16})\(', t[i:])
            if not m:
                i += 1
                continue
            close = ")" + m.group(1) + '"'
            j = t.find(close, i + m.end())
            j = n if j < 0 else j + len(close)
            strings.append((i, j))
            i = j
        elif c in "\"`" or (c == "'" and not (i > 0 and t[i - 1].isalnum())):
            j = i + 1
            while j < n and t[j] != c:
                if t[j] == "\\":
                    j += 1
                elif t[j] == "\n" and c != "`":
                    break
                j += 1
            j = min(n, j + 1)
            strings.append((i, j))
            i = j
        else:
            i += 1
    return comments, strings


def spans_hash(t, kind):
    """(comments, strings) for CMake, shell and Python: `#` to the end of the line."""
    comments, strings = [], []
    i, n = 0, len(t)
    while i < n:
        c = t[i]
        if c == "#":
            if kind == "shell" and i > 0 and not t[i - 1].isspace() and t[i - 1] not in ";&|(":
                i += 1  # $#, ${#x}, a#b: not a comment
                continue
            if kind == "cmake" and t.startswith("#[", i):
                m = re.match(r"#\[(=*)\[", t[i:])
                if m:
                    close = "]" + m.group(1) + "]"
                    j = t.find(close, i)
                    j = n if j < 0 else j + len(close)
                    comments.append((i, j))
                    i = j
                    continue
            j = t.find("\n", i)
            j = n if j < 0 else j
            comments.append((i, j))
            i = j
        elif c in "\"'" and not (kind == "cmake" and c == "'"):
            if kind == "shell" and c == "'" and i > 0 and t[i - 1] == "\\":
                i += 1
                continue
            q = c * 3 if kind == "python" and t.startswith(c * 3, i) else c
            j = i + len(q)
            while j < n and not t.startswith(q, j):
                if t[j] == "\\" and not (kind == "shell" and c == "'"):
                    j += 1
                j += 1
            j = min(n, j + len(q))
            strings.append((i, j))
            i = j
        else:
            i += 1
    return comments, strings


def spans_markdown(t):
    """Markdown: everything is prose except fenced code blocks and `inline code`."""
    code = []
    for m in re.finditer(r"(?ms)^( {0,3})(```|~~~).*?^\1\2[^\n]*$", t):
        code.append((m.start(), m.end()))
    for m in re.finditer(r"`[^`\n]+`", t):
        if not any(a <= m.start() < b for a, b in code):
            code.append((m.start(), m.end()))
    code.sort()
    prose, pos = [], 0
    for a, b in code:
        if a > pos:
            prose.append((pos, a))
        pos = max(pos, b)
    if pos < len(t):
        prose.append((pos, len(t)))
    return prose, []


def spans(t, kind):
    if kind == "cpp":
        return spans_cpp(t)
    if kind == "markdown":
        return spans_markdown(t)
    return spans_hash(t, kind)


class Mask:
    def __init__(self, ranges):
        self.ranges = sorted(ranges)
        self.starts = [a for a, _ in self.ranges]

    def find(self, pos):
        import bisect

        k = bisect.bisect_right(self.starts, pos) - 1
        if k >= 0 and self.ranges[k][0] <= pos < self.ranges[k][1]:
            return k
        return -1

    def covers(self, a, b):
        """Characters a and b-1 are in comments (a citation's pattern allows only a line break and
        the next line's comment leader between them, so a wrapped citation counts)."""
        return self.find(a) >= 0 and self.find(b - 1) >= 0


# ---------------------------------------------------------------------------------------------
# Citation grammar
# ---------------------------------------------------------------------------------------------

# What may sit between a citation's word and its number when it wraps: a line break and the next
# line's comment leader.
GAP = r"(?:[ \t]*\n[ \t]*(?://+!?|#+|\*(?!/))?[ \t]*|[ \t]+)"
EQ = r"[1-9]\.\d{1,2}(?![\d])(?!\.\d)"  # a seed equation number: 2.14 (never 2.14.1)
SEC = r"\d+(?:\.\d+)*(?<!\.)"
SEP = r"[ \t]*(?:,|/|-|–|—|and|&|or)[ \t]*"

RE_SPEC_SEC = re.compile(r"\bSPEC" + GAP + r"§" + r"(?P<list>" + SEC + r"(?:(?:" + SEP + r")§?" + SEC + r")*)")
RE_SEED_SEC = re.compile(r"\b[Ss]eed" + GAP + r"§" + r"(?P<list>" + SEC + r"(?:(?:" + SEP + r")(?:§|eqns?\.?[ \t]+)?" + SEC + r")*)")
RE_SEED_EQN = re.compile(r"\b[Ss]eed" + GAP + r"(?:eqns?\.?|equations?|eq\.)" + GAP + r"(?P<list>" + EQ + r"(?:" + SEP + r"(?:eqns?\.?[ \t]+)?" + EQ + r")*)")
RE_SPEC_POSS = re.compile(r"\bSPEC's(?=[ \t]+(?:W\b|frame\b|\())")
RE_SPEC_BARE = re.compile(r"\bSPEC(?=[ \t]+(?:hand[ \t]+frame|frame|W)\b)")
RE_SPEC_FILE = re.compile(r"(?:\.\./)?(?:shared/)?\bSPEC\.md\b")
# The notes on the original app and on the TFLite format, once kept beside the repository in
# ../shared/reference/, now docs/seed_app.md and docs/tflite.md.
RE_REF_SEED_APP = re.compile(r"(?<![\w./-])(?:(?:\.\./)?(?:shared/)?reference/)?seed_app\.md\b")
RE_REF_TFLITE = re.compile(r"(?<![\w./-])(?:(?:\.\./)?(?:shared/)?reference/)?tflite_format\.md\b")

# A Markdown file a comment names (a relative path), optionally followed by a quoted heading.
RE_MD_FILE = re.compile(r"(?<![\w./:-])(?P<path>(?:\.\.?/)*(?:[\w-][\w.-]*/)*[\w-][\w.-]*\.md)\b(?![\w-])"
                        r"(?:'s)?(?:[ \t]+\"(?P<heading>[^\"\n]+)\")?")

# What --check refuses once the rewrite has run: any SPEC (upper case, a word) or a numbered seed
# citation; and design/math citations that the docs do not define.
RE_LEFT = re.compile(r"\bSPEC\b|\b[Ss]eed" + GAP + r"(?:eqns?\b|equations?\b|eq\.|§|\(\d)")
RE_DESIGN = re.compile(r"\bdesign" + GAP + r"§(?P<list>" + SEC + r"(?:(?:" + SEP + r")§?" + SEC + r")*)")
RE_MATH_SEC = re.compile(r"\bmath" + GAP + r"§(?P<list>" + SEC + r"(?:(?:" + SEP + r")(?:§|\()?" + SEC + r"\)?)*)")
RE_MATH_EQN = re.compile(r"\bmath" + GAP + r"(?P<list>\(" + EQ + r"\)(?:" + SEP + r"\(" + EQ + r"\))*)")


def numbers_in(s, pattern=SEC):
    return re.findall(pattern, s)


def rewrite_eqn_list(lst):
    """'3.4-3.7' -> '(3.4)-(3.7)'; 'eqn 4.1' -> '(4.1)'."""
    lst = re.sub(r"eqns?\.?[ \t]+(" + EQ + ")", r"\1", lst)
    return re.sub(EQ, lambda m: "(" + m.group(0) + ")", lst)


def rewrite_seed_sec_list(lst):
    """'4.1, eqn 4.1' -> '4.1, (4.1)'; '4.2, eqns 4.2-4.6' -> '4.2, (4.2)-(4.6)': after an
    `eqn` item the list names equations until the next `§` item."""
    out, pos, in_eqns = [], 0, False
    for m in re.finditer(r"(?P<sep>" + SEP + r")?(?P<pre>§|eqns?\.?[ \t]+)?(?P<num>" + SEC + ")", lst):
        out.append(lst[pos:m.start()])
        pre = m.group("pre") or ""
        if pre.startswith("eqn"):
            in_eqns = True
        elif pre == "§":
            in_eqns = False
        sep = m.group("sep") or ""
        if in_eqns:
            out.append(sep + "(" + m.group("num") + ")")
        else:
            out.append(sep + pre + m.group("num"))
        pos = m.end()
    out.append(lst[pos:])
    return "".join(out)


def rewrite(text, mask, counts, capitalise=False):
    """All rewrites inside comments; returns the new text."""
    edits = []  # (start, end, replacement, rule)

    def add(m, repl, rule):
        if mask.covers(m.start(), m.end()):
            edits.append((m.start(), m.end(), repl, rule))

    for m in RE_SEED_EQN.finditer(text):
        word_end = m.start("list")
        head = text[m.start():word_end]
        gap = re.match(r"[Ss]eed" + GAP + r"(?:eqns?\.?|equations?|eq\.)(" + GAP + ")", head).group(1)
        add(m, "math" + gap + rewrite_eqn_list(m.group("list")), "seed eqn")
    for m in RE_SEED_SEC.finditer(text):
        head = text[m.start():m.start("list")]
        gap = re.match(r"[Ss]eed(" + GAP + ")§", head).group(1)
        add(m, "math" + gap + "§" + rewrite_seed_sec_list(m.group("list")), "seed §")
    for m in RE_SPEC_SEC.finditer(text):
        head = text[m.start():m.start("list")]
        gap = re.match(r"SPEC(" + GAP + ")§", head).group(1)
        add(m, "design" + gap + "§" + m.group("list"), "SPEC §")
    for m in RE_SPEC_BARE.finditer(text):
        add(m, "design §3", "SPEC frame")
    for m in RE_SPEC_POSS.finditer(text):
        add(m, "design §3's", "SPEC's")
    for m in RE_SPEC_FILE.finditer(text):
        add(m, "docs/design.md", "SPEC.md")
    for m in RE_REF_SEED_APP.finditer(text):
        add(m, "docs/seed_app.md", "seed_app.md")
    for m in RE_REF_TFLITE.finditer(text):
        add(m, "docs/tflite.md", "tflite_format.md")

    edits.sort()
    out, pos = [], 0
    for a, b, repl, rule in edits:
        if a < pos:
            continue  # overlaps an earlier edit
        if capitalise and re.search(r"(?:^|[.!?:]\s|\n\s*\n|^#+ )\s*$", text[max(0, a - 4):a] if a >= 4 else "\n\n" + text[:a]):
            repl = repl[0].upper() + repl[1:]  # Markdown prose: "SPEC §3 fixes" -> "Design §3 fixes"
        out.append(text[pos:a])
        out.append(repl)
        pos = b
        counts[rule] += 1
    out.append(text[pos:])
    return "".join(out)


# ---------------------------------------------------------------------------------------------
# The docs' headings: what design §N, math §N and math (X) may name
# ---------------------------------------------------------------------------------------------


def headings_of(text):
    """The headings of a Markdown text, lower case, without their '#'s."""
    return {h.strip().lower() for h in re.findall(r"^#{1,6}[ \t]+(.+?)[ \t#]*$", text, re.M)}


class RepoFiles:
    """Which Markdown files exist under ROOT, and their headings (read once each)."""

    def __init__(self, root):
        self.root = root
        self.cache = {}

    def resolve(self, rel_file, cited):
        """The repo-relative path a citation in rel_file names, or None: tried from ROOT, from the
        citing file's folder, then from docs/; never a path outside ROOT."""
        for base in ("", os.path.dirname(rel_file), "docs"):
            rel = os.path.normpath(os.path.join(base, cited)).replace(os.sep, "/")
            if rel.startswith("../") or rel == "..":
                continue
            if os.path.isfile(os.path.join(self.root, rel)):
                return rel
        return None

    def headings(self, rel):
        if rel not in self.cache:
            with open(os.path.join(self.root, rel), encoding="utf-8") as f:
                self.cache[rel] = headings_of(f.read())
        return self.cache[rel]


class FixedFiles:
    """RepoFiles over a dict {path: Markdown text}, for --self-test."""

    def __init__(self, texts):
        self.texts = texts

    def resolve(self, rel_file, cited):
        for base in ("", os.path.dirname(rel_file), "docs"):
            rel = os.path.normpath(os.path.join(base, cited)).replace(os.sep, "/")
            if rel in self.texts:
                return rel
        return None

    def headings(self, rel):
        return headings_of(self.texts[rel])


def defined(root):
    design, math_sec, math_eqn = set(), set(), set()
    head = re.compile(r"^#{1,6}[ \t]+§(" + SEC + r")\b", re.M)
    for name, target in (("design.md", design), ("math.md", math_sec)):
        p = os.path.join(root, "docs", name)
        if os.path.exists(p):
            with open(p, encoding="utf-8") as f:
                target.update(head.findall(f.read()))
    p = os.path.join(root, "docs", "math.md")
    if os.path.exists(p):
        with open(p, encoding="utf-8") as f:
            math_eqn.update(re.findall(r"\\tag\{(" + EQ + r")\}", f.read()))
    return design, math_sec, math_eqn, RepoFiles(root)


def check_text(text, mask, rel, defs, problems):
    design, math_sec, math_eqn, repo_files = defs

    def where(pos):
        return "%s:%d" % (rel, text.count("\n", 0, pos) + 1)

    def snippet(m):
        line_start = text.rfind("\n", 0, m.start()) + 1
        line_end = text.find("\n", m.start())
        return text[line_start:(len(text) if line_end < 0 else line_end)].strip()

    for m in RE_LEFT.finditer(text):
        if mask.covers(m.start(), m.end()):
            problems.append("%s: still cites %r: %s" % (where(m.start()), m.group(0).strip(), snippet(m)))
    for m in RE_DESIGN.finditer(text):
        if mask.covers(m.start(), m.end()):
            for s in numbers_in(m.group("list")):
                if s not in design:
                    problems.append("%s: design §%s is not a heading of docs/design.md: %s" % (where(m.start()), s, snippet(m)))
    for m in RE_MATH_SEC.finditer(text):
        if mask.covers(m.start(), m.end()):
            lst = m.group("list")
            eqns = set(re.findall(r"\((" + EQ + r")\)", lst))
            for e in eqns:
                if e not in math_eqn:
                    problems.append("%s: math (%s) is not an equation of docs/math.md: %s" % (where(m.start()), e, snippet(m)))
            for s in numbers_in(re.sub(r"\(" + EQ + r"\)", "", lst)):
                if s not in math_sec:
                    problems.append("%s: math §%s is not a heading of docs/math.md: %s" % (where(m.start()), s, snippet(m)))
    for m in RE_MATH_EQN.finditer(text):
        if mask.covers(m.start(), m.end()):
            for e in re.findall(EQ, m.group("list")):
                if e not in math_eqn:
                    problems.append("%s: math (%s) is not an equation of docs/math.md: %s" % (where(m.start()), e, snippet(m)))
    for m in RE_MD_FILE.finditer(text):
        if not mask.covers(m.start(), m.end("path")):
            continue
        target = repo_files.resolve(rel, m.group("path"))
        if target is None:
            problems.append("%s: cites %s, which is not a file in the repository: %s" % (where(m.start()), m.group("path"), snippet(m)))
        elif m.group("heading") and mask.covers(m.start(), m.end()) and m.group("heading").strip().lower() not in repo_files.headings(target):
            problems.append("%s: %s has no heading %r: %s" % (where(m.start()), target, m.group("heading"), snippet(m)))


# ---------------------------------------------------------------------------------------------
# --self-test: the rules on fixed inputs (each case: kind, input, expected output)
# ---------------------------------------------------------------------------------------------

SELF_TESTS = [
    ("cpp", "x = 1;  // SPEC §4.7\n", "x = 1;  // design §4.7\n"),
    ("cpp", "// (SPEC §1.2-1.3, §4.7-4.9, §7).\n", "// (design §1.2-1.3, §4.7-4.9, §7).\n"),
    ("cpp", "/// SPEC §3's W (pixels)\n", "/// design §3's W (pixels)\n"),
    ("cpp", "// pixels = SPEC's W\n", "// pixels = design §3's W\n"),
    ("cpp", "// seed frame -> SPEC hand frame\n", "// seed frame -> design §3 hand frame\n"),
    ("cpp", "// seed eqn 2.14\n", "// math (2.14)\n"),
    ("cpp", "// (seed eqn 2.8.)\n", "// (math (2.8).)\n"),
    ("cpp", "// seed eqns 3.4-3.7, R\n", "// math (3.4)-(3.7), R\n"),
    ("cpp", "// seed eqns 2.13, 2.8\n", "// math (2.13), (2.8)\n"),
    ("cpp", "// seed eqns 2.13 and 2.8\n", "// math (2.13) and (2.8)\n"),
    ("cpp", "// seed eqn 2.5/2.7, 4 ms\n", "// math (2.5)/(2.7), 4 ms\n"),
    ("cpp", "// seed §3.4, §5.4.1\n", "// math §3.4, §5.4.1\n"),
    ("cpp", "// seed §4.1, eqn 4.1\n", "// math §4.1, (4.1)\n"),
    ("cpp", "// (seed §4.2, eqns 4.2-4.6 with x)\n", "// (math §4.2, (4.2)-(4.6) with x)\n"),
    ("cpp", "// A (NURBS Book eqn 9.3 / seed eqn\n// 2.18) in band\n",
     "// A (NURBS Book eqn 9.3 / math\n// (2.18)) in band\n"),
    ("cpp", "/* SPEC §5\n * seed §3.2 */\n", "/* design §5\n * math §3.2 */\n"),
    ("cpp", 'f("SPEC §3");  // SPEC §3\n', 'f("SPEC §3");  // design §3\n'),
    ("cpp", 'auto s = R"(// SPEC §3)";\n', 'auto s = R"(// SPEC §3)";\n'),
    ("cpp", "char c = '\"'; // SPEC §6\n", "char c = '\"'; // design §6\n"),
    ("cpp", "int n = 1'000; // seed eqn 2.2\n", "int n = 1'000; // math (2.2)\n"),
    ("cpp", "// glTF 2.0 spec §3.4, §3.11\n", "// glTF 2.0 spec §3.4, §3.11\n"),
    ("cpp", "// DQM_FUZZ_SEED, a fixed seed\n", "// DQM_FUZZ_SEED, a fixed seed\n"),
    ("cmake", 'message("SPEC §2")  # SPEC §2\n', 'message("SPEC §2")  # design §2\n'),
    ("shell", 'echo "# SPEC §6" ${#x} # SPEC §6\n', 'echo "# SPEC §6" ${#x} # design §6\n'),
    ("python", 's = "seed eqn 2.8"  # seed eqn 2.8\n', 's = "seed eqn 2.8"  # math (2.8)\n'),
    ("python", '"""SPEC §3"""\n# SPEC §3\n', '"""SPEC §3"""\n# design §3\n'),
    ("markdown", "SPEC §3 fixes W. See `SPEC §3`.\n", "Design §3 fixes W. See `SPEC §3`.\n"),
    ("markdown", "as (SPEC §7 landmarks)\n```\nSPEC §7\n```\n", "as (design §7 landmarks)\n```\nSPEC §7\n```\n"),
    ("markdown", "the product (../shared/SPEC.md).\n", "the product (docs/design.md).\n"),
    ("cpp", "// (reference/tflite_format.md): x\n", "// (docs/tflite.md): x\n"),
    ("cpp", "// names from reference/seed_app.md, landmarks\n", "// names from docs/seed_app.md, landmarks\n"),
    ("cpp", "// colours (shared/reference/seed_app.md), RGB\n", "// colours (docs/seed_app.md), RGB\n"),
    ("cpp", '// x blue (seed_app.md "3D view")\n', '// x blue (docs/seed_app.md "3D view")\n'),
    ("cpp", "// ../shared/reference/tflite_format.md's inventory\n", "// docs/tflite.md's inventory\n"),
    ("cpp", "// docs/seed_app.md, docs/tflite.md\n", "// docs/seed_app.md, docs/tflite.md\n"),
    ("cpp", "// my_seed_app.md and x/seed_app.md\n", "// my_seed_app.md and x/seed_app.md\n"),
    ("cpp", 'f("reference/seed_app.md");\n', 'f("reference/seed_app.md");\n'),
]


def self_test():
    failed = 0
    for kind, text, want in SELF_TESTS:
        comments, _ = spans(text, kind)
        got = rewrite(text, Mask(comments), Counter(), capitalise=(kind == "markdown"))
        if got != want:
            failed += 1
            print("FAIL %s %r\n  got  %r\n  want %r" % (kind, text, got, want))
    # --check: what is left and what the docs do not define
    defs = ({"3"}, {"3.2"}, {"2.8"},
            FixedFiles({"docs/seed_app.md": "# App\n## 3D view\ntext\n## Motion colours #\n", "README.md": "# R\n",
                        "docs/tflite.md": "# T\n## Anchors\n"}))
    cases = [("// docs/seed_app.md \"3D view\", docs/tflite.md\n", 0), ("// docs/seed_app.md \"Motion colours\"\n", 0),
             ("// docs/seed_app.md \"3d VIEW\"\n", 0), ("// docs/seed_app.md \"Skeleton pane\"\n", 1),
             ("// reference/seed_app.md\n", 1), ("// ../shared/reference/tflite_format.md's inventory\n", 1),
             ("// seed_app.md \"3D view\"\n", 0), ("// see README.md and ../../README.md\n", 1),
             ("// docs/tflite.md's inventory\n", 0), ("// docs/missing.md\n", 1), ('f("docs/missing.md");\n', 0),
             ("// https://example.org/notes.md\n", 0),
             ("// design §3, math §3.2, math (2.8)\n", 0), ("// design §9\n", 1), ("// math §7.1\n", 1),
             ("// math (2.99)\n", 1), ("// SPEC §3\n", 1), ("// seed eqn 2.8\n", 1), ('f("SPEC §3");\n', 0),
             ("// math §3.2, (2.8)\n", 0), ("// math §3.2, (2.9)\n", 1)]
    for text, want in cases:
        problems = []
        check_text(text, Mask(spans(text, "cpp")[0]), "t.cpp", defs, problems)
        if len(problems) != want:
            failed += 1
            print("FAIL check %r: %d problem(s), want %d: %s" % (text, len(problems), want, problems))
    total = len(SELF_TESTS) + len(cases)
    print("self-test: %d of %d cases pass" % (total - failed, total))
    return 1 if failed else 0


# ---------------------------------------------------------------------------------------------


def files(root):
    for dirpath, dirnames, filenames in os.walk(root):
        rel_dir = os.path.relpath(dirpath, root)
        dirnames[:] = sorted(d for d in dirnames if d not in SKIP_DIRS and not d.startswith("."))
        for name in sorted(filenames):
            rel = os.path.normpath(os.path.join(rel_dir, name)).replace(os.sep, "/")
            if rel in DOCS_EXCLUDED:
                continue
            yield rel, os.path.join(dirpath, name)


def main(argv):
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("root", nargs="?", default=os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
    ap.add_argument("--check", action="store_true", help="list what still cites SPEC/seed; exit 1 if any")
    ap.add_argument("--dry-run", action="store_true", help="say what would change; write nothing")
    ap.add_argument("--strings", action="store_true", help="with --check: also list string literals citing SPEC/seed")
    ap.add_argument("--self-test", action="store_true", help="run the rules on fixed cases; exit 1 if one fails")
    a = ap.parse_args(argv)
    if a.self_test:
        return self_test()
    root = os.path.abspath(a.root)

    counts, changed, problems, string_notes = Counter(), [], [], []
    defs = defined(root) if a.check else None
    for rel, path in files(root):
        try:
            with open(path, encoding="utf-8", newline="") as f:
                text = f.read()
        except (UnicodeDecodeError, OSError):
            continue
        kind = kind_of(rel, text)
        if kind is None:
            continue
        comments, strings = spans(text, kind)
        mask = Mask(comments)
        if a.check:
            check_text(text, mask, rel, defs, problems)
            if a.strings:
                smask = Mask(strings)
                for m in RE_LEFT.finditer(text):
                    if smask.covers(m.start(), m.end()):
                        string_notes.append("%s:%d: a string cites %r" % (rel, text.count("\n", 0, m.start()) + 1, m.group(0).strip()))
            continue
        before = sum(counts.values())
        new = rewrite(text, mask, counts, capitalise=(kind == "markdown"))
        if new != text:
            changed.append((rel, sum(counts.values()) - before))
            if not a.dry_run:
                tmp = path + ".retarget-tmp"
                with open(tmp, "w", encoding="utf-8", newline="") as f:
                    f.write(new)
                os.chmod(tmp, os.stat(path).st_mode & 0o7777)  # keep an executable script executable
                os.replace(tmp, path)

    if a.check:
        for p in problems:
            print(p)
        for s in string_notes:
            print("note: " + s)
        d, ms, me, _ = defs
        print("check: %d problem(s); docs define design §x %d, math §x %d, math (x) %d" % (len(problems), len(d), len(ms), len(me)),
              file=sys.stderr)
        return 1 if problems else 0

    for rel, k in changed:
        print("%4d  %s" % (k, rel))
    total = sum(counts.values())
    print("%s %d citation(s) in %d file(s): %s" % ("would rewrite" if a.dry_run else "rewrote", total, len(changed),
          ", ".join("%s %d" % (r, counts[r]) for r in ("SPEC §", "SPEC's", "SPEC frame", "SPEC.md", "seed eqn", "seed §", "seed_app.md", "tflite_format.md") if counts[r])))
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
