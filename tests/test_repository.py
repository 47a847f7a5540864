"""Rules of the repository's layout that a change can break without any other test noticing."""
import pathlib
import subprocess

ROOT = pathlib.Path(__file__).resolve().parent.parent

# Issue 13: the largest Rust source file stays under 900 lines (controller.rs had grown past it
# with the tests of issue 11 before this test existed).
MAX_LINES = 900


def test_every_rust_source_file_is_under_900_lines():
    files = subprocess.run(["git", "ls-files", "-co", "--exclude-standard", "*.rs"], cwd=ROOT,
                           capture_output=True, text=True, check=True).stdout.split()
    assert len(files) > 50, files
    long = {f: n for f in files if (n := len((ROOT / f).read_text().splitlines())) >= MAX_LINES}
    assert not long, f"Rust files of {MAX_LINES} lines or more: {long}"
