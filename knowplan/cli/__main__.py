"""``python -m knowplan.cli``: the ``knowplan`` command (the robustness table runs it so)."""

import sys

from knowplan.cli.main import main

sys.exit(main())
