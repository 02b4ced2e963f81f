"""python -m april_lang: the same as the april command."""

from april_lang.cli import entry

entry()
