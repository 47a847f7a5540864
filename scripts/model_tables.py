#!/usr/bin/env python3
"""Write the parameter tables of docs/model.md from the parameter rows of the Rust sources.

Every parameter of the plant, the ocean and the controller is declared once in Rust, as a row
`XRow::real("name", "unit", default, |x| ...).min(..).max(..).doc("..").recon()` or
`XRow::flag("name", default, |x| ...).doc("..")` in a `const NAME: &[...] = &[ ... ];` list. This
script reads those lists (it does not compile anything), and replaces the text between

    <!-- table:NAME -->
    <!-- /table:NAME -->

in docs/model.md by a Markdown table of the list NAME: variable name, unit, default, bounds,
description and source tag.

    python3 scripts/model_tables.py           # rewrite docs/model.md
    python3 scripts/model_tables.py --check   # exit 1 (and say which) if docs/model.md is stale

tests/test_docs.py runs the check.
"""
import math
import pathlib
import re
import sys

ROOT = pathlib.Path(__file__).resolve().parent.parent
MODEL = ROOT / "docs" / "model.md"

# Where each list of rows is declared.
SOURCES = {
    "dynamics/src/params.rs": ["VEHICLE_BODY", "VEHICLE_LIMITS", "MEDIUM", "GUSTS", "WAVES",
                               "MORISON", "BUILT_IN_LOADS", "SWITCHES"],
    "dynamics/src/ocean.rs": ["OCEAN"],
    "control/src/params.rs": ["GAINS", "ATTITUDE_FILTER", "MISMATCH"],
    "control/src/trajectory.rs": ["SHAPER"],
}

CONSTS = {
    "std::f64::consts::PI": "math.pi",
    "std::f64::consts::TAU": "math.tau",
    "std::f64::consts::FRAC_PI_2": "(math.pi / 2)",
    "std::f64::consts::FRAC_PI_3": "(math.pi / 3)",
    "std::f64::consts::FRAC_PI_4": "(math.pi / 4)",
    "std::f64::consts::FRAC_PI_6": "(math.pi / 6)",
}

MARKER = re.compile(r"(<!-- table:(\w+) -->\n)(.*?)(<!-- /table:\2 -->)", re.S)


def split_args(text, start):
    """The top-level comma-separated arguments of the call whose '(' is at text[start], and the
    index just after its ')'. Strings, closures' bars and nested brackets are respected."""
    assert text[start] == "("
    args, depth, cur, i = [], 0, [], start + 1
    while i < len(text):
        ch = text[i]
        if ch == '"':
            j = i + 1
            while text[j] != '"':
                j += 2 if text[j] == "\\" else 1
            cur.append(text[i:j + 1])
            i = j + 1
            continue
        if ch in "([{":
            depth += 1
        elif ch in ")]}":
            if depth == 0:
                args.append("".join(cur).strip())
                return [a for a in args if a], i + 1
            depth -= 1
        elif ch == "," and depth == 0:
            args.append("".join(cur).strip())
            cur = []
            i += 1
            continue
        cur.append(ch)
        i += 1
    raise ValueError("unbalanced call: " + text[start:start + 80])


def unquote(s):
    assert s.startswith('"') and s.endswith('"'), s
    return s[1:-1].replace('\\"', '"').replace("\\\\", "\\")


def parse_row(line):
    """One row: a dict of name, kind, default expression, unit, bounds, display, doc, source."""
    m = re.search(r"\w+Row::(real|flag)\(", line)
    if not m:
        return None
    kind = m.group(1)
    args, i = split_args(line, m.end() - 1)
    row = {"kind": kind, "name": unquote(args[0]), "min": None, "max": None, "display": None,
           "doc": "", "source": None}
    if kind == "real":
        row["unit"], row["default"] = unquote(args[1]), args[2]
    else:
        row["unit"], row["default"] = "", args[1]
    while True:
        mm = re.match(r"\s*\.(\w+)\(", line[i:])
        if not mm:
            break
        method = mm.group(1)
        margs, i = split_args(line, i + mm.end() - 1)
        if method in ("min", "max"):
            row[method] = margs[0]
        elif method == "doc":
            row["doc"] = unquote(margs[0])
        elif method == "display":
            row["display"] = unquote(margs[0])
        elif method == "source":
            row["source"] = unquote(margs[0])
        elif method == "recon":
            row["source"] = "RECON"
        else:
            raise ValueError(f"unknown row method .{method}() in: {line.strip()}")
    return row


def read_lists():
    """{list name: (file, [rows])} and {file: text} of every list in SOURCES."""
    lists, texts = {}, {}
    for rel, names in SOURCES.items():
        text = (ROOT / rel).read_text()
        texts[rel] = text
        for name in names:
            m = re.search(r"pub const " + name + r": &\[[^\]]*\] = &\[\n(.*?)\n\];", text, re.S)
            if not m:
                raise ValueError(f"{rel}: no list {name}")
            rows = [r for r in map(parse_row, m.group(1).splitlines()) if r]
            if not rows:
                raise ValueError(f"{rel}: list {name} has no rows")
            lists[name] = (rel, rows)
    return lists, texts


