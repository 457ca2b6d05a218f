#!/usr/bin/env python3
"""The README's quick start and examples/ run as written, with the output the
README shows (numbers compared loosely: each number the README prints must
appear, in order, in the real output within 1e-3 relative; "..." marks digits
left out).

usage: examples_test.py BUILD_DIR SOURCE_DIR WORK_DIR

- every ```sh command of the README's "Quick start" runs from WORK_DIR (which
  links build/, tables/ and configs/ of the source and build trees), and the
  '# ' lines under it are its expected output;
- the C++ examples are built against the installed package (cmake --install
  into WORK_DIR/prefix, then examples/ as an outside project) and run; the
  README's C++ block's '// ' output line is load_table's;
- the README's Python block runs as a script against the installed module,
  its '# ' trailing comments are what each print shows;
- examples/python/*.py run and say what they promise.
"""
import glob
import os
import re
import shutil
import subprocess
import sys

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "support"))
from checks import Checks  # noqa: E402

NUMBER = re.compile(r"[-+]?(?:\d+\.\d*|\.\d+|\d+)(?:[eE][-+]?\d+)?(\.\.\.)?")
checks = Checks()
check = checks.expect


def numbers(text):
    out = []
    for m in NUMBER.finditer(text):
        token = m.group(0)
        truncated = token.endswith("...")
        out.append((float(token.rstrip(".")) if not truncated else float(token[:-3]), truncated, token))
    return out


def loosely_matches(expected_text, actual_text):
    """Every number of expected_text appears in actual_text, in order."""
    want = numbers(expected_text)
    have = [v for v, _, _ in numbers(actual_text)]
    i = 0
    for value, truncated, token in want:
        while i < len(have):
            got = have[i]
            i += 1
            if truncated:
                digits = token[:-3]
                decimals = len(digits.split(".")[1]) if "." in digits else 0
                ok = abs(got - value) <= 1.01 * 10 ** (-decimals)
            else:
                ok = abs(got - value) <= 1e-3 * max(1.0, abs(value))
            if ok:
                break
        else:
            return f"expected {token} (from {expected_text.strip()!r}) not found in order in {actual_text.strip()!r}"
    return None


def run(cmd, cwd, env=None, what=None, fatal=False):
    r = subprocess.run(cmd, cwd=cwd, env=env, capture_output=True, text=True, timeout=600,
                       shell=isinstance(cmd, str))
    check(r.returncode == 0, f"{what or cmd}: exit {r.returncode}\n{r.stdout}\n{r.stderr}")
    if fatal and r.returncode != 0:
        sys.exit(f"examples_test: {what} failed; nothing else can run")
    return r.stdout + r.stderr


def readme_blocks(readme):
    """(language, lines) of each fenced block of the Quick start section."""
    section = readme.split("## Quick start", 1)[1].split("\n## ", 1)[0]
    return re.findall(r"```(\w+)\n(.*?)```", section, flags=re.S)


