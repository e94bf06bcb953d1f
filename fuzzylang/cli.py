"""uucv fuzzy: check, evaluate, convert and plot fuzzy systems (.fz or .fll files).

    uucv fuzzy check FILE                      parse, validate, summarize, warn
    uucv fuzzy eval FILE < in.csv > out.csv    CSV with a header naming the input variables
    uucv fuzzy eval FILE --set dY=0.3 --set RtY=1.0
    uucv fuzzy convert IN OUT                  .fz <-> .fll, chosen by the extensions
    uucv fuzzy surface FILE -o surface.png     control surface of two inputs (paper Fig. 3.5)
    uucv fuzzy plot FILE -o terms.png          membership functions (paper Fig. 3.4)

Every user error raises a :class:`fuzzylang.errors.FuzzyError` whose message starts with the file
it is about; ``uucv.cli`` prints it as one ``uucv: ...`` line and exits 2.
"""

from __future__ import annotations

import argparse
import csv
import io
import math
import sys
from pathlib import Path

from fuzzylang import model as m
from fuzzylang.cli_files import (
    FuzzyCliError,
    same_file,
    save_figure,
    stdin_text,
    write_text,
    writing_stdout,
)
from fuzzylang.errors import FuzzyError

__all__ = ["FuzzyCliError", "add_parser", "load_system", "parse_sets", "read_csv",
           "render_system", "save_system", "summary", "write_csv"]

EXTENSIONS = (".fz", ".fll")

# --------------------------------------------------------------------------- files


def _extension(path: str) -> str:
    ext = Path(path).suffix.lower()
    if ext not in EXTENSIONS:
        raise FuzzyCliError(f"{path}: unknown extension '{Path(path).suffix}' "
                            "(expected .fz or .fll)")
    return ext


def load_system(path: str, *, lenient: bool = False) -> m.System:
    """Read a .fz (fuzzylang) or .fll (fuzzylite) file; raises FuzzyError on any problem.

    ``lenient`` reads .fz files the way fuzzylite reads FLL (terms outside their range,
    outputs tested in rule conditions): what a .fz converted from FLL may need.
    """
    ext = _extension(path)
    try:
        found = Path(path).is_file()
    except OSError as exc:  # e.g. a name component over 255 bytes (ENAMETOOLONG)
        raise FuzzyCliError(f"{path}: cannot read: {exc.strerror or exc}") from None
    if not found:
        raise FuzzyCliError(f"{path}: no such file")
    if ext == ".fll":
        from fuzzylang import fll

        return fll.read(path)
    import fuzzylang

    return fuzzylang.load(path, strict=not lenient)


def render_system(system: m.System, path: str) -> str:
    """The text of ``system`` in the format of ``path``'s extension."""
    ext = _extension(path)
    try:
        if ext == ".fll":
            from fuzzylang import fll

            return fll.dumps(system)
        import fuzzylang

        return fuzzylang.dumps(system)
    except FuzzyError as exc:  # a system the format cannot express: name the file
        raise FuzzyCliError(f"{path}: {getattr(exc, 'message', exc)}") from None


def save_system(system: m.System, path: str) -> None:
    """Write a System as .fz or .fll, chosen by the extension of ``path`` (atomically)."""
    write_text(path, render_system(system, path))


def reread(text: str, path: str) -> m.System:
    """Read back ``text`` written for ``path`` exactly as ``uucv fuzzy check path`` would, and
    compile it; raises the reader's or the engine's FuzzyError."""
    import fuzzylang

    if _extension(path) == ".fll":
        from fuzzylang import fll

        system = fll.loads(text, source=path)
    else:
        system = fuzzylang.loads(text, source=path)
    fuzzylang.compile(system)
    return system


def _compile(system: m.System, path: str):
    """The compiled engine; engine errors are prefixed with the file they come from."""
    import fuzzylang

    try:
        return fuzzylang.compile(system)
    except FuzzyError as exc:
        text = str(exc)
        raise FuzzyCliError(text if text.startswith(path) else f"{path}: {text}") from None


# --------------------------------------------------------------------------- check


def summary(system: m.System) -> list[str]:
    """Human-readable lines: kind, variables with ranges and terms, rule count."""
    lines = [f"system {system.name} ({system.kind}): {len(system.inputs)} inputs, "
             f"{len(system.outputs)} outputs, {len(system.rules)} rules in "
             f"{len(system.blocks)} block(s)"]
    for kind, variables in (("input", system.inputs), ("output", system.outputs)):
        for v in variables:
            unit = f" {v.unit}" if v.unit else ""
            names = " ".join(t.name for t in v.terms)
            lines.append(f"  {kind:6} {v.name} in [{v.lo:g}, {v.hi:g}]{unit}: "
                         f"{len(v.terms)} terms ({names})")
    return lines


