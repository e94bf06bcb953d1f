import sys

from uucv.cli import main

sys.exit(main())
