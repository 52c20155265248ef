import sys

from . import interrupts

interrupts.install()  # before the imports of the command line: a signal ends cleanly

from .cli import main  # noqa: E402

sys.exit(main())