def main():
    build, source, work = (os.path.abspath(a) for a in sys.argv[1:4])
    shutil.rmtree(work, ignore_errors=True)
    os.makedirs(work)
    for name, target in (("build", build), ("tables", f"{source}/tables"), ("configs", f"{source}/configs"),
                         ("tools", f"{source}/tools"), ("examples", f"{source}/examples")):
        os.symlink(target, f"{work}/{name}")
    with open(f"{source}/README.md", encoding="utf-8") as f:
        blocks = readme_blocks(f.read())
    check(len(blocks) >= 5, f"README quick start: {len(blocks)} code blocks, expected >= 5")

    # Install, then the C++ examples as an outside project.
    prefix = f"{work}/prefix"
    run(["cmake", "--install", build, "--prefix", prefix], work, what="cmake --install", fatal=True)
    run(["cmake", "-S", f"{source}/examples", "-B", f"{work}/examples-build", f"-DCMAKE_PREFIX_PATH={prefix}"], work,
        what="configure examples/", fatal=True)
    run(["cmake", "--build", f"{work}/examples-build"], work, what="build examples/", fatal=True)
    site = glob.glob(f"{prefix}/lib/python3*/*-packages")
    env = dict(os.environ, PYTHONPATH=site[0] if site else "", MPLBACKEND="Agg")
    check(bool(site), "cmake --install put no Python package under lib/python3*/*-packages")

    shell_commands = 0
    for lang, body in blocks:
        if lang == "sh":
            # Commands (with their continuation lines), each followed by its '# ' expected output.
            command, expected = [], []
            items = []
            for line in body.splitlines():
                if line.startswith("#"):
                    expected.append(line[1:])
                    continue
                if not command or not command[-1].endswith("\\"):
                    if command:
                        items.append((" ".join(c.rstrip("\\") for c in command), "\n".join(expected)))
                    command, expected = [line], []
                else:
                    command.append(line)
            if command:
                items.append((" ".join(c.rstrip("\\") for c in command), "\n".join(expected)))
            for cmd, want in items:
                shell_commands += 1
                out = run(cmd, work, env=env)
                if want:
                    problem = loosely_matches(want, out)
                    check(problem is None, f"README `{cmd[:60]}...`: {problem}")
        elif lang == "cpp":
            want = "\n".join(l.split("//", 1)[1] for l in body.splitlines() if l.startswith("//"))
            out = run([f"{work}/examples-build/load_table"], work, what="examples/cpp/load_table")
            problem = loosely_matches(want, out)
            check(problem is None, f"README C++ block vs examples/cpp/load_table: {problem}")
        elif lang == "python":
            script = f"{work}/readme_block.py"
            with open(script, "w", encoding="utf-8") as f:
                f.write(body)
            out = run(["/usr/bin/python3", script], work, env=env, what="README Python block")
            want = "\n".join(l.split("#", 1)[1] for l in body.splitlines() if "print(" in l and "#" in l)
            problem = loosely_matches(want, out)
            check(problem is None, f"README Python block: {problem}")
    check(shell_commands >= 3, f"README quick start: {shell_commands} shell commands, expected >= 3")

    out = run([f"{work}/examples-build/propagate_path"], work, what="examples/cpp/propagate_path")
    m = re.search(r"theta in \[([-\d.e+]+), ([-\d.e+]+)\] rad after ([\d.]+) m", out)
    check(m is not None and float(m.group(1)) <= float(m.group(2)) and float(m.group(3)) > 0,
          f"propagate_path printed {out!r}")
    out = run(["/usr/bin/python3", "examples/python/quick_start.py"], work, env=env, what="quick_start.py")
    check(out.startswith("table:") and "online:" in out, f"quick_start.py printed {out!r}")
    out = run(["/usr/bin/python3", "examples/python/read_table_numpy.py"], work, env=env, what="read_table_numpy.py")
    rows = re.findall(r"omega in \[([-\d.]+), ([-\d.]+)\]", out)
    check(len(rows) == 9 and all(float(lo) <= float(hi) + 1e-4 for lo, hi in rows), f"read_table_numpy.py: {out!r}")
    out = run(["/usr/bin/python3", "examples/python/outline_to_plan.py", f"{work}/pull.png"], work, env=env,
              what="outline_to_plan.py")
    check("planned contact" in out and os.path.getsize(f"{work}/pull.png") > 10000, f"outline_to_plan.py: {out!r}")
    m = re.search(r"final theta in \[([-\d.]+), ([-\d.]+)\] rad", out)
    check(m is not None and float(m.group(1)) <= float(m.group(2)), f"outline_to_plan.py: {out!r}")

    if checks.failed:
        print(f"examples_test: {checks.failed} failure(s)")
        return 1
    print(f"examples_test: README quick start ({shell_commands} commands, C++, Python) and examples/ as written")
    shutil.rmtree(work, ignore_errors=True)
    return 0


if __name__ == "__main__":
    sys.exit(main())
