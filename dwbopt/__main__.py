from . import interrupts

interrupts.install()  # before the imports of the command line: a signal ends cleanly

from .cli import console  # noqa: E402

console()
