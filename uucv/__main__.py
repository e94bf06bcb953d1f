"""``python -m uucv``: the command line, with Ctrl-C during its imports exiting quietly."""

import sys

from uucv_common.interrupts import EXIT_INTERRUPTED, interrupt_exits_quietly

interrupt_exits_quietly()  # before the imports of uucv.cli (a second: numpy, the nodes)
try:
    from uucv.cli import main
except KeyboardInterrupt:  # SIGINT had a handler of its own: still no traceback
    print("uucv: interrupted", file=sys.stderr)
    sys.exit(EXIT_INTERRUPTED)

sys.exit(main())
