"""Shape of the package (found with ast): small modules, short functions, no private
attributes read across objects, errors from the one exception tree."""
from __future__ import annotations

import ast
from pathlib import Path

PACKAGE = Path(__file__).resolve().parents[1] / "robot_pip_planner"

#: Most lines a module of the package may have.
MAX_MODULE_LINES = 450

#: Most lines of a function's body (its docstring not counted).
MAX_FUNCTION_LINES = 50


def body_lines(fn: ast.FunctionDef | ast.AsyncFunctionDef) -> int:
    """Lines from the first statement after the docstring to the function's end."""
    body = fn.body
    first = body[0]
    if isinstance(first, ast.Expr) and isinstance(first.value, ast.Constant) and isinstance(first.value.value, str):
        start = first.end_lineno + 1 if len(body) > 1 else fn.end_lineno + 1
    else:
        start = first.lineno
    return max(0, (fn.end_lineno or start) - start + 1)


def functions(path: Path):
    for node in ast.walk(ast.parse(path.read_text(), str(path))):
        if isinstance(node, (ast.FunctionDef, ast.AsyncFunctionDef)):
            yield node


def test_modules_are_small():
    sizes = {p.relative_to(PACKAGE.parent): len(p.read_text().splitlines()) for p in PACKAGE.rglob("*.py")}
    big = {str(p): n for p, n in sizes.items() if n > MAX_MODULE_LINES}
    assert sizes and not big, f"modules over {MAX_MODULE_LINES} lines: {big}"


def test_functions_are_short():
    long = [f"{p.relative_to(PACKAGE.parent)}:{fn.lineno} {fn.name} ({body_lines(fn)} lines)"
            for p in sorted(PACKAGE.rglob("*.py")) for fn in functions(p) if body_lines(fn) > MAX_FUNCTION_LINES]
    assert not long, f"functions over {MAX_FUNCTION_LINES} lines: {long}"


def test_body_lines_skips_the_docstring():
    (fn,) = ast.parse('def f():\n    """Doc."""\n    a = 1\n    return a\n').body
    assert isinstance(fn, ast.FunctionDef) and body_lines(fn) == 2


#: Private names read on something else than ``self``/``cls`` that are public API: the
#: namedtuple methods, argparse's subparsers type, and overrides calling ``super()``.
PUBLIC_PRIVATES = {"_replace", "_asdict", "_fields", "_make", "_SubParsersAction"}


def _reads_a_private(node: ast.AST) -> bool:
    if not (isinstance(node, ast.Attribute) and node.attr.startswith("_") and not node.attr.startswith("__")):
        return False
    owner = node.value
    if node.attr in PUBLIC_PRIVATES or (isinstance(owner, ast.Call) and ast.unparse(owner.func) == "super"):
        return False
    return not (isinstance(owner, ast.Name) and owner.id in ("self", "cls", "other"))


def test_no_module_reads_another_objects_private_attributes():
    found = [f"{p.relative_to(PACKAGE.parent)}:{node.lineno} {ast.unparse(node)}"
             for p in PACKAGE.rglob("*.py") for node in ast.walk(ast.parse(p.read_text(), str(p)))
             if _reads_a_private(node)]
    assert not found, "private attributes read from outside their object: " + ", ".join(found)


#: Built-in exceptions the package must not raise: its errors come from
#: :mod:`robot_pip_planner.errors` (``AssertionError`` guards bugs, ``IndexError`` is the
#: sequence protocol, ``NotImplementedError`` marks abstract methods).
FOREIGN_ERRORS = {"ValueError", "TypeError", "RuntimeError", "KeyError", "LookupError", "ArithmeticError",
                  "Exception"}


def test_errors_come_from_the_exception_tree():
    found = []
    for p in PACKAGE.rglob("*.py"):
        for node in ast.walk(ast.parse(p.read_text(), str(p))):
            if isinstance(node, ast.Raise) and node.exc is not None:
                exc = node.exc.func if isinstance(node.exc, ast.Call) else node.exc
                if isinstance(exc, ast.Name) and exc.id in FOREIGN_ERRORS:
                    found.append(f"{p.relative_to(PACKAGE.parent)}:{node.lineno} {exc.id}")
    assert not found, "raise an error of robot_pip_planner.errors instead: " + ", ".join(found)
