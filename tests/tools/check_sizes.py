#!/usr/bin/env python3
"""The house limits on size: no function (lambdas included) over MAX_FUNCTION lines and no file
over MAX_FILE lines in src/ and app/ (docs/developer.md). A function is measured from the line
of its opening brace to the line of its closing brace; comments and strings are ignored when
braces are matched. Prints every offender and exits 1 if there is one.

Usage: check_sizes.py [ROOT]   (default: the repository this file lives in)
"""
import pathlib
import re
import sys

MAX_FUNCTION = 80
MAX_FILE = 600
# Braces that open something other than a function body.
NOT_A_FUNCTION = re.compile(
    r"\b(if|for|while|switch|catch|do|else|try|namespace|class|struct|enum|union)\b[^;{}]*$")


def strip(text):
    """The text with comments, string and character literals blanked (newlines kept)."""
    out, i, n = [], 0, len(text)
    while i < n:
        c = text[i]
        if text.startswith("//", i):
            j = text.find("\n", i)
            j = n if j < 0 else j
            out.append(" " * (j - i))
            i = j
        elif text.startswith("/*", i):
            j = text.find("*/", i + 2)
            j = n if j < 0 else j + 2
            out.append(re.sub(r"[^\n]", " ", text[i:j]))
            i = j
        elif text.startswith('R"(', i):
            j = text.find(')"', i + 3)
            j = n if j < 0 else j + 2
            out.append(re.sub(r"[^\n]", " ", text[i:j]))
            i = j
        elif c in "\"'":
            j = i + 1
            while j < n and text[j] != c:
                j += 2 if text[j] == "\\" else 1
            out.append(" " * (min(j, n - 1) - i + 1))
            i = j + 1
        else:
            out.append(c)
            i += 1
    return "".join(out)


def functions(text):
    """(first line, line count) of every function or lambda body."""
    code = strip(text)
    stack = []  # per open brace: (is a function body, line)
    line, head = 1, ""  # head: the code since the last ; { or }
    found = []
    for c in code:
        if c == "\n":
            line += 1
        if c == "{":
            h = head.strip()
            is_function = h.endswith(")") or re.search(
                r"\)\s*(const|override|final|noexcept|mutable|->[^{]*|\s)*$", h) is not None
            is_function = is_function and not NOT_A_FUNCTION.search(h)
            is_function = is_function or re.search(r"\]\s*(\([^)]*\))?\s*(mutable)?\s*$", h)
            stack.append((bool(is_function), line))
            head = ""
        elif c == "}":
            if stack:
                is_function, start = stack.pop()
                if is_function:
                    found.append((start, line - start + 1))
            head = ""
        elif c == ";":
            head = ""
        else:
            head += c
    return found


def main():
    root = pathlib.Path(sys.argv[1] if len(sys.argv) > 1 else pathlib.Path(__file__).parents[2])
    bad = []
    for folder in ("src", "app"):
        for path in sorted((root / folder).rglob("*.[ch]pp")):
            text = path.read_text()
            rel = path.relative_to(root)
            lines = text.count("\n")
            if lines > MAX_FILE:
                bad.append(f"{rel}: {lines} lines (limit {MAX_FILE})")
            for start, count in functions(text):
                if count > MAX_FUNCTION:
                    bad.append(f"{rel}:{start}: a function of {count} lines (limit {MAX_FUNCTION})")
    for b in bad:
        print(b)
    print(f"check_sizes: {len(bad)} over the limits")
    return 1 if bad else 0


if __name__ == "__main__":
    sys.exit(main())