def cmd_check(args: argparse.Namespace) -> int:
    from fuzzylang import checks

    system = load_system(args.file, lenient=args.lenient)
    engine = _compile(system, args.file)  # compile errors are errors, not warnings
    warnings = checks.check(system, engine=engine)
    out = sys.stdout
    with writing_stdout():
        for line in summary(system):
            print(line, file=out)
        for w in warnings:
            print(w.format(args.file), file=out)
        print(f"{len(warnings)} warning(s)" if warnings else "ok: no warnings", file=out)
    return 1 if (warnings and args.strict) else 0


# --------------------------------------------------------------------------- eval


def _number(text: str, where: str) -> float:
    try:
        return float(text)
    except ValueError:
        shown = text if len(text) <= 40 else f"{text[:37]}..."
        raise FuzzyCliError(f"{where}: expected a number, got '{shown}'") from None


def parse_sets(system: m.System, sets: list[str], path: str):
    """``--set NAME=VALUE`` flags -> float[1, n_in] in declaration order."""
    import numpy as np

    values: dict[str, float] = {}
    for item in sets:
        name, sep, value = item.partition("=")
        name = name.strip()
        if not sep:
            raise FuzzyCliError(f"{path}: --set {item}: expected NAME=VALUE")
        if name not in system.input_names:
            raise FuzzyCliError(f"{path}: --set {item}: unknown input variable '{name}' "
                                f"(inputs: {', '.join(system.input_names)}){_hint(name, system)}")
        _once(name, values, item, path)
        values[name] = _number(value.strip(), f"{path}: --set {name}")
    missing = [n for n in system.input_names if n not in values]
    if missing:
        raise FuzzyCliError(f"{path}: --set: missing input variable(s) {', '.join(missing)}")
    return np.array([[values[n] for n in system.input_names]], dtype=float)


def _once(name: str, seen: dict, item: str, path: str) -> None:
    """A second ``--set`` of the same input is an error, not a silent override."""
    if name in seen:
        raise FuzzyCliError(f"{path}: --set {item}: input '{name}' is already set "
                            f"(to {seen[name]:g}); give each input once")


def _hint(name: str, system: m.System) -> str:
    from fuzzylang.errors import did_you_mean

    return did_you_mean(name, system.input_names)


def _csv_rows(text: str, source: str) -> list[list[str]]:
    """The non-blank rows of CSV ``text``; a malformed one (a field beyond the csv module's
    limit of 131,072 characters, a NUL) is a one-line error naming its line."""
    reader = csv.reader(io.StringIO(text))
    rows = []
    try:
        for row in reader:
            if any(c.strip() for c in row):
                rows.append(row)
    except csv.Error as exc:
        raise FuzzyCliError(f"{source}: line {reader.line_num}: malformed CSV: {exc}") from None
    return rows


def read_csv(system: m.System, text: str, path: str, source: str = "<stdin>"):
    """CSV text with a header naming every input variable -> float[N, n_in]."""
    import numpy as np

    text = text.removeprefix("\ufeff")  # spreadsheet exports
    rows = _csv_rows(text, source)
    if not rows:
        raise FuzzyCliError(f"{source}: empty CSV; expected a header naming the inputs "
                            f"{', '.join(system.input_names)}")
    header = [h.strip() for h in rows[0]]
    unknown = [h for h in header if h not in system.input_names]
    missing = [n for n in system.input_names if n not in header]
    if unknown or missing or len(set(header)) != len(header):
        problem = (f"unknown column(s) {', '.join(unknown)}" if unknown else
                   f"missing column(s) {', '.join(missing)}" if missing else "repeated columns")
        raise FuzzyCliError(f"{source}: CSV header: {problem} (the inputs of {path} are "
                            f"{', '.join(system.input_names)})")
    order = [header.index(n) for n in system.input_names]
    x = np.empty((len(rows) - 1, len(order)))
    for i, row in enumerate(rows[1:]):
        if len(row) != len(header):
            raise FuzzyCliError(f"{source}: row {i + 2}: expected {len(header)} values, "
                                f"got {len(row)}")
        for j, col in enumerate(order):
            x[i, j] = _number(row[col].strip(), f"{source}: row {i + 2}, column '{header[col]}'")
    return x


def _fmt(v: float) -> str:
    return "nan" if math.isnan(v) else repr(float(v))


def write_csv(system: m.System, x, y, out) -> None:
    """Inputs then outputs, one row per input row (like fuzzylite's FLD tables)."""
    writer = csv.writer(out, lineterminator="\n")
    writer.writerow([*system.input_names, *system.output_names])
    for xi, yi in zip(x, y, strict=True):
        writer.writerow([_fmt(v) for v in (*xi, *yi)])


def cmd_eval(args: argparse.Namespace) -> int:
    from fuzzylang.engine import infer, infer_stream

    system = load_system(args.file, lenient=args.lenient)
    engine = _compile(system, args.file)
    if args.set:
        x = parse_sets(system, args.set, args.file)
    else:
        x = read_csv(system, stdin_text(), args.file)
    # Rows are consecutive steps, as in fuzzylite's FLD: lock-previous carries between them.
    stateful = any(v.lock_previous for v in system.outputs)
    y = infer_stream(engine, x) if stateful else infer(engine, x)
    with writing_stdout():
        write_csv(system, x, y, sys.stdout)
    return 0


