#!/usr/bin/env python3
"""Checks that the commands the docs show still do what they say.

Reads the ```sh blocks and the inline `code` spans of README.md and docs/*.md (or the FILES given)
and fails, naming file:line, when
  - a ctest command selects tests (-R, -E, -L, -LE) but no registered test of BUILD matches it,
    or leaves out --no-tests=error (without it ctest reports "No tests were found" and exits 0);
  - a --gtest_filter or --benchmark_filter given to a built test or benchmark selects nothing;
  - a script, bench tool or repository file it names does not exist (paths under the
    repository's top-level folders; build/... is looked up in BUILD).
Placeholders (PART, <target>, ...) and paths outside the repository are not checked.

Usage: scripts/check-docs.py [--build BUILD] [--repo REPO] [FILES ...]
BUILD (default build) must be built: the GoogleTest names are registered when the test binaries
are built. Exit 0 when every command checks out, 1 otherwise (one line per finding on stderr).
"""

import argparse
import glob
import os
import re
import shlex
import subprocess
import sys

# ctest options whose value selects tests.
SELECTORS = {"-R", "--tests-regex", "-E", "--exclude-regex", "-L", "--label-regex", "-LE", "--label-exclude"}
# Words before the command itself.
PREFIXES = {"sudo", "env", "nice", "time", "exec"}
ASSIGNMENT = re.compile(r"^[A-Za-z_][A-Za-z0-9_]*=")
REDIRECTION = re.compile(r"[0-9&]?>>?|<")
PLACEHOLDER = re.compile(r"[<>{}]|\.\.\.|\*")


