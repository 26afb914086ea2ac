#!/usr/bin/env python3
"""Checks the library's size rules: no source file over 500 lines, no function over 60.

Library sources are */src/*.cpp and */src/*.hpp and the public headers */include/**/*.hpp of
the module folders (tests, benchmarks, fuzzers, examples and generated code aside). A function
is a brace block at namespace or class level whose opening line holds a parameter list (not a
class, struct, enum, namespace or initialiser list); its length runs from its signature's first
line to its closing brace. Comments and string literals are skipped when counting braces.

  check_sizes.py [ROOT] [--list N]   exit 1 naming each violation; --list prints the N longest
  check_sizes.py --self-test         checks that a too long function and file are found
"""
import pathlib
import re
import sys

MODULES = ["core", "robot", "collision", "route", "scene", "fuzzy", "planner", "ompl", "cli", "python"]
MAX_FILE_LINES = 500
MAX_FUNCTION_LINES = 60
NOT_FUNCTION = re.compile(r"^\s*(template\s*<.*>\s*)?(class|struct|enum|union|namespace|extern)\b")


def strip(text):
    """Blanks comments, string and character literals (keeping newlines) so braces can be counted."""
    out, i, n = [], 0, len(text)
    while i < n:
        c = text[i]
        if text.startswith("//", i):
            j = text.find("\n", i)
            i = n if j < 0 else j
        elif text.startswith("/*", i):
            j = text.find("*/", i + 2)
            j = n if j < 0 else j + 2
            out.append(re.sub(r"[^\n]", " ", text[i:j]))
            i = j
        elif text.startswith('R"', i):
            m = re.match(r'R"([^(]*)\(', text[i:])
            end = text.find(")" + m.group(1) + '"', i) if m else -1
            j = n if end < 0 else end + len(m.group(1)) + 2
            out.append(re.sub(r"[^\n]", " ", text[i:j]))
            i = j
        elif c in "\"'":
            j = i + 1
            while j < n and text[j] != c:
                j += 2 if text[j] == "\\" else 1
            out.append(" " * (j + 1 - i))
            i = j + 1
        else:
            out.append(c)
            i += 1
    return "".join(out)


def functions(path):
    """(signature's first line, its line number, length) of each function body in the file."""
    text = strip(path.read_text())
    # Preprocessor lines end a statement.
    text = re.sub(r"(?m)^[ \t]*#.*$", ";", text)
    found, stack = [], []  # stack: (counts as a function, line of its signature)
    head, head_line, line = "", None, 1
    for c in text:
        if c == "\n":
            line += 1
        in_function = any(kind for kind, _ in stack)
        if c == "{":
            signature = " ".join(head.split())
            is_function = ("(" in signature and not NOT_FUNCTION.match(signature)
                           and not signature.endswith(("=", ",")) and not in_function)
            stack.append((is_function, head_line if head_line is not None else line))
            head, head_line = "", None
        elif c == "}":
            if stack:
                kind, start = stack.pop()
                if kind:
                    first = path.read_text().split("\n")[start - 1].strip()
                    found.append((first[:80], start, line - start + 1))
            head, head_line = "", None
        elif c == ";":
            head, head_line = "", None
        else:
            if head_line is None and not c.isspace():
                head_line = line
            head += c
    return found


def self_test():
    import tempfile
    with tempfile.TemporaryDirectory() as tmp:
        src = pathlib.Path(tmp) / "route" / "src"
        src.mkdir(parents=True)
        body = "\n".join(f"  x += {i};  // {{" for i in range(58))
        (src / "long.cpp").write_text("namespace a {\nint f(int x,\n      int y) {\n" + body + "\n}\n}\n")
        (src / "big.hpp").write_text("struct S {\n  int g() const { return 1; }\n};\n" + "// line\n" * 500)
        found = {(signature, length) for signature, _, length in functions(src / "long.cpp")}
        expected = {("int f(int x,", 61)}
        assert found == expected, found
        assert [length for *_, length in functions(src / "big.hpp")] == [1]
        assert main(["", tmp]) == 1
    print("self-test passed")
    return 0


def main(argv):
    root = pathlib.Path(argv[1] if len(argv) > 1 and not argv[1].startswith("--") else ".").resolve()
    listing = int(argv[argv.index("--list") + 1]) if "--list" in argv else 0
    sources = []
    for module in MODULES:
        for pattern in ("src/**/*.cpp", "src/**/*.hpp", "include/**/*.hpp"):
            sources += sorted((root / module).glob(pattern))
    problems, every = [], []
    for path in sources:
        relative = path.relative_to(root)
        count = path.read_text().count("\n")
        if count > MAX_FILE_LINES:
            problems.append(f"{relative}: {count} lines (at most {MAX_FILE_LINES})")
        for signature, start, length in functions(path):
            every.append((length, f"{relative}:{start}", signature))
            if length > MAX_FUNCTION_LINES:
                problems.append(f"{relative}:{start}: function of {length} lines (at most {MAX_FUNCTION_LINES}): {signature}")
    for length, where, signature in sorted(every, reverse=True)[:listing]:
        print(f"{length:4d}  {where}  {signature}")
    longest_file = max((path.read_text().count("\n"), str(path.relative_to(root))) for path in sources)
    print(f"{len(sources)} files, {len(every)} functions; longest function {max(every)[0]} lines "
          f"({max(every)[1]}), longest file {longest_file[0]} lines ({longest_file[1]})")
    for p in problems:
        print(p, file=sys.stderr)
    return 1 if problems else 0


if __name__ == "__main__":
    sys.exit(self_test() if "--self-test" in sys.argv else main(sys.argv))
