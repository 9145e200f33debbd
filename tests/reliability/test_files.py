"""The bad-input corpus, part 2: system files and data files that are wrong.

Every field of the quarter car's elements and parameters is given values of the
classes {missing, wrong type, negative, zero, NaN, inf, huge, wrong unit} and the
hostile or runaway expressions that once hung the loader; then whole files that
are not system files at all (empty, binary, not UTF-8, a device, a pipe, a
directory, a link loop, too large) and CSV data files with every defect. Each
case must be refused by the `refused` harness: exit 2, one line naming the
file and the element, parameter, line or column at fault, no file changed.
"""

from __future__ import annotations

import os

import pytest

BASE = {
    "system": '[system]\nname = "Quarter car"\noutputs = ["z"]\n',
    "parameters": '[parameters]\nm = "500 kg"\nk = "5e4 N/m"\nc = "2e3 N*s/m"\n',
    "mass": '[[elements]]\nkind = "mass"\nname = "m"\nat = "z"\n',
    "spring": '[[elements]]\nkind = "spring"\nname = "k"\nbetween = ["z", "ground"]\n',
    "damper": '[[elements]]\nkind = "damper"\nname = "c"\nbetween = ["z", "ground"]\n',
    "force": '[[elements]]\nkind = "force"\nname = "F"\nat = "z"\n',
}


def car(**changes: str) -> str:
    """The quarter car's text, with some of its tables replaced (or removed with '')."""
    parts = {**BASE, **changes}
    return "\n".join(p for p in parts.values() if p)


def parameters(**values: str) -> str:
    lines = {"m": '"500 kg"', "k": '"5e4 N/m"', "c": '"2e3 N*s/m"', **values}
    return "[parameters]\n" + "".join(f"{n} = {v}\n" for n, v in lines.items() if v)


VALUES = {  # a parameter value as written in TOML, and what the message must say
    "no value": ("{}", "no value for {n}"),
    "boolean": ("true", "must be a number or a string"),
    "array": ("[1]", "must be a number or a string"),
    "negative": ('"-5"', "must be positive"),
    "zero": ("0", "must be positive"),
    "nan": ('"nan"', "not a finite number"),
    "nan float": ("nan", "not a finite number"),
    "inf": ('"inf"', "not a finite number"),
    "inf float": ("inf", "not a finite number"),
    "huge": ('"1e400"', "not a finite number"),
    "large": ("1e300", "outside the range"),
    "tiny": ('"1e-300"', "outside the range"),
    "wrong unit": ('"3 s"', "does not fit"),
    "unknown unit": ('"3 wombats"', "unknown unit 'wombats'"),
    "no number": ('"kg"', "has no number"),
    "mixed dimensions": ('"2 kg + 3 m"', "different dimensions"),
    "division by zero": ('"1 kg / 0"', "divides by zero"),
    "expression": ('"sqrt(-1)"', "has no number"),
}
UNITS = {"m": "kg", "k": "N/m", "c": "N*s/m"}


def _value_cases():
    for name in UNITS:
        for kind, (value, needle) in VALUES.items():
            yield pytest.param(name, value, needle, id=f"{name}-{kind}")


def write(workspace, name: str, text: str | bytes) -> str:
    folder = workspace / "files"
    folder.mkdir(exist_ok=True)
    path = folder / name
    if isinstance(text, bytes):
        path.write_bytes(text)
    else:
        path.write_text(text, encoding="utf-8")
    return str(path)


@pytest.mark.parametrize(("name", "value", "needle"), list(_value_cases()))
def test_parameter_value(refused, workspace, name, value, needle):
    path = write(workspace, f"value-{name}.toml", car(parameters=parameters(**{name: value})))
    needles = [needle.format(n=name)] + ([] if "{n}" in needle else [f"'{name}'"])
    refused(["analyze", path], path, *needles)


