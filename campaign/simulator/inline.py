"""The generated loop's calls of the functions marked ``inline`` replaced with their bodies.

numba compiles each function it calls apart, and LLVM then keeps a call to any function with
a loop in it: the elastic column's step and the turbine's piecewise polynomial. Such a call
costs more than its arithmetic: the loop's live values are saved around it, its parameters
are passed through memory, and its loops cannot be unrolled or vectorised with the loop's
own values. :func:`inline_calls` writes the marked function's source into the loop instead,
so the loop runs the very source that ``campaign.model``'s tests check:

- the call must be a statement of its own, ``x = f(...)``, ``a, b = f(...)`` or ``f(...)``;
- the function's parameters are plain positional ones, and its only ``return`` is its last
  statement;
- its local names get the suffix ``__<n>`` (one per call site), so they cannot clash with the
  loop's; an argument that is not a plain name or constant, or whose parameter the body
  assigns to, is bound to such a local first;
- the module globals it reads (constants, ``np``, other functions) are imported under
  aliases; a marked function that it calls as a statement is inlined in turn.

The arithmetic is the function's, operation for operation, so the loop's results are the
same floats as with the calls.
"""

from __future__ import annotations

import ast
import builtins
import copy
import importlib
import inspect
import itertools
import textwrap
import types
from collections.abc import Callable

from ..model.jit import is_inline


class InlineError(ValueError):
    """A marked function whose source cannot be written into the loop."""


def _definition(function: Callable) -> ast.FunctionDef:
    tree = ast.parse(textwrap.dedent(inspect.getsource(function)))
    node = tree.body[0]
    name = f"{function.__module__}.{function.__name__}"
    if not isinstance(node, ast.FunctionDef):
        raise InlineError(f"{name}: not a plain function definition")
    a = node.args
    if a.posonlyargs or a.vararg or a.kwonlyargs or a.kwarg or a.defaults:
        raise InlineError(f"{name}: only plain positional parameters can be inlined")
    body = list(node.body)
    if body and isinstance(body[0], ast.Expr) and isinstance(body[0].value, ast.Constant):
        body = body[1:]  # the docstring
    returns = [n for n in ast.walk(ast.Module(body=body, type_ignores=[]))
               if isinstance(n, ast.Return)]
    if any(r is not body[-1] for r in returns):
        raise InlineError(f"{name}: a return before the last statement cannot be inlined")
    for n in ast.walk(ast.Module(body=body, type_ignores=[])):
        if isinstance(n, ast.Global | ast.Nonlocal | ast.FunctionDef | ast.Lambda | ast.Yield):
            raise InlineError(f"{name}: {type(n).__name__} cannot be inlined")
    node.body = body
    return node