# --------------------------------------------------------------------------- convert / plots


def cmd_convert(args: argparse.Namespace) -> int:
    """Convert, then read the result back as ``check`` would: refuse what it would reject."""
    _extension(args.output)
    system = load_system(args.input, lenient=args.lenient)
    if same_file(args.input, args.output):
        raise FuzzyCliError(f"{args.output}: is the input file {args.input}; converting onto "
                            "the source would overwrite it (and drop its comments): choose "
                            "another output")
    _compile(system, args.input)
    text = render_system(system, args.output)
    try:
        reread(text, args.output)
    except FuzzyError as exc:
        why = getattr(exc, "message", None) or str(exc).splitlines()[0]
        raise FuzzyCliError(f"{args.input}: not converted: `uucv fuzzy check` would reject "
                            f"the {Path(args.output).suffix} file: {why}") from None
    write_text(args.output, text)
    print(f"wrote {args.output}", file=sys.stderr)
    return 0


def _png(path: str) -> str:
    if Path(path).suffix.lower() not in (".png", ".svg", ".pdf"):
        raise FuzzyCliError(f"{path}: unknown image extension (expected .png, .svg or .pdf)")
    return path


def cmd_surface(args: argparse.Namespace) -> int:
    from fuzzylang import plotting

    system = load_system(args.file, lenient=args.lenient)
    fixed = {}
    for item in args.set or []:
        name, _, value = item.partition("=")
        name = name.strip()
        if name not in system.input_names:
            raise FuzzyCliError(f"{args.file}: --set {item}: unknown input variable '{name}'"
                                f"{_hint(name, system)}")
        _once(name, fixed, item, args.file)
        fixed[name] = _number(value, f"{args.file}: --set {name}")
    fig = plotting.surface_figure(system, _compile(system, args.file), x_name=args.x,
                                  y_name=args.y, output=args.output, fixed=fixed,
                                  points=args.points, path=args.file)
    save_figure(fig, _png(args.out))
    print(f"wrote {args.out}", file=sys.stderr)
    return 0


def cmd_plot(args: argparse.Namespace) -> int:
    from fuzzylang import plotting

    system = load_system(args.file, lenient=args.lenient)
    fig = plotting.terms_figure(system)
    save_figure(fig, _png(args.out))
    print(f"wrote {args.out}", file=sys.stderr)
    return 0


# --------------------------------------------------------------------------- parser


def _common(p: argparse.ArgumentParser) -> None:
    p.add_argument("--lenient", action="store_true",
                   help="read .fz files as fuzzylite reads FLL (terms outside their range, "
                        "outputs in rule conditions)")


def add_parser(subparsers) -> None:
    """Register ``uucv fuzzy`` and its sub-commands."""
    fuzzy = subparsers.add_parser("fuzzy", help="check, evaluate, convert and plot fuzzy systems",
                                  description=__doc__.split("\n\nEvery")[0],
                                  formatter_class=argparse.RawDescriptionHelpFormatter)
    sub = fuzzy.add_subparsers(dest="fuzzy_command", metavar="COMMAND",
                               parser_class=type(fuzzy))
    sub.required = True

    p = sub.add_parser("check", help="parse, validate and warn about a rule file")
    p.add_argument("file", help=".fz or .fll file")
    p.add_argument("--strict", action="store_true", help="exit 1 when there are warnings")
    _common(p)
    p.set_defaults(func=cmd_check)

    p = sub.add_parser("eval", help="evaluate CSV rows from stdin, or one --set point")
    p.add_argument("file", help=".fz or .fll file")
    p.add_argument("--set", action="append", metavar="NAME=VALUE",
                   help="an input value (repeat for every input); stdin is not read")
    _common(p)
    p.set_defaults(func=cmd_eval)

    p = sub.add_parser("convert", help="convert between .fz and .fll (by extension)")
    p.add_argument("input", help="source .fz or .fll file")
    p.add_argument("output", help="destination .fz or .fll file")
    _common(p)
    p.set_defaults(func=cmd_convert)

    p = sub.add_parser("surface", help="plot the control surface over two inputs")
    p.add_argument("file", help=".fz or .fll file")
    p.add_argument("-o", "--out", required=True, metavar="IMAGE", help="output .png/.svg/.pdf")
    p.add_argument("--x", help="input on the x axis (default: the first input)")
    p.add_argument("--y", help="input on the y axis (default: the second input)")
    p.add_argument("--output", help="output variable (default: the first output)")
    p.add_argument("--set", action="append", metavar="NAME=VALUE",
                   help="value of an input not on the axes (default: the middle of its range)")
    p.add_argument("--points", type=int, default=101, help="grid points per axis (default 101)")
    _common(p)
    p.set_defaults(func=cmd_surface)

    p = sub.add_parser("plot", help="plot the membership functions of every variable")
    p.add_argument("file", help=".fz or .fll file")
    p.add_argument("-o", "--out", required=True, metavar="IMAGE", help="output .png/.svg/.pdf")
    _common(p)
    p.set_defaults(func=cmd_plot)