class Checker:
    def __init__(self, repo, build):
        self.repo = repo
        self.build = build
        self.top = {e for e in os.listdir(repo) if os.path.isdir(os.path.join(repo, e)) and not e.startswith("build")}
        self.findings = []
        self.checked = 0

    def fail(self, where, message):
        self.findings.append(f"{where}: {message}")

    # --- paths -------------------------------------------------------------------------------

    def in_build(self, token):
        return token == "build" or token.startswith("build/")

    def is_repo_path(self, token):
        if PLACEHOLDER.search(token) or token.startswith(("/", "~", "-")) or "/" not in token:
            return False
        first = token.split("/", 1)[0]
        return first in self.top or (first.startswith(".") and first not in (".", ".."))

    def path_exists(self, written):
        token = written.rstrip("/")
        if self.in_build(token):
            return os.path.exists(os.path.join(self.build, token[len("build"):].lstrip("/")))
        # A module named without its extension (core/mhp/duplicate_normals: .h and .cc).
        if glob.glob(os.path.join(self.repo, token)) or glob.glob(os.path.join(self.repo, token + ".*")):
            return True
        # A file the docs name as generated: git ignores it.
        if subprocess.run(["git", "-C", self.repo, "check-ignore", "-q", written]).returncode == 0:
            return True
        # A bench tool named by its source folder (bench/plan/best_pair) is built into BUILD.
        return token.startswith("bench/") and os.path.exists(os.path.join(self.build, token))

    def check_path(self, where, token):
        if (self.in_build(token) or self.is_repo_path(token)) and not PLACEHOLDER.search(token):
            self.checked += 1
            if not self.path_exists(token):
                where_built = f" (looked in {self.build})" if self.in_build(token) else ""
                self.fail(where, f"{token} does not exist{where_built}")

    # --- commands ----------------------------------------------------------------------------

    def check_command(self, where, words):
        while words and (words[0] in PREFIXES or ASSIGNMENT.match(words[0])):
            words = words[1:]
        if not words:
            return
        if words[0] == "ctest":
            self.check_ctest(where, words[1:])
            return
        command = words[0]
        self.check_path(where, command)
        for previous, word in zip(words, words[1:]):
            if REDIRECTION.fullmatch(previous) or REDIRECTION.match(word):
                continue  # a file the command writes (> out.log, 2>err.txt)
            # --flag=path or a bare path argument.
            self.check_path(where, word.split("=", 1)[1] if word.startswith("--") and "=" in word else word)
        for flag, lister in (("--gtest_filter", "--gtest_list_tests"), ("--benchmark_filter", "--benchmark_list_tests")):
            value = option_value(words[1:], flag)
            if value is not None and self.in_build(command):
                self.check_listing(where, command, lister, flag, value)

    def check_listing(self, where, command, lister, flag, value):
        binary = os.path.join(self.build, command[len("build/"):])
        if not os.access(binary, os.X_OK):
            return  # reported by check_path
        self.checked += 1
        run = subprocess.run([binary, lister, f"{flag}={value}"], capture_output=True, text=True, timeout=120)
        names = [l for l in run.stdout.splitlines() if l.strip() and not l.startswith(("Running main", "Note:"))]
        if lister == "--gtest_list_tests":
            names = [l for l in names if l.startswith("  ")]  # test lines, not suite lines
        if run.returncode != 0 or not names:
            self.fail(where, f"{command} {flag}={value} selects no test")

    def check_ctest(self, where, args):
        selection = []
        i = 0
        while i < len(args):
            if args[i] in SELECTORS and i + 1 < len(args):
                selection += [args[i], args[i + 1]]
                i += 2
                continue
            i += 1
        if not selection:
            return
        self.checked += 1
        if "--no-tests=error" not in args:
            self.fail(where, f"ctest {' '.join(selection)} without --no-tests=error passes when it selects nothing")
        run = subprocess.run(["ctest", "--test-dir", self.build, "-N", *selection], capture_output=True, text=True)
        total = re.search(r"Total Tests: (\d+)", run.stdout)
        if run.returncode != 0 or not total or int(total.group(1)) == 0:
            self.fail(where, f"ctest {' '.join(shlex.quote(s) for s in selection)} selects no test of {self.build}")

    # --- documents ---------------------------------------------------------------------------

    def check_file(self, path):
        name = os.path.relpath(path, self.repo)
        with open(path, encoding="utf-8") as f:
            lines = f.read().split("\n")
        in_block = None  # the language of the open fence, or None
        pending, pending_line = "", 0
        for number, line in enumerate(lines, 1):
            fence = re.match(r"^\s*```\s*(\S*)", line)
            if fence:
                in_block = None if in_block is not None else fence.group(1)
                continue
            if in_block is not None:
                if in_block not in ("sh", "bash", "shell", "console"):
                    continue
                text = line[2:] if in_block == "console" and line.startswith("$ ") else line
                if not pending:
                    pending_line = number
                if text.rstrip().endswith("\\"):
                    pending += text.rstrip()[:-1] + " "
                    continue
                self.check_shell(f"{name}:{pending_line}", pending + text)
                pending = ""
                continue
            # In a table row, \| is a | of the cell's text (code spans included).
            if line.lstrip().startswith("|"):
                line = line.replace("\\|", "\x00")
            for span in re.findall(r"(?<!`)`([^`]+)`(?!`)", line):
                span = span.replace("\x00", "|")
                self.check_span(f"{name}:{number}", span)

    def check_shell(self, where, text):
        try:
            words = shlex.split(text, comments=True)
        except ValueError as e:
            self.fail(where, f"cannot parse the command ({e}): {text.strip()}")
            return
        # One line may chain commands: a; b && c | d &
        command = []
        for word in words + [";"]:
            if word in (";", "&&", "||", "|", "&"):
                self.check_command(where, command)
                command = []
            else:
                command.append(word.rstrip(";&"))

    def check_span(self, where, span):
        try:
            words = shlex.split(span)
        except ValueError:
            return  # prose with an apostrophe, not a command
        head = [w for w in words if not ASSIGNMENT.match(w)][:1]
        if not head:
            return
        if head[0] == "ctest" or self.in_build(head[0]) or self.is_repo_path(head[0]):
            self.check_shell(where, span)


def option_value(words, flag):
    for i, w in enumerate(words):
        if w.startswith(flag + "="):
            return w.split("=", 1)[1]
        if w == flag and i + 1 < len(words):
            return words[i + 1]
    return None


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--build", default="build")
    parser.add_argument("--repo", default=os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
    parser.add_argument("files", nargs="*")
    args = parser.parse_args()
    repo = os.path.abspath(args.repo)
    build = os.path.abspath(os.path.join(repo, args.build) if not os.path.isabs(args.build) else args.build)
    if not os.path.exists(os.path.join(build, "CTestTestfile.cmake")):
        print(f"check-docs: {build} is not a configured build folder (scripts/build.sh)", file=sys.stderr)
        return 2
    files = args.files or [os.path.join(repo, "README.md")] + sorted(glob.glob(os.path.join(repo, "docs", "*.md")))
    checker = Checker(repo, build)
    for f in files:
        checker.check_file(os.path.abspath(f))
    for finding in checker.findings:
        print(f"check-docs: {finding}", file=sys.stderr)
    if checker.findings:
        print(f"check-docs: {len(checker.findings)} documented commands do not check out", file=sys.stderr)
        return 1
    print(f"check-docs: {checker.checked} commands and paths in {len(files)} files check out", file=sys.stderr)
    return 0


if __name__ == "__main__":
    sys.exit(main())
