"""scripts/check-docs.py fails on each kind of broken documented command and passes good ones."""

import argparse
import os
import shutil
import subprocess
import sys
import unittest

ARGS = None


class CheckDocs(unittest.TestCase):
    def run_checker(self, name, text):
        """Writes `text` as a Markdown file and returns (exit code, stderr) of the checker on it."""
        path = os.path.join(ARGS.scratch, name + ".md")
        with open(path, "w") as f:
            f.write(text)
        run = subprocess.run([sys.executable, ARGS.checker, "--build", ARGS.build, path],
                             capture_output=True, text=True, timeout=240)
        return run.returncode, run.stderr

    def expect_failure(self, name, text, message):
        code, err = self.run_checker(name, text)
        self.assertEqual(code, 1, err)
        self.assertIn(f"{name}.md:", err)
        self.assertIn(message, err)

    def test_good_commands_pass(self):
        code, err = self.run_checker("good", "\n".join([
            "Run `ctest --test-dir build -R '^mhp\\.MhpSweep\\.' --no-tests=error` or:",
            "```sh",
            "SP_JOBS=2 scripts/build.sh            # builds build/",
            "ctest --test-dir build -L heavy --no-tests=error \\",
            "    --output-on-failure",
            "build/tests/mhp/mhp_test --gtest_filter='MhpSweep.*' && scripts/test.sh",
            "build/client/setup-planner plan examples/torus.stl --json /tmp/out.json",
            "```",
            "Parts in `examples/` and `tests/data/step/l_bracket_caxif.stp`; `tests/data/fuzz/<target>/` is a placeholder.",
            "",
        ]))
        self.assertEqual(code, 0, err)
        self.assertIn("check out", err)

    def test_a_regex_that_selects_no_test_fails(self):
        self.expect_failure("no_test", "The checker (`ctest -R plan_referenceX --no-tests=error`).\n",
                            "selects no test")

    def test_a_label_that_selects_no_test_fails(self):
        self.expect_failure("no_label", "```sh\nctest --test-dir build -L no_such_label --no-tests=error\n```\n",
                            "selects no test")

    def test_a_selection_without_no_tests_error_fails(self):
        self.expect_failure("no_flag", "```sh\nctest --test-dir build -R '^mhp\\.'\n```\n",
                            "without --no-tests=error")

    def test_a_missing_script_fails(self):
        self.expect_failure("script", "```sh\nscripts/no-such-script.sh 600\n```\n",
                            "scripts/no-such-script.sh does not exist")

    def test_a_missing_bench_tool_fails(self):
        self.expect_failure("tool", "Run `build/bench/plan/no_such_bench hf500.ply --repeat 3`.\n",
                            "build/bench/plan/no_such_bench does not exist")

    def test_a_missing_repository_file_fails(self):
        self.expect_failure("file", "```sh\nbuild/client/setup-planner plan examples/no_such_part.stl\n```\n",
                            "examples/no_such_part.stl does not exist")

    def test_a_gtest_filter_that_selects_nothing_fails(self):
        self.expect_failure("filter", "`build/tests/mhp/mhp_test --gtest_filter='NoSuchSuite.*'`\n",
                            "selects no test")

    def test_a_continued_line_is_one_command(self):
        self.expect_failure("continued", "```sh\nctest --test-dir build \\\n    -R no_such_test --no-tests=error\n```\n",
                            "continued.md:2:")


def main():
    global ARGS
    parser = argparse.ArgumentParser()
    parser.add_argument("--checker", required=True)
    parser.add_argument("--build", required=True)
    parser.add_argument("--scratch", required=True)
    ARGS, rest = parser.parse_known_args()
    shutil.rmtree(ARGS.scratch, ignore_errors=True)
    os.makedirs(ARGS.scratch)
    unittest.main(argv=[sys.argv[0]] + rest)


if __name__ == "__main__":
    main()
