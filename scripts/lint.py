#!/usr/bin/env python3
"""Checks what review would otherwise check by eye:

1. every C++ file of the repository is formatted by its .clang-format
   (clang-format --dry-run --Werror);
2. no function in core/ or filters/ is longer than --max-lines (100) lines,
   and the longest ones are listed (--report N).

  scripts/lint.py [--max-lines 100] [--report 5] [--no-format]

Function lengths are measured on the source with comments and strings
blanked: a function is a brace block at namespace or class scope whose
header ends with ')' (optionally followed by const/override/noexcept/final,
or a constructor's initialiser list). Exit status 1 on any finding.
"""
import argparse
import os
import re
import shutil
import subprocess
import sys

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
SOURCES = ("core", "filters", "tests", "bench")
SIZED = ("core", "filters")
EXTENSIONS = (".h", ".cpp", ".cxx", ".hpp")
FUNCTION_HEADER = re.compile(
    r"\)\s*(const|override|final|noexcept|mutable|\s)*(->\s*[\w:<>,\s*&]+)?$|"
    r"\)\s*:\s*[\w:]+[({].*[)}]$", re.S)


def cxx_files(folders):
    for folder in folders:
        for base, dirs, files in os.walk(os.path.join(ROOT, folder)):
            dirs[:] = [d for d in dirs if d not in ("results", "corpus")]
            for name in sorted(files):
                if name.endswith(EXTENSIONS):
                    yield os.path.join(base, name)


def blank_comments_and_strings(text):
    """The text with comments, string and character literals replaced by
    spaces (newlines kept, so line numbers stay)."""
    pattern = re.compile(r'//[^\n]*|/\*.*?\*/|"(\\.|[^"\\\n])*"|\'(\\.|[^\'\\\n])*\'', re.S)
    return pattern.sub(lambda m: re.sub(r"[^\n]", " ", m.group(0)), text)


def functions(path):
    """(name, first line, line count) of every function body in the file."""
    text = blank_comments_and_strings(open(path, encoding="utf-8").read())
    text = re.sub(r"^\s*#.*$", "", text, flags=re.M)  # preprocessor lines
    found, stack, header_start = [], [], 0
    for i, c in enumerate(text):
        if c == "{":
            header = text[header_start:i].strip()
            inside_function = any(entry[0] == "function" for entry in stack)
            kind = "block"
            if not inside_function and FUNCTION_HEADER.search(header):
                kind = "function"
            stack.append((kind, i, header))
            header_start = i + 1
        elif c == "}":
            if stack:
                kind, start, header = stack.pop()
                if kind == "function":
                    name = re.search(r"([\w:~]+)\s*\(", header)
                    first = text.count("\n", 0, start) + 1
                    last = text.count("\n", 0, i) + 1
                    found.append((name.group(1) if name else "?", first, last - first + 1))
            header_start = i + 1
        elif c == ";":
            header_start = i + 1
    return found


def check_format():
    exe = shutil.which("clang-format")
    if not exe:
        print("lint: clang-format is not installed")
        return 1
    files = list(cxx_files(SOURCES))
    out = subprocess.run([exe, "--dry-run", "--Werror", "--style=file"] + files,
                         capture_output=True, text=True)
    bad = sorted({line.split(":")[0] for line in out.stderr.splitlines()
                  if ": error:" in line})
    for path in bad:
        print("lint: not clang-formatted: %s" % os.path.relpath(path, ROOT))
    return 1 if bad or out.returncode not in (0, 1) else 0


def check_sizes(max_lines, report):
    everything = []
    for path in cxx_files(SIZED):
        for name, line, length in functions(path):
            everything.append((length, os.path.relpath(path, ROOT), line, name))
    everything.sort(reverse=True)
    for length, path, line, name in everything[:report]:
        print("lint: %4d lines  %s:%d  %s" % (length, path, line, name))
    long = [f for f in everything if f[0] > max_lines]
    for length, path, line, name in long:
        print("lint: %s:%d: %s is %d lines, more than %d" % (path, line, name, length, max_lines))
    return 1 if long else 0


def main():
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--max-lines", type=int, default=100)
    p.add_argument("--report", type=int, default=5, help="list the N longest functions")
    p.add_argument("--no-format", action="store_true", help="skip the clang-format check")
    a = p.parse_args()
    status = check_sizes(a.max_lines, a.report)
    if not a.no_format:
        status |= check_format()
    print("lint: %s" % ("ok" if status == 0 else "FAILED"))
    return status


if __name__ == "__main__":
    sys.exit(main())