EXPRESSIONS = {  # an element's coefficient, and what the message must say
    "negative": ("-k", None),
    "zero": ("0", "must be positive"),
    "imaginary": ("k*sqrt(-1)", "not real"),
    "complex constant": ("k*acos(2)", "not real"),
    "log of negative": ("k*log(-2)", "not real"),
    "runaway sine": ("k*sin(exp(exp(100)))", "too large to evaluate"),
    "runaway power": ("2**exp(exp(exp(100)))", "too large to evaluate"),
    "overflow": ("k*1e308*10", "outside the range"),
    "large coefficient": ("k*1e200", "outside the range"),
    "huge float": ("1e400", "not a finite number"),
    "division by zero": ("k/(1-1)", "division by zero"),
    "big power": ("k**99", "too large"),
    "code": ("__import__('os').system('true')", "only plain function names"),
    "dunder": ("__import__('os')", "unknown function '__import__'"),
    "attribute": ("k.__class__", "forbidden"),
    "unknown name": ("kk", "unknown name 'kk'"),
    "boolean": ("true", "must be an expression or a number"),
    "array": ("[1, 2]", "must be an expression or a number"),
    "empty": ('""', "empty expression"),
    "syntax": ('"k*"', "invalid syntax"),
    "comparison": ('"k > 1"', "forbidden"),
    "long": ('"' + "+".join(["k"] * 300) + '"', "too long"),
    "deep": ('"' + "sin(" * 40 + "k" + ")" * 40 + '"', "too deep"),
}


def _toml(value: str) -> str:
    return value if value[:1] in '"[' or value in ("true", "1e400") else f'"{value}"'


@pytest.mark.parametrize("field", ["spring", "damper"])
@pytest.mark.parametrize("kind", EXPRESSIONS)
def test_element_coefficient(refused, workspace, field, kind):
    value, needle = EXPRESSIONS[kind]
    name, key = ("k", "k") if field == "spring" else ("c", "c")
    if field == "damper":  # the same expression in c
        value = value.replace("kk", "cc").replace("k*", "c*").replace("k/", "c/")
        value = value.replace("-k", "-c").replace("(k)", "(c)").replace("k.", "c.")
        needle = needle and needle.replace("'kk'", "'cc'")
    table = BASE[field] + f"{key} = {_toml(value)}\n"
    path = write(workspace, f"expr-{field}.toml", car(**{field: table}))
    refused(["analyze", path], path, f"element '{name}'", *([needle] if needle else []))


NODES = {
    "missing": (None, "missing required key"),
    "number": ("42", "must be a string"),
    "array": ('["z"]', "must be a string"),
}


@pytest.mark.parametrize("kind", NODES)
def test_mass_at(refused, workspace, kind):
    value, needle = NODES[kind]
    table = '[[elements]]\nkind = "mass"\nname = "m"\n' + (f"at = {value}\n" if value else "")
    path = write(workspace, "mass-at.toml", car(mass=table))
    refused(["analyze", path], path, "element 'm'", needle)


BETWEEN = {
    "missing": (None, "missing required key 'between'"),
    "one node": ('["z"]', "must name 2 nodes"),
    "three nodes": ('["z", "ground", "z"]', "must name 2 nodes"),
    "string": ('"z"', "must be an array of names"),
    "numbers": ("[1, 2]", "must be an array of names"),
    "same node": ('["z", "z"]', "'z'"),
}


@pytest.mark.parametrize("kind", BETWEEN)
def test_spring_between(refused, workspace, kind):
    value, needle = BETWEEN[kind]
    table = '[[elements]]\nkind = "spring"\nname = "k"\n' + (
        f"between = {value}\n" if value else ""
    )
    path = write(workspace, "between.toml", car(spring=table))
    refused(["analyze", path], path, "element 'k'", needle)