def evaluate(expr, rel, lists, texts):
    """The value of a Rust constant expression of a row: literals, std's π constants, arithmetic,
    `default_of(LIST, "name")` and the file's own `const NAME: f64 = ...;`."""
    e = expr.strip()
    if e in ("true", "false"):
        return e == "true"

    def default_of(m):
        rows = lists[m.group(1)][1]
        row = next(r for r in rows if r["name"] == m.group(2))
        return repr(evaluate(row["default"], lists[m.group(1)][0], lists, texts))

    e = re.sub(r'default_of\((\w+),\s*"(\w+)"\)', default_of, e)
    for k, v in CONSTS.items():
        e = e.replace(k, v)

    def own_const(m):
        name = m.group(0)
        cm = re.search(r"const " + name + r": f64 = (.*?);", texts[rel], re.S)
        if not cm:
            raise ValueError(f"{rel}: cannot evaluate {name}")
        return "(" + repr(evaluate(cm.group(1), rel, lists, texts)) + ")"

    e = re.sub(r"\b[A-Z][A-Z0-9_]+\b", own_const, e)
    e = re.sub(r"(?<=\d)_(?=\d)", "", e)
    if not re.fullmatch(r"[0-9eE.+\-*/() \tmathpiau]*", e):
        raise ValueError(f"{rel}: cannot evaluate {expr!r}")
    return float(eval(e, {"__builtins__": {}, "math": math}))  # noqa: S307 (checked above)


def number(x):
    """A number as a table shows it: up to 6 significant digits."""
    if x == 0:
        return "0"
    return format(x, ".6g")


def pretty_expr(expr):
    """A default given by an expression, as the table names it."""
    e = expr.strip()
    m = re.fullmatch(r'default_of\((\w+),\s*"(\w+)"\)', e)
    if m:
        return f"`{m.group(2)}` of {m.group(1)}"
    e = e.replace("std::f64::consts::FRAC_PI_", "π/").replace("std::f64::consts::PI", "π")
    e = e.replace("std::f64::consts::TAU", "2π")
    return e


def cell(text):
    return text.replace("|", "\\|")


def table(rel, rows, lists, texts):
    out = ["| name | unit | default | bounds | description | source |",
           "|---|---|---|---|---|---|"]
    for r in rows:
        value = evaluate(r["default"], rel, lists, texts)
        if r["kind"] == "flag":
            default, unit, bounds = ("true" if value else "false"), "–", "–"
        else:
            unit = r["unit"]
            default = number(value)
            literal = re.fullmatch(r"-?[0-9_]+(\.[0-9_]*)?([eE][+-]?[0-9]+)?", r["default"].strip())
            if not literal:
                default += f" ({pretty_expr(r['default'])})"
            if r["display"] == "deg":
                default += f" = {number(math.degrees(value))}°"
            lo = None if r["min"] is None else number(evaluate(r["min"], rel, lists, texts))
            hi = None if r["max"] is None else number(evaluate(r["max"], rel, lists, texts))
            bounds = (f"[{lo}, {hi}]" if lo is not None and hi is not None
                      else f"≥ {lo}" if lo is not None else f"≤ {hi}" if hi is not None else "–")
        source = r["source"] if r["source"] else "–"
        out.append(f"| `{r['name']}` | {unit} | {default} | {bounds} | {cell(r['doc'])} | "
                   f"{cell(source)} |")
    return "\n".join(out) + "\n"


def render(text):
    """`text` (docs/model.md) with every marked table regenerated."""
    lists, texts = read_lists()

    def one(m):
        name = m.group(2)
        if name not in lists:
            raise ValueError(f"docs/model.md: table {name} is not a list of rows")
        rel, rows = lists[name]
        return m.group(1) + table(rel, rows, lists, texts) + m.group(4)

    return MARKER.sub(one, text)


def main(argv):
    text = MODEL.read_text()
    new = render(text)
    found = {m.group(2) for m in MARKER.finditer(text)}
    missing = sorted({n for names in SOURCES.values() for n in names} - found)
    if "--check" in argv:
        if missing:
            print(f"docs/model.md has no table of {', '.join(missing)}", file=sys.stderr)
            return 1
        if new != text:
            print("docs/model.md: the parameter tables are stale; run "
                  "python3 scripts/model_tables.py", file=sys.stderr)
            return 1
        return 0
    if missing:
        print(f"warning: docs/model.md has no table of {', '.join(missing)}", file=sys.stderr)
    if new != text:
        MODEL.write_text(new)
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
