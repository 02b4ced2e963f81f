"""Set-up shared by every test module: `april run`'s program cache (april_lang/program_cache.py)
goes to a folder of this test session's own, removed at its end, never the user's ~/.cache."""

from __future__ import annotations

import os
import shutil
import tempfile

CACHE = tempfile.mkdtemp(prefix="april-test-cache-")
os.environ["APRIL_CACHE_DIR"] = CACHE  # the processes the tests start inherit it
os.environ.pop("APRIL_NO_CACHE", None)


def pytest_sessionfinish() -> None:
    shutil.rmtree(CACHE, ignore_errors=True)
