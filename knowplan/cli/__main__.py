"""``python -m knowplan.cli``: the ``knowplan`` command without the installed script (the
tests run the real command line in a subprocess this way)."""

import sys

from knowplan.cli.main import main

sys.exit(main())
