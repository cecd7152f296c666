"""Puts generated tables into a markdown document, between the comments
<!-- generated: NAME begin --> and <!-- generated: NAME end -->, so that the numbers in
docs/ are the ones a validation script computed while the prose around them stays as
written."""
import os
import sys
import tempfile


def replace_blocks(path, tables):
    """Replace the text between NAME's markers in the file at path by tables[NAME]."""
    with open(path) as f:
        old = f.read()
    text = old
    for name, table in tables.items():
        begin = f"<!-- generated: {name} begin -->"
        end = f"<!-- generated: {name} end -->"
        # A missing or doubled marker would leave a table stale, or replace prose, unnoticed.
        for marker in (begin, end):
            if text.count(marker) != 1:
                sys.exit(f"{path}: needs the marker '{marker}' once, has it "
                         f"{text.count(marker)} times")
        i = text.index(begin) + len(begin)
        j = text.index(end)
        if j < i:
            sys.exit(f"{path}: '{end}' comes before '{begin}'")
        # Blank lines keep the table a markdown block of its own between the comments.
        text = text[:i] + "\n\n" + table.strip("\n") + "\n\n" + text[j:]
    if text == old:
        return
    # Write beside the document and rename, so an interrupted run never leaves half a file.
    fd, tmp = tempfile.mkstemp(dir=os.path.dirname(path) or ".", prefix=".tables-", suffix=".md")
    try:
        with os.fdopen(fd, "w") as f:
            f.write(text)
        os.chmod(tmp, os.stat(path).st_mode & 0o7777)
        os.replace(tmp, path)
    except BaseException:
        os.unlink(tmp)
        raise