TABLES = {
    "law and k": (
        {"spring": BASE["spring"] + 'k = "k"\nlaw = "k*delta"\n'},
        "element 'k'",
        "either 'law' or 'k'",
    ),
    "unknown kind": ({"mass": BASE["mass"].replace('"mass"', '"flux"')}, "m", "unknown kind"),
    "kind missing": ({"mass": BASE["mass"].replace('kind = "mass"\n', "")}, "m", "'kind'"),
    "kind number": ({"mass": BASE["mass"].replace('"mass"', "3")}, "m", "'kind'"),
    "unknown key": ({"mass": BASE["mass"] + "colour = 3\n"}, "m", "unknown key 'colour'"),
    "duplicate name": ({"damper": BASE["damper"].replace('"c"', '"k"')}, "'k'", "k"),
    "gravity parameter": (
        {"parameters": parameters(gravity='"9.81 m/s^2"')},
        "'gravity'",
        "[system]",
    ),
    "no system": ({"system": ""}, "[system]", "missing"),
    "no name": ({"system": "[system]\n"}, "[system]", "'name'"),
    "unknown output": ({"system": BASE["system"].replace('["z"]', '["y"]')}, "'y'", "output"),
    "system key at top": ({"system": "mass = 3\n" + BASE["system"]}, "'mass'", "unknown"),
    "no elements": ({"mass": "", "spring": "", "damper": "", "force": ""}, "elements", "no"),
    "elements not a table": (
        {"system": "elements = 3\n" + BASE["system"], "mass": "", "spring": "", "damper": ""}
        | {"force": ""},
        "elements",
        "expected",
    ),
    "unknown table": ({"force": BASE["force"] + "[extras]\nx = 1\n"}, "'extras'", "unknown"),
    "parameter name": ({"parameters": parameters(**{"t": '"1"'})}, "'t'", "reserved"),
    "coordinate kind": (
        {"force": BASE["force"] + '[coordinates]\nz = { kind = "sideways" }\n'},
        "z",
        "sideways",
    ),
    "unused name for input": ({"parameters": parameters(F='"3 N"')}, "'F'", "input"),
}


@pytest.mark.parametrize("kind", TABLES)
def test_table(refused, workspace, kind):
    changes, where, needle = TABLES[kind]
    path = write(workspace, "table.toml", car(**changes))
    refused(["analyze", path], path, where, needle)


def test_unbound_parameter_names_it(refused, workspace):
    path = write(workspace, "unbound.toml", car(parameters=parameters(k="{}")))
    refused(["analyze", path], path, "k")


WHOLE = {
    "empty": (b"", "[system]"),
    "binary": (bytes(range(256)) * 4, "not UTF-8"),
    "latin-1": ('[system]\nname = "Quarter car \xe9"\n'.encode("latin-1"), "not UTF-8"),
    "utf-16": (car().encode("utf-16"), "not UTF-8"),
    "BOM then junk": (b"\xef\xbb\xbfjunk", "malformed TOML"),
    "nested arrays": (b"a = " + b"[" * 5000 + b"]" * 5000, "malformed TOML"),
    "nested tables": (b"a = " + b"{b = " * 3000 + b"1" + b"}" * 3000, "malformed TOML"),
    "NUL bytes": (b"\x00" * 100, "malformed TOML"),
    "CSV instead": (b"t,x\n0,1\n", "malformed TOML"),
    "long number": (b"x = " + b"1" * 100_000, "malformed TOML"),
}


@pytest.mark.parametrize("kind", WHOLE)
@pytest.mark.parametrize("command", ["derive", "analyze"])
def test_not_a_system_file(refused, workspace, kind, command):
    text, needle = WHOLE[kind]
    path = write(workspace, "whole.toml", text)
    refused([command, path], path, needle)


SPECIAL = {
    "missing": ("{ws}/nosuch.toml", "No such file"),
    "directory": ("{ws}/folder.tex", "a directory"),
    "device": ("/dev/zero", "a character device"),
    "urandom": ("/dev/urandom", "a character device"),
    "named pipe": ("{ws}/pipe", "a named pipe"),
    "link loop": ("{ws}/loop-a.toml", "loop-a.toml"),
    "empty name": ("", "empty"),
}


@pytest.mark.parametrize("kind", SPECIAL)
@pytest.mark.parametrize("command", ["derive", "tf", "analyze", "simulate"])
def test_not_a_regular_file(refused, kind, command):
    path, needle = SPECIAL[kind]
    refused([command, path], needle)