class _Inliner:
    """One generated module's inlining: the aliases of the globals that inlined bodies read."""

    def __init__(self):
        self.imports: dict[str, str] = {}  # alias -> import line
        self._count = itertools.count()

    def _alias(self, function: Callable, name: str) -> str:
        value = function.__globals__[name]
        if isinstance(value, types.ModuleType):
            alias = f"{value.__name__.replace('.', '_')}__module"
            line = f"import {value.__name__} as {alias}"
        else:
            tail = function.__module__.rsplit(".", 1)[-1]
            alias = f"{name}__{tail}"
            line = f"from {function.__module__} import {name} as {alias}"
        if self.imports.setdefault(alias, line) != line:
            raise InlineError(f"{function.__module__}.{name}: alias {alias} is taken")
        return alias

    def expand(self, function: Callable, args: list[ast.expr],
               targets: ast.expr | None) -> list[ast.stmt]:
        """The statements of ``targets = function(*args)``, its body written out."""
        node = _definition(function)
        params = [a.arg for a in node.args.args]
        where = f"{function.__module__}.{function.__name__}"
        if len(args) != len(params):
            raise InlineError(f"{where}: called with {len(args)} arguments, takes {len(params)}")
        tag = next(self._count)
        stored = {n.id for n in ast.walk(node) if isinstance(n, ast.Name)
                  and isinstance(n.ctx, ast.Store)}
        names: dict[str, ast.expr] = {}
        prelude: list[ast.stmt] = []
        for p, a in zip(params, args, strict=True):
            if p in stored or not isinstance(a, ast.Name | ast.Constant):
                local = f"{p}__{tag}"
                prelude.append(ast.Assign(targets=[ast.Name(local, ast.Store())], value=a))
                names[p] = ast.Name(local, ast.Load())
            else:
                names[p] = a
        for n in stored - set(params):
            names[n] = ast.Name(f"{n}__{tag}", ast.Load())
        inner: dict[str, Callable] = {}  # the aliases of marked functions it calls

        inliner = self

        class Rename(ast.NodeTransformer):
            def visit_Name(self, n):
                if n.id in names:
                    given = names[n.id]
                    new = (ast.Name(given.id, n.ctx) if isinstance(given, ast.Name)
                           else copy.deepcopy(given))
                    return ast.copy_location(new, n)
                if n.id in function.__globals__:
                    alias = inliner._alias(function, n.id)
                    value = function.__globals__[n.id]
                    if callable(value) and is_inline(value):
                        inner[alias] = value
                    return ast.copy_location(ast.Name(alias, n.ctx), n)
                if not hasattr(builtins, n.id):
                    raise InlineError(f"{where}: name {n.id!r} is not defined")
                return n

        body = [Rename().visit(s) for s in node.body]
        if body and isinstance(body[-1], ast.Return):
            value = body.pop().value
            if targets is not None:
                body.append(ast.Assign(targets=[targets], value=value))
        elif targets is not None:
            raise InlineError(f"{where}: returns nothing, and its call is assigned")
        out = prelude + self.statements(body, inner)
        return [ast.fix_missing_locations(s) for s in out]

    def statements(self, body: list[ast.stmt], known: dict[str, Callable]) -> list[ast.stmt]:
        """``body`` with every statement call of a function in ``known`` (by name) inlined."""
        out = []
        for s in body:
            call = _statement_call(s, known)
            if call is None:
                for field in ("body", "orelse"):
                    if isinstance(getattr(s, field, None), list):
                        setattr(s, field, self.statements(getattr(s, field), known))
                out.append(s)
            else:
                function, args, targets = call
                out.extend(self.expand(function, args, targets))
        return out


def _statement_call(s: ast.stmt, known: dict[str, Callable]):
    """``(function, args, targets)`` if ``s`` is a statement call of a function in ``known``."""
    if isinstance(s, ast.Assign) and len(s.targets) == 1:
        value, targets = s.value, s.targets[0]
    elif isinstance(s, ast.Expr):
        value, targets = s.value, None
    else:
        return None
    if (isinstance(value, ast.Call) and isinstance(value.func, ast.Name)
            and value.func.id in known and not value.keywords):
        return known[value.func.id], list(value.args), targets
    return None


def _imported(tree: ast.Module) -> dict[str, Callable]:
    """The module's ``from X import f [as g]`` functions that are marked inline, by name."""
    found = {}
    for node in tree.body:
        if isinstance(node, ast.ImportFrom) and node.module and node.level == 0:
            module = importlib.import_module(node.module)
            for a in node.names:
                value = getattr(module, a.name, None)
                if callable(value) and is_inline(value):
                    found[a.asname or a.name] = value
    return found


def inline_calls(text: str) -> str:
    """The module source ``text`` with each line that is a statement call of a marked
    function (imported with ``from X import f``) replaced with the function's body.

    Only single-line statements are considered; the rest of the text is kept as it is. A
    comment before each inlined body names the call it replaces.
    """
    tree = ast.parse(text)
    known = _imported(tree)
    if not known:
        return text
    inliner = _Inliner()
    lines = []
    for line in text.splitlines():
        stripped = line.strip()
        call = None
        if stripped and not stripped.startswith("#"):
            try:
                parsed = ast.parse(stripped).body
            except SyntaxError:  # a line of a compound statement (if ...:, else:)
                parsed = []
            if len(parsed) == 1:
                call = _statement_call(parsed[0], known)
        if call is None:
            lines.append(line)
            continue
        indent = line[: len(line) - len(line.lstrip())]
        lines.append(f"{indent}# inlined: {stripped}")
        for s in inliner.expand(*call):
            lines.extend(indent + x for x in ast.unparse(s).splitlines())
    imports = sorted(inliner.imports.values())
    # the aliases go after the module's own imports (the header's lines are not replaced)
    at = max((n.end_lineno for n in tree.body if isinstance(n, ast.Import | ast.ImportFrom)),
             default=0)
    return "\n".join(lines[:at] + imports + lines[at:]) + "\n"
