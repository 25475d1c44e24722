"""What a test of another program's reader does when that program is missing: skipped (exit 77,
ctest's SKIP_RETURN_CODE), unless GRANFD_REQUIRE_PYTHON_TOOLS=1 (scripts/test sets it, so CI
cannot skip), when it fails naming the Debian packages to install."""
import os
import sys


def missing(test, what, packages):
    if os.environ.get("GRANFD_REQUIRE_PYTHON_TOOLS") == "1":
        sys.exit(f"{test}: {what} (install {packages})")
    print(f"skipped: {what}")
    sys.exit(77)