def test_file_over_the_size_limit(refused, workspace, monkeypatch):
    monkeypatch.setenv("EOMGEN_MAX_INPUT_SIZE", "100")
    refused(["derive", "{ws}/car.toml"], "car.toml", "too large", "EOMGEN_MAX_INPUT_SIZE")


def test_size_limit_not_a_size(refused, monkeypatch):
    monkeypatch.setenv("EOMGEN_MAX_INPUT_SIZE", "lots")
    refused(["derive", "{ws}/car.toml"], "EOMGEN_MAX_INPUT_SIZE", "'lots'")


def test_list_skips_nothing_silently(refused, workspace):
    folder = workspace / "listing"
    folder.mkdir(exist_ok=True)
    (folder / "good.toml").write_text(car())
    if not os.path.lexists(folder / "loop.toml"):
        os.symlink("loop.toml", folder / "loop.toml")
    # the good file is listed on stdout, so this is checked by hand, not by `refused`
    from eomgen.cli import main

    assert main(["list", str(folder), "--json"]) == 2


CSV = {
    "empty": ("", "no header"),
    "header only": ("t,F,x\n", "data line"),
    "missing column": ("t,F\n0,1\n1,1\n", "no column 'x'"),
    "text": ("t,F,x\n0,1,0\n0.1,1,abc\n", "line 3, column 'x'"),
    "nan": ("t,F,x\n0,1,0\n0.1,1,nan\n", "not a finite number"),
    "inf": ("t,F,x\n0,1,0\n0.1,1,inf\n", "not a finite number"),
    "huge": ("t,F,x\n0,1,0\n0.1,1,1e400\n", "not a finite number"),
    "short row": ("t,F,x\n0,1,0\n0.1,1\n", "2 fields"),
    "time backwards": ("t,F,x\n0,1,0\n0.2,1,0\n0.1,1,0\n", "must increase"),
    "time repeated": ("t,F,x\n0,1,0\n0,1,0\n0.1,1,0\n", "must increase"),
    "huge field": ("t,F,x\n0,1," + "1" * 200_000 + "\n0.1,1,0\n", "line 2"),
    "NUL byte": ("t,F,x\n0,1,0\x00\n0.1,1,0\n", "line"),
}


@pytest.mark.parametrize("kind", CSV)
def test_bad_csv(refused, workspace, kind):
    path = write(workspace, "data.csv", CSV[kind][0])
    argv = ["identify", "{ws}/sdof.toml", "--data", path, "--fit", "k", "--input", "F"]
    line = refused(argv, CSV[kind][1])
    assert line.startswith("eomgen: {ws}/files/data.csv:")  # the CSV is at fault, not FILE


CSV_FILES = {
    "latin-1": ("t,F,x\n0,1,0\n0.1,1,0.5\xb5\n".encode("latin-1"), "not UTF-8"),
    "utf-16": ("t,F,x\n0,1,0\n".encode("utf-16"), "not UTF-8"),
    "binary": (bytes(range(256)), "not UTF-8"),
}


@pytest.mark.parametrize("kind", CSV_FILES)
def test_csv_not_text(refused, workspace, kind):
    path = write(workspace, "data.csv", CSV_FILES[kind][0])
    argv = ["identify", "{ws}/sdof.toml", "--data", path, "--fit", "k", "--input", "F"]
    line = refused(argv, CSV_FILES[kind][1], "CSV file")
    assert line.startswith("eomgen: {ws}/files/data.csv:")


@pytest.mark.parametrize(
    ("path", "needle"),
    [("/dev/zero", "character device"), ("{ws}/folder.csv", "directory"), ("{ws}/pipe", "pipe")],
)
def test_csv_not_a_regular_file(refused, path, needle):
    refused(["identify", "{ws}/sdof.toml", "--data", path, "--fit", "k"], needle)


def test_csv_over_the_size_limit(refused, monkeypatch):
    monkeypatch.setenv("EOMGEN_MAX_DATA_SIZE", "2k")
    argv = ["identify", "{ws}/sdof.toml", "--data", "{ws}/step.csv", "--fit", "k", "--input", "F"]
    refused(argv, "step.csv", "too large", "EOMGEN_MAX_DATA_SIZE")
