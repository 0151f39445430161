"""Scratch folders for one test file, as tests/support/scratch.h is for the C++ tests.

Removed when every test in the file passed; kept for reading when one failed or
HIL_KEEP_TEST_FILES is set. scripts/test.sh fails a green suite that leaves files behind.
"""

import os
import shutil
import sys
import tempfile
import unittest

_made = []


def scratch_dir(prefix):
    d = tempfile.mkdtemp(prefix=prefix)
    _made.append(d)
    return d


def main():
    ok = unittest.main(exit=False).result.wasSuccessful()
    if ok and not os.environ.get("HIL_KEEP_TEST_FILES"):
        for d in _made:
            shutil.rmtree(d, ignore_errors=True)
    sys.exit(0 if ok else 1)
