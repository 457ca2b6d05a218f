#!/usr/bin/env python3
"""The Python module's API reference, with missing docstrings as errors.

usage: python_docs.py [--html OUT_DIR]   (PYTHONPATH must reach the module)

Every public class, function, method and property of `pullbounds` must have a
docstring beyond pybind11's generated signature; each missing one is printed
and the exit status is 1. With --html, pydoc's page is written to
OUT_DIR/pullbounds.html (make docs).
"""
import inspect
import os
import pydoc
import sys


def described(obj, callable_):
    doc = (getattr(obj, "__doc__", None) or "").strip()
    if not callable_:
        return bool(doc)
    # pybind11 puts "name(args) -> type" first; a description must follow.
    lines = [l for l in doc.splitlines() if l.strip()]
    return len(lines) > 1 or (len(lines) == 1 and "(" not in lines[0].split(" ")[0])


def missing(module):
    out = []
    if not (module.__doc__ or "").strip():
        out.append(module.__name__)
    for name, obj in sorted(vars(module).items()):
        if name.startswith("_") or inspect.ismodule(obj):
            continue
        if inspect.isclass(obj):
            if not (obj.__doc__ or "").strip():
                out.append(name)
            for member, value in sorted(vars(obj).items()):
                if member.startswith("_"):
                    continue
                is_property = isinstance(value, property)
                if not (is_property or callable(value)):
                    continue
                if not described(value, callable_=not is_property):
                    out.append(f"{name}.{member}")
        elif callable(obj) and not described(obj, callable_=True):
            out.append(name)
    return out


def main(argv):
    html_dir = None
    if argv[:1] == ["--html"]:
        if len(argv) != 2:
            print("usage: python_docs.py [--html OUT_DIR]", file=sys.stderr)
            return 2
        html_dir = argv[1]
    elif argv:
        print("usage: python_docs.py [--html OUT_DIR]", file=sys.stderr)
        return 2
    import pullbounds
    gaps = missing(pullbounds)
    for g in gaps:
        print(f"python_docs: pullbounds.{g}: no docstring", file=sys.stderr)
    if html_dir:
        os.makedirs(html_dir, exist_ok=True)
        page = pydoc.html.page(pydoc.describe(pullbounds), pydoc.html.document(pullbounds, "pullbounds"))
        tmp = os.path.join(html_dir, "pullbounds.html.tmp")
        with open(tmp, "w", encoding="utf-8") as f:
            f.write(page)
        os.replace(tmp, os.path.join(html_dir, "pullbounds.html"))
    if gaps:
        return 1
    print(f"python_docs: every public name of pullbounds {pullbounds.__version__} has a docstring")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
